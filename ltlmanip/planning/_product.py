"""The product of an abstraction and a DFA, generated on the fly.

A product node packs (abstraction node u, DFA state id q) into one int
``(u << Q_BITS) | q``. DFA states get small ids in the order they are first
seen; a DFA step on (q, letter) is computed once and memoised under the int
key ``(letter << Q_BITS) | q``. The edge (u, q) -> (v, q') exists when u -> v
is an abstraction edge and q' = δ(q, L(v)); the start is (v0, δ(z0, L(v0))).
"""

from __future__ import annotations

from typing import Generic, Protocol, TypeVar

from ltlmanip.abstraction import SearchGraph

Q_BITS = 24
"""Bits of a product node holding the DFA state id (up to 16.7 million states)."""
Q_MASK = (1 << Q_BITS) - 1


class SteppableDfa(Protocol):
    """What the product needs of a DFA (``automaton.Dfa`` and ``LazyDfa`` both fit)."""

    @property
    def propositions(self) -> tuple[str, ...]: ...

    @property
    def initial(self) -> int: ...

    def is_accepting(self, state: int) -> bool: ...

    def is_rejecting(self, state: int) -> bool:
        """Whether ``state`` is the rejecting sink (no continuation is ever accepted)."""
        ...

    def step_mask(self, state: int, mask: int) -> int: ...


G = TypeVar("G", bound=SearchGraph)


class Product(Generic[G]):
    """State ids, memoised DFA steps and packing for one (abstraction, DFA) pair."""

    def __init__(self, abstraction: G, dfa: SteppableDfa):
        if tuple(abstraction.propositions) != tuple(dfa.propositions):
            raise ValueError(
                "abstraction and DFA disagree on the propositions: "
                f"{abstraction.propositions} vs {dfa.propositions}"
            )
        self.abstraction = abstraction
        self.dfa = dfa
        self.states: list[int] = []
        """DFA state of each id."""
        self.accepting: list[bool] = []
        """Whether each id is accepting."""
        self.dead: list[bool] = []
        """Whether each id is the rejecting sink (no accepting state reachable)."""
        self.steps: dict[int, int] = {}
        """``(letter << Q_BITS) | q`` -> id of δ(q, letter)."""
        self._ids: dict[int, int] = {}

    def state_id(self, state: int) -> int:
        """The id of a DFA state, assigning the next one on first sight."""
        q = self._ids.get(state)
        if q is None:
            q = self._ids[state] = len(self.states)
            self.states.append(state)
            self.accepting.append(bool(self.dfa.is_accepting(state)))
            self.dead.append(bool(self.dfa.is_rejecting(state)))
        return q

    def step(self, q: int, letter: int) -> int:
        """Id of δ(state q, letter), memoised."""
        key = (letter << Q_BITS) | q
        found = self.steps.get(key)
        if found is None:
            found = self.steps[key] = self.state_id(self.dfa.step_mask(self.states[q], letter))
        return found

    def start(self) -> int:
        """The start product node (v0, δ(z0, L(v0)))."""
        v0 = self.abstraction.start()
        q0 = self.step(self.state_id(self.dfa.initial), self.abstraction.letter(v0))
        return (v0 << Q_BITS) | q0

    @staticmethod
    def unpack(pnode: int) -> tuple[int, int]:
        """(abstraction node, DFA state id) of a product node."""
        return pnode >> Q_BITS, pnode & Q_MASK
