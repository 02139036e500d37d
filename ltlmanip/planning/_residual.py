"""The per-object bound of a lazily stepped DFA, read from each state's residual formula.

A :class:`~ltlmanip.automaton.LazyDfa` has no guards to read, but each of
its states stands for a residual: the co-safe formula (negation normal
form) the rest of the word must satisfy. :class:`ResidualBound` reads, for
each object, what that formula still asks of it, structurally:

- a conjunction's literals hold at one instant: a cube, split into one
  :class:`~ltlmanip.planning._cubes.Need` per object (its carry row is the
  distance to its nearest satisfying location, 0 when only negative
  literals name it; it must leave every other location); a cube no world
  satisfies (an object with no such location, or more objects than
  locations for them) asks inf;
- ``&`` takes each object's larger ask (both parts must hold), ``|`` its
  smaller one (one part must);
- ``F φ``, ``X φ`` ask what φ asks, ``φ U ψ`` what ψ asks, ``φ M ψ``
  what ``φ & ψ`` asks; ``true`` asks nothing, ``false`` inf.

The rows then go through the same formula as the guarded DFA's bound
(:func:`~ltlmanip.planning._moves.object_bound`), so h is admissible and
consistent under the synergy loop's weights: an object's row depends on
its own position only, the asks are lower bounds of every satisfying
continuation's carries, and progression (with the residuals' canonical
simplification) never lowers them by more than the step's hold cost
(proof in ``docs/search.md``). It is 0 on accepting states (residual
``true``) and may be 0 elsewhere, where what is left costs nothing (only
negative literals, or moves the weights made free).

Values are memoised per subformula (residuals share their subterms) and
rows per DFA state; a lowered move cost clears both.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Protocol

from ltlmanip import ltl
from ltlmanip.abstraction import Abstraction
from ltlmanip.planning._cubes import NeedTable
from ltlmanip.planning._cycles import Musts, cycle_extra
from ltlmanip.planning._moves import MoveCosts, Rows, object_bound

INF = math.inf

Ask = tuple[tuple[float, ...], tuple[bool, ...], frozenset[int] | None]
"""What a formula asks of one object: carry per position, whether it must leave each
location, and a set of locations it must rest at on some later letter (None: no such set
known)."""
Asks = dict[int, Ask] | None
"""Object index -> its :data:`Ask` (objects a formula does not constrain are left out);
None: no world sequence satisfies it."""
Part = tuple[tuple[tuple[int, bool], ...], Asks]
"""A subformula's literals still open to its enclosing conjunction ((letter bit, positive)
each: they hold at the same instant), and the asks of the rest."""


class ResidualDfa(Protocol):
    """What the residual bound needs of a DFA: its states' residual formulas (``LazyDfa``)."""

    @property
    def propositions(self) -> tuple[str, ...]: ...

    def is_accepting(self, state: int) -> bool: ...

    def residual(self, state: int) -> ltl.Formula:
        """The co-safe NNF formula the rest of the word must satisfy in ``state``."""
        ...


