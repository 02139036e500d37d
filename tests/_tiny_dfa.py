"""A hand-built DFA for tests of the search: 'eventually each of these propositions'.

Same stepping interface as ``ltlmanip.automaton.Dfa`` (``propositions``,
``initial``, ``is_accepting``, ``is_rejecting``, ``step_mask``, ``rejecting``, ``size``), written
out by hand so search tests do not depend on the LTL translation.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class EventuallyAll:
    """F p0 & F p1 & ...: the state is the set (bit mask) of propositions seen so far."""

    propositions: tuple[str, ...]

    @property
    def initial(self) -> int:
        return 0

    @property
    def rejecting(self) -> None:
        return None

    @property
    def size(self) -> int:
        return 1 << len(self.propositions)

    def is_accepting(self, state: int) -> bool:
        return state == (1 << len(self.propositions)) - 1

    def is_rejecting(self, state: int) -> bool:
        return False

    def step_mask(self, state: int, mask: int) -> int:
        return state | mask


@dataclass(frozen=True)
class Sequenced:
    """F(p0 & F(p1 & F(...))): the state counts the propositions met in order."""

    propositions: tuple[str, ...]

    initial = 0
    rejecting = None

    @property
    def size(self) -> int:
        return len(self.propositions) + 1

    def is_accepting(self, state: int) -> bool:
        return state == len(self.propositions)

    def is_rejecting(self, state: int) -> bool:
        return False

    def step_mask(self, state: int, mask: int) -> int:
        while state < len(self.propositions) and mask >> state & 1:
            state += 1
        return state


@dataclass(frozen=True)
class Never:
    """F(p0 & p1) over propositions that cannot hold together: a DFA with no reachable goal."""

    propositions: tuple[str, ...]

    initial = 0
    rejecting = None
    size = 2

    def is_accepting(self, state: int) -> bool:
        return state == 1

    def is_rejecting(self, state: int) -> bool:
        return False

    def step_mask(self, state: int, mask: int) -> int:
        full = (1 << len(self.propositions)) - 1
        return 1 if state == 1 or mask & full == full else 0
