"""Co-safe formula -> minimal DFA: symbolic progression, then minimisation."""

from __future__ import annotations

from collections import defaultdict

from ltlmanip import ltl
from ltlmanip.automaton._dfa import Cube, Dfa, Transition
from ltlmanip.automaton._diagram import Diagrams, leaf
from ltlmanip.automaton._minimise import coarsest_partition
from ltlmanip.automaton._symbolic import SymbolicStep
from ltlmanip.automaton._terms import FALSE, TRUE, Term, Terms

DEFAULT_MAX_SIZE = 100_000
"""Default size budget of :func:`build_dfa`: states plus guard cubes (the conjunctions of
the transitions' guards, one line each in ``ltlmanip dfa``'s listing)."""
WORK_PER_SIZE = 4
"""While exploring, the build stops once states plus work units (decision-diagram expansion
steps, each weighted by the width of the formula it splits) pass this many times the
budget: before the cubes can be counted, the work is what grows."""


def build_dfa(
    formula: ltl.Formula,
    *,
    source: str = "<formula>",
    max_size: int | None = DEFAULT_MAX_SIZE,
    max_states: int | None = None,
) -> Dfa:
    """The minimal DFA of a co-safe formula (raises NotCoSafeError otherwise).

    States are the residuals reachable by progression (canonically simplified),
    explored symbolically; the result is minimised and numbered breadth-first
    from the initial state, following each state's transitions letter-order.

    ``max_size`` (None: no limit) bounds the result's states plus guard
    cubes; while exploring, states plus the work units spent on their
    transition diagrams may reach :data:`WORK_PER_SIZE` times it. Past either,
    :class:`~ltlmanip.errors.DfaTooLargeError` is raised, after work
    proportional to the budget, not to the automaton. ``max_states`` (None: no
    limit) also stops the exploration once it has found more residuals than that
    (at least as many as the minimal DFA's states).
    """
    nnf = ltl.check_cosafe(formula, source=source)
    props = tuple(sorted(ltl.atoms(formula)))
    terms, diagrams = Terms(props), Diagrams()
    budget = _Budget(max_size, source, len(props))
    initial = terms.dnf(terms.from_nnf(nnf))
    states, functions = _explore(terms, diagrams, initial, budget, max_states)
    blocks = coarsest_partition(diagrams, functions, [t.kind == TRUE for t in states])
    return _quotient(terms, diagrams, states, functions, blocks, budget)


class _Budget:
    def __init__(self, limit: int | None, source: str, props: int):
        self.limit, self.source, self.props = limit, source, props

    def check(self, size: int, what: str, scale: int = 1) -> None:
        if self.limit is not None and size > self.limit * scale:
            from ltlmanip.errors import DfaTooLargeError

            scale_text = f" ({scale} x, while exploring)" if scale > 1 else ""
            raise DfaTooLargeError(
                f"{self.source}: the minimal DFA is too large to build: {what} passed the "
                f"size budget{scale_text} of {self.limit:,} (over {self.props} propositions; "
                "a conjunction of k eventualities F a1 & … & F ak has 2^k states). Raise it with "
                "--max-size (ltlmanip dfa), or plan the spec as it is: plan steps such a "
                "DFA lazily, building only the states its search visits",
                size=size,
                budget=self.limit,
            )


def _count(n: int, noun: str) -> str:
    return f"{n:,} {noun}" + ("" if n == 1 else "s")


def _explore(
    terms: Terms, diagrams: Diagrams, initial: Term, budget: _Budget, max_states: int | None
) -> tuple[list[Term], list[int]]:
    """Reachable residuals (breadth-first) and their diagrams over state numbers."""
    states, number, on_uids = [initial], {initial.uid: 0}, []

    def check() -> None:
        work = symbolic.work
        what = f"{_count(len(states), 'state')} and {work:,} work units"
        budget.check(len(states) + work, what, WORK_PER_SIZE)
        found = max(len(states), len(symbolic.residuals))  # residuals of a split so far too
        if max_states is not None and found > max_states:
            from ltlmanip.errors import DfaTooLargeError

            raise DfaTooLargeError(
                f"{budget.source}: the DFA has more than {max_states:,} states "
                f"({_count(found, 'residual')} found so far)",
                size=found,
                budget=max_states,
            )

    symbolic = SymbolicStep(terms, diagrams, check)
    i = 0
    while i < len(states):
        check()
        function = symbolic.transitions(states[i])
        on_uids.append(function)
        for uid in diagrams.leaves(function):
            if uid not in number:
                number[uid] = len(states)
                states.append(symbolic.residuals[uid])
        i += 1
    memo: dict[int, int] = {}
    return states, [diagrams.relabel(f, number.__getitem__, memo) for f in on_uids]


