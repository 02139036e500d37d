"""The part of the DFA a PDDL export needs: states, the cubes of their guards, acceptance;
and the DFAs of a conjunction's conjuncts (:func:`spec_automata`).

A read action tests one *cube* of a transition's guard (a conjunction of
``lab`` literals), not one whole letter: a state has as many reads as its
guards have cubes, whatever the number of letters the scene can produce
(``2^k`` for k objects each of which may or may not be on its bin). So the
export costs time linear in the DFA's transitions and cubes, and never
enumerates letters or builds the relaxed product.

Cubes no world state of the scene can satisfy are dropped where a cheap test
shows it: an object asked to be at labels that no single location carries
together (or with some label no location of its has). The rest is kept, an
over-approximation of the letters the scene can produce, and that is
harmless for the semantics of the export: a read action's precondition
tests the ``lab`` facts, which grasps and places keep equal to the letter of
the current world state, so a read whose cube no reachable world state
satisfies is never applicable, and a DFA state reached only through such
reads is never entered. The states kept are a superset of the reachable
ones, so fewer of them are found dead (reads into dead states are an
optimisation only), and :attr:`DfaTable.stutter_invariant` may be False
where the exact letters would allow True, which only makes every world
action read the DFA (always correct, reads cost 0).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ltlmanip.automaton import Dfa, LazyDfa


def spec_automata(
    formula,
    *,
    source: str = "<formula>",
    max_size: int | None = None,
    built: Dfa | LazyDfa | None = None,
) -> tuple:
    """The minimal DFAs of ``formula``'s top-level conjuncts (one DFA if it is not a
    conjunction), each within ``max_size`` (None: the automaton's default budget; past it
    :class:`~ltlmanip.errors.DfaTooLargeError`). Their product is the spec's automaton,
    which :func:`~ltlmanip.pddl.export_pddl` writes component by component, so ``F o1@b1
    & … & F o30@b30`` costs 30 two-state DFAs, not one of 2^30 states. ``built``: the
    formula's automaton where the caller has it (a loaded problem's): if it is the built
    minimal DFA (not a :class:`~ltlmanip.automaton.LazyDfa`), it is the whole answer for a
    formula of one conjunct."""
    from ltlmanip import ltl
    from ltlmanip.automaton import DEFAULT_MAX_SIZE, Dfa, build_dfa

    parts = ltl.conjuncts(ltl.check_cosafe(formula, source=source))
    if len(parts) == 1 and isinstance(built, Dfa):  # a lazy one has no state table
        return (built,)
    budget = DEFAULT_MAX_SIZE if max_size is None else max_size
    return tuple(build_dfa(part, source=source, max_size=budget) for part in parts)


Read = tuple[int, int, int]
"""(positive proposition mask, negative proposition mask, index of the next state)."""


@dataclass(frozen=True)
class DfaTable:
    """A DFA restricted to the states and guard cubes the export writes."""

    states: tuple[int, ...]
    """DFA states reachable over the kept cubes; index 0 is the initial state."""
    reads: tuple[tuple[Read, ...], ...]
    """``reads[s]``: the kept cubes of state index ``s``'s guards, with their targets."""
    accepting: tuple[bool, ...]
    """Whether each state index accepts."""
    dead: tuple[bool, ...]
    """States from which no accepting state is reachable (no action leads there)."""
    stutter_invariant: bool
    """Whether reading a letter twice always equals reading it once (on the kept cubes)."""


def dfa_table(scene, dfa) -> DfaTable:
    """The table of ``dfa`` (a minimal :class:`~ltlmanip.automaton.Dfa`) over ``scene``."""
    possible = _CubeFilter(scene, dfa.propositions)
    out: dict[int, list[tuple[int, int, int]]] = {}
    for t in dfa.transitions:
        row = out.setdefault(t.src, [])
        for cube in t.guard:
            pos, neg = dfa.mask(cube.pos), dfa.mask(cube.neg)
            if possible(pos, neg):
                row.append((pos, neg, t.dst))
    states, index = [dfa.initial], {dfa.initial: 0}
    i = 0
    while i < len(states):
        for _, _, dst in out.get(states[i], ()):
            if dst not in index:
                index[dst] = len(states)
                states.append(dst)
        i += 1
    reads = tuple(tuple((pos, neg, index[dst]) for pos, neg, dst in out.get(q, ())) for q in states)
    accepting = tuple(bool(dfa.is_accepting(q)) for q in states)
    dead = _dead(reads, accepting)
    return DfaTable(
        states=tuple(states),
        reads=reads,
        accepting=accepting,
        dead=dead,
        stutter_invariant=_stutter_invariant(reads, dead),
    )


def _dead(reads: Sequence[Sequence[Read]], accepting: Sequence[bool]) -> tuple[bool, ...]:
    """States that reach no accepting state (backward search from the accepting ones)."""
    preds: list[list[int]] = [[] for _ in reads]
    for s, row in enumerate(reads):
        for _, _, t in row:
            preds[t].append(s)
    live = list(accepting)
    stack = [s for s, a in enumerate(accepting) if a]
    while stack:
        for p in preds[stack.pop()]:
            if not live[p]:
                live[p] = True
                stack.append(p)
    return tuple(not x for x in live)


def _stutter_invariant(reads: Sequence[Sequence[Read]], dead: Sequence[bool]) -> bool:
    """Whether every cube leading from a live s into a live t != s lies inside t's own
    self-loop (reads from and into dead states are not written)."""
    loops = [[(p, n) for p, n, t in row if t == s] for s, row in enumerate(reads)]
    for s, row in enumerate(reads):
        for pos, neg, t in row:
            if t != s and not dead[s] and not dead[t] and not _covers(loops[t], pos, neg):
                return False
    return True


def _covers(cubes: list[tuple[int, int]], pos: int, neg: int) -> bool:
    """Whether the disjunction of ``cubes`` holds on every letter of the cube (pos, neg)."""
    stack = [(pos, neg)]
    while stack:
        p, n = stack.pop()
        rest = [(cp & ~p, cn & ~n) for cp, cn in cubes if not (cp & n or cn & p)]
        if not rest:
            return False
        if any(cp == 0 and cn == 0 for cp, cn in rest):
            continue
        free = rest[0][0] | rest[0][1]
        bit = free & -free
        stack += [(p | bit, n), (p, n | bit)]
    return True


class _CubeFilter:
    """Whether a cube may hold in some world state: each object it asks to be somewhere
    has a location carrying all the labels asked and none of the labels forbidden."""

    def __init__(self, scene, propositions: Sequence[str]):
        self.props = [p.partition("@")[::2] for p in propositions]
        self.places = [frozenset(loc.labels) for loc in scene.locations]
        self._memo: dict[tuple[int, int], bool] = {}

    def __call__(self, pos: int, neg: int) -> bool:
        key = (pos, neg)
        hit = self._memo.get(key)
        if hit is None:
            hit = self._memo[key] = self._check(pos, neg)
        return hit

    def _check(self, pos: int, neg: int) -> bool:
        wanted: dict[str, set[str]] = {}
        banned: dict[str, set[str]] = {}
        for k, (obj, label) in enumerate(self.props):
            if pos >> k & 1:
                wanted.setdefault(obj, set()).add(label)
            elif neg >> k & 1:
                banned.setdefault(obj, set()).add(label)
        return all(
            any(labels <= place and not place & banned.get(obj, set()) for place in self.places)
            for obj, labels in wanted.items()
        )
