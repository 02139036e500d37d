"""The part of the DFA a PDDL export needs: states, letters that can occur, steps.

Letters come from the relaxed graph of :mod:`ltlmanip.planning._relaxed`, a
superset of the letters any world state of the scene has; the states are
those reachable from the initial one on them.
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass

from ltlmanip.planning import RelaxedGraph, dfa_states


@dataclass(frozen=True)
class DfaTable:
    """A DFA restricted to the letters a scene can produce."""

    states: tuple[Hashable, ...]
    """Reachable states; index 0 is the initial state."""
    letters: tuple[int, ...]
    """Letter masks the scene can produce."""
    step: tuple[tuple[int, ...], ...]
    """``step[s][i]``: index of the state after reading ``letters[i]`` in state ``s``."""
    accepting: tuple[bool, ...]
    dead: tuple[bool, ...]
    """States from which no accepting state is reachable (no action leads there)."""

    @property
    def stutter_invariant(self) -> bool:
        """Whether reading a letter twice always equals reading it once."""
        return all(
            self.step[self.step[s][i]][i] == self.step[s][i]
            for s in range(len(self.states))
            for i in range(len(self.letters))
        )


def dfa_table(abstraction, dfa) -> DfaTable:
    letters = sorted(set(RelaxedGraph(abstraction).letters.tolist()))
    states, table = dfa_states(dfa, letters)
    accepting = [bool(dfa.is_accepting(q)) for q in states]
    live = list(accepting)
    changed = True
    while changed:
        changed = False
        for s, row in enumerate(table):
            if not live[s] and any(live[t] for t in row):
                live[s] = changed = True
    return DfaTable(
        states=tuple(states),
        letters=tuple(letters),
        step=tuple(tuple(r) for r in table),
        accepting=tuple(accepting),
        dead=tuple(not x for x in live),
    )