def _quotient(
    terms: Terms,
    diagrams: Diagrams,
    states: list[Term],
    functions: list[int],
    blocks: list[int],
    budget: _Budget,
) -> Dfa:
    members: dict[int, list[int]] = defaultdict(list)
    for s, b in enumerate(blocks):
        members[b].append(s)
    memo: dict[int, int] = {}
    on_blocks = {
        b: diagrams.relabel(functions[m[0]], blocks.__getitem__, memo) for b, m in members.items()
    }
    order = [blocks[0]]
    new_id = {blocks[0]: 0}
    for b in order:
        for nxt in diagrams.leaves(on_blocks[b]):
            if nxt not in new_id:
                new_id[nxt] = len(order)
                order.append(nxt)
    memo = {}
    final = [diagrams.relabel(on_blocks[b], new_id.__getitem__, memo) for b in order]
    cubes = len(order) + sum(diagrams.path_counts(final))
    what = f"{_count(len(order), 'state')} with {_count(cubes - len(order), 'guard cube')}"
    budget.check(cubes, what)
    labels, accepting, rejecting = [], set(), None
    for s, b in enumerate(order):
        kinds = {states[m].kind for m in members[b]}
        if TRUE in kinds:
            accepting.add(s)
        if final[s] == leaf(s) and TRUE not in kinds:  # a non-accepting self-loop on all letters
            rejecting = s
        label = "true" if TRUE in kinds else "false" if FALSE in kinds else None
        labels.append(label or str(terms.to_formula(states[members[b][0]])))
    return Dfa(
        propositions=terms.props,
        initial=0,
        accepting=frozenset(accepting),
        rejecting=rejecting,
        num_states=len(order),
        transitions=_transitions(terms.props, diagrams, final),
        state_labels=tuple(labels),
    )


def _transitions(props: tuple[str, ...], diagrams: Diagrams, final: list[int]) -> tuple:
    names: dict[int, frozenset[str]] = {}

    def named(mask: int) -> frozenset[str]:
        found = names.get(mask)
        if found is None:
            found = names[mask] = frozenset(p for i, p in enumerate(props) if mask >> i & 1)
        return found

    out = []
    for src, function in enumerate(final):
        by_dst: dict[int, list[tuple[int, int]]] = defaultdict(list)
        for pos, neg, dst in diagrams.paths(function):
            by_dst[dst].append((pos, neg))
        for dst in sorted(by_dst):
            cubes = _merge(by_dst[dst]) if len(by_dst[dst]) <= MERGE_LIMIT else by_dst[dst]
            guard = tuple(Cube(named(pos), named(neg)) for pos, neg in cubes)
            out.append(Transition(src, dst, guard))
    return tuple(out)


MERGE_LIMIT = 64
"""Guards with more cubes than this are left as the diagram's disjoint paths."""


def _merge(cubes: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """Shorter DNF: merge cubes differing in one literal's sign, drop subsumed cubes."""
    current = set(cubes)
    while True:
        merged: set[tuple[int, int]] = set()
        used: set[tuple[int, int]] = set()
        for pos, neg in current:
            rest = pos
            while rest:
                bit = rest & -rest
                rest ^= bit
                partner = (pos ^ bit, neg | bit)
                if partner in current:
                    merged.add((pos ^ bit, neg))
                    used.update(((pos, neg), partner))
        if not merged:
            break
        current = (current - used) | merged
    kept = [c for c in current if not any(_subsumes(o, c) for o in current if o != c)]
    return sorted(kept, key=lambda c: (bin(c[0] | c[1]).count("1"), c))


def _subsumes(a: tuple[int, int], b: tuple[int, int]) -> bool:
    return a[0] & b[0] == a[0] and a[1] & b[1] == a[1]