class ResidualBound:
    """Admissible, consistent h of product nodes of an abstraction and a lazily stepped DFA."""

    def __init__(self, abstraction: Abstraction, dfa: ResidualDfa):
        self.abstraction = abstraction
        self.dfa = dfa
        self.moves = MoveCosts(abstraction)
        """Move distances under the lowest weights seen."""
        self._needs = NeedTable(abstraction)
        self._m = len(abstraction.layout.object_names)
        n_loc = self.moves.n_loc
        self._nothing: tuple[tuple[float, ...], tuple[bool, ...]] = (
            (0.0,) * (n_loc + self.moves.size),
            (False,) * n_loc,
        )
        """The rows of an object a residual does not name (shared)."""
        self._parts: dict[int, tuple[ltl.Formula, Part]] = {}
        """id of a subformula -> (the subformula, kept alive so its id stays its own; its part)."""
        self._cubes: dict[tuple[int, int], Asks] = {}
        self._rows: dict[int, tuple[Rows, Musts] | None] = {}
        """DFA state -> rows and must-rest sets of every object (None: inf)."""

    def sync(self, overrides: Mapping[tuple[int, int], float]) -> bool:
        """Lower move costs to the overrides below them (:meth:`MoveCosts.sync`); returns
        whether the distances changed (then every memoised ask is dropped)."""
        lowered = self.moves.sync(overrides)
        if lowered:
            self._parts.clear()
            self._cubes.clear()
            self._rows.clear()
        return lowered

    def bound(self, node: int, state: int) -> float:
        """Admissible, consistent h of product node (abstraction node, DFA state)."""
        if self.dfa.is_accepting(state):
            return 0.0
        found = self._found(state)
        if found is None:
            return INF
        return object_bound(self.moves, node, found[0])

    def cycle_bound(self, node: int, state: int) -> float:
        """:meth:`bound` raised by the cycle term (:mod:`~ltlmanip.planning._cycles`):
        admissible, not consistent."""
        h = self.bound(node, state)
        if h == INF or self.dfa.is_accepting(state):
            return h
        found = self._found(state)
        assert found is not None
        (carries, _), musts = found
        return h + cycle_extra(self.moves, node, carries, musts)

    def _found(self, state: int) -> tuple[Rows, Musts] | None:
        if state in self._rows:
            return self._rows[state]
        found = self._rows[state] = self.rows(state)
        return found

    def rows(self, state: int) -> tuple[Rows, Musts] | None:
        """Per object (scene order), what the residual of ``state`` asks: carry per position,
        must-leave per location (an object it does not name: zeros), and its must-rest set;
        None when no continuation satisfies it."""
        asks = self.asks(self.dfa.residual(state))
        if asks is None:
            return None
        carries: list[tuple[float, ...]] = [self._nothing[0]] * self._m
        waits: list[tuple[bool, ...]] = [self._nothing[1]] * self._m
        musts: list[frozenset[int] | None] = [None] * self._m
        for i, (carry, leave, must) in asks.items():
            carries[i], waits[i], musts[i] = carry, leave, must
        return (carries, waits), musts

    def asks(self, formula: ltl.Formula) -> Asks:
        """What ``formula`` asks of each object (children before parents, no recursion)."""
        parts = self._parts
        stack: list[tuple[ltl.Formula, bool]] = [(formula, False)]
        while stack:
            f, ready = stack.pop()
            if id(f) in parts:
                continue
            if ready:
                below = [parts[id(c)][1] for c in f.children()]
                parts[id(f)] = (f, self._part(f, below))
                continue
            stack.append((f, True))
            stack.extend((c, False) for c in f.children() if id(c) not in parts)
        return self._close(parts[id(formula)][1])

    def _part(self, f: ltl.Formula, below: list[Part]) -> Part:
        """The part of ``f`` from its children's parts."""
        if isinstance(f, ltl.Atom):
            return ((self._needs.index[f.name], True),), {}
        if isinstance(f, ltl.Not):
            assert isinstance(f.operand, ltl.Atom), f"not in negation normal form: {f}"
            return ((self._needs.index[f.operand.name], False),), {}
        if isinstance(f, ltl.TrueF):
            return (), {}
        if isinstance(f, ltl.FalseF):
            return (), None
        if isinstance(f, ltl.And):  # its literals and its children's hold at one instant
            (lits_a, rest_a), (lits_b, rest_b) = below
            return lits_a + lits_b, _meet(rest_a, rest_b)
        if isinstance(f, ltl.Or):
            return (), _join(self._close(below[0]), self._close(below[1]))
        if isinstance(f, ltl.Next | ltl.Finally):
            return (), self._close(below[0])
        if isinstance(f, ltl.Until):  # ψ must hold at some point
            return (), self._close(below[1])
        if isinstance(f, ltl.StrongRelease):  # φ M ψ = ψ U (φ & ψ)
            (lits_a, rest_a), (lits_b, rest_b) = below
            return (), self._close((lits_a + lits_b, _meet(rest_a, rest_b)))
        raise TypeError(f"not a co-safe formula in negation normal form: {f}")

    def _close(self, part: Part) -> Asks:
        """A part's asks with its open literals taken as one cube."""
        lits, rest = part
        if not lits or rest is None:
            return rest
        return _meet(self._cube(lits), rest)

    def _cube(self, lits: tuple[tuple[int, bool], ...]) -> Asks:
        """What the cube of ``lits`` asks, memoised by its letter masks."""
        pos = sum({1 << b for b, positive in lits if positive})
        neg = sum({1 << b for b, positive in lits if not positive})
        key = (pos, neg)
        if key in self._cubes:
            return self._cubes[key]
        needs = self._needs.needs(pos, neg)
        found: Asks = None
        if needs is not None and _placeable([n.spots for n in needs if not n.held_ok]):
            found = {}
            for need in needs:
                carry, leave = self.moves.asked(need.spots, need.held_ok)
                found[need.obj] = (carry, leave, None if need.held_ok else need.spots)
        self._cubes[key] = found
        return found


def _meet(a: Asks, b: Asks) -> Asks:
    """Both must hold: each object's larger ask, and either must-rest set (the smaller)."""
    if a is None or b is None:
        return None
    if len(a) < len(b):
        a, b = b, a
    out = dict(a)
    for i, (carry, leave, must) in b.items():
        if i in out:
            c, w, m = out[i]
            if m is None or (must is not None and len(must) < len(m)):
                m = must
            out[i] = (_larger(c, carry), _larger(w, leave), m)
        else:
            out[i] = (carry, leave, must)
    return out


def _join(a: Asks, b: Asks) -> Asks:
    """One must hold: each object's smaller ask (nothing, for an object one side leaves out),
    and the union of the must-rest sets (None if either side has none)."""
    if a is None:
        return b
    if b is None:
        return a
    out = {}
    for i in a.keys() & b.keys():
        (ca, la, ma), (cb, lb, mb) = a[i], b[i]
        must = None if ma is None or mb is None else ma | mb
        out[i] = (_smaller(ca, cb), _smaller(la, lb), must)
    return out


def _larger(a: tuple, b: tuple) -> tuple:
    """Elementwise max of two rows (one of them when they are the same row)."""
    return a if a is b else tuple(map(max, a, b))


def _smaller(a: tuple, b: tuple) -> tuple:
    """Elementwise min of two rows (one of them when they are the same row)."""
    return a if a is b else tuple(map(min, a, b))


def _placeable(spots: list[frozenset[int]]) -> bool:
    """Whether the objects can rest at once, one per location, each at one of its spots (a
    bipartite matching, Kuhn's augmenting paths)."""
    owner: dict[int, int] = {}

    def place(i: int, seen: set[int]) -> bool:
        for loc in spots[i]:
            if loc not in seen:
                seen.add(loc)
                if loc not in owner or place(owner[loc], seen):
                    owner[loc] = i
                    return True
        return False

    return all(place(i, set()) for i in range(len(spots)))
