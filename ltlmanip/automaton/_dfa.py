"""The DFA as an immutable value: states, guards in DNF, and fast stepping."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cached_property

from ltlmanip.automaton._distances import changes_to_accept, letters_to_accept

JSON_FORMAT = "ltlmanip-dfa"
JSON_VERSION = 1


@dataclass(frozen=True)
class Cube:
    """A conjunction of literals: the letters where all of ``pos`` hold and none of ``neg``."""

    pos: frozenset[str]
    """Propositions that must hold."""
    neg: frozenset[str]
    """Propositions that must not hold."""

    def __str__(self) -> str:
        lits = sorted(self.pos) + [f"!{p}" for p in sorted(self.neg)]
        return " & ".join(sorted(lits, key=lambda s: s.lstrip("!"))) if lits else "true"

    def to_json(self) -> dict:
        return {"true": sorted(self.pos), "false": sorted(self.neg)}


Guard = tuple[Cube, ...]
"""A disjunction of cubes (disjunctive normal form); ``()`` is ``false``."""


def guard_text(guard: Guard) -> str:
    """A guard as a spec-language boolean formula."""
    if not guard:
        return "false"
    if len(guard) == 1:
        return str(guard[0])
    return " | ".join(f"({c})" if len(c.pos) + len(c.neg) > 1 else str(c) for c in guard)


@dataclass(frozen=True)
class Transition:
    """All letters leading from ``src`` to ``dst``."""

    src: int
    dst: int
    guard: Guard
    """The letters of this transition, in DNF."""


class MemoStepping:
    """Letter masks and memoised stepping, shared by :class:`Dfa` and ``LazyDfa``.

    A subclass provides ``initial``, ``_index`` (proposition -> bit), ``_rows``
    (per state, letter mask -> successor), ``_fill(state, mask)`` (compute,
    memoise and return a missing successor) and ``is_accepting``.
    """

    initial: int
    _index: dict[str, int]
    _rows: list[dict[int, int]]

    def _fill(self, state: int, mask: int) -> int:
        raise NotImplementedError

    def is_accepting(self, state: int) -> bool:
        raise NotImplementedError

    def mask(self, letter: Iterable[str]) -> int:
        """The bit mask of a letter; propositions not in ``propositions`` are ignored."""
        index = self._index
        return sum(1 << index[p] for p in set(letter) if p in index)

    def step(self, state: int, letter: Iterable[str]) -> int:
        """The successor of ``state`` on the letter (the set of propositions that hold)."""
        return self.step_mask(state, self.mask(letter))

    def step_mask(self, state: int, mask: int) -> int:
        """The successor of ``state`` on the letter ``mask`` (< 2**len(propositions)); memoised."""
        try:
            return self._rows[state][mask]
        except KeyError:
            return self._fill(state, mask)

    def accepts(self, word: Iterable[Iterable[str]]) -> bool:
        """Whether the run on ``word`` (a sequence of letters) ends accepting."""
        state = self.initial
        for letter in word:
            state = self.step(state, letter)
        return self.is_accepting(state)


@dataclass(frozen=True)
class Dfa(MemoStepping):
    """A complete deterministic automaton over letters = sets of propositions.

    Accepting states are sinks (a word is accepted once some prefix is), so
    ``accepts(word)`` is whether the run ends in an accepting state. Letters
    are also given as bit masks: bit ``i`` set iff ``propositions[i]`` holds.
    """

    propositions: tuple[str, ...]
    """Sorted propositions ``obj@label``; bit i of a letter mask is ``propositions[i]``."""
    initial: int
    """The initial state (nothing read yet)."""
    accepting: frozenset[int]
    """Accepting states (the residual ``true``); each is a sink."""
    rejecting: int | None
    """The rejecting sink (residual ``false``), or None if no word is ever rejected for good."""
    num_states: int
    """All states, including the rejecting sink; states are ``0 … num_states - 1``."""
    transitions: tuple[Transition, ...]
    """Every transition with a non-empty guard, sorted by (src, dst)."""
    state_labels: tuple[str, ...]
    """The residual formula of each state, as spec-language text."""
    _index: dict[str, int] = field(init=False, repr=False, compare=False, hash=False)
    _rows: list[dict[int, int]] = field(init=False, repr=False, compare=False, hash=False)
    _cubes: list[list[tuple[int, int, int]]] = field(
        init=False, repr=False, compare=False, hash=False
    )

    def __post_init__(self) -> None:
        self._validate()
        bit = {p: 1 << i for i, p in enumerate(self.propositions)}
        cubes: list[list[tuple[int, int, int]]] = [[] for _ in range(self.num_states)]
        masks: dict[frozenset[str], int] = {}

        def mask(names: frozenset[str]) -> int:
            found = masks.get(names)
            if found is None:
                unknown = names - bit.keys()
                if unknown:
                    raise ValueError(f"guard uses {sorted(unknown)}, not in {self.propositions}")
                found = masks[names] = sum(bit[p] for p in names)
            return found

        for t in self.transitions:
            row = cubes[t.src]
            for c in t.guard:
                row.append((mask(c.pos), mask(c.neg), t.dst))
        object.__setattr__(self, "_cubes", cubes)
        object.__setattr__(self, "_rows", [{} for _ in range(self.num_states)])
        object.__setattr__(self, "_index", {p: i for i, p in enumerate(self.propositions)})

    def _validate(self) -> None:
        n = self.num_states
        sinks = () if self.rejecting is None else (self.rejecting,)
        states = {self.initial, *self.accepting, *sinks}
        if len(self.state_labels) != n or any(not 0 <= s < n for s in states):
            raise ValueError(f"DFA states must be 0..{n - 1} with one label each")
        if list(self.propositions) != sorted(set(self.propositions)):
            raise ValueError("DFA propositions must be sorted and distinct")
        for t in self.transitions:
            if not (0 <= t.src < n and 0 <= t.dst < n):
                raise ValueError(f"transition {t.src} -> {t.dst} leaves the states 0..{n - 1}")

    @property
    def size(self) -> int:
        """|Aφ|: the number of states without the rejecting sink."""
        return self.num_states - (self.rejecting is not None)

    def _fill(self, state: int, mask: int) -> int:
        for pos, neg, dst in self._cubes[state]:
            if mask & pos == pos and not mask & neg:
                self._rows[state][mask] = dst
                return dst
        if self.rejecting is None:
            raise ValueError(f"DFA state {state} has no transition on letter mask {mask}")
        self._rows[state][mask] = self.rejecting
        return self.rejecting

    def is_accepting(self, state: int) -> bool:
        return state in self.accepting

    def is_rejecting(self, state: int) -> bool:
        """Whether ``state`` is the rejecting sink (no continuation is ever accepted)."""
        return state == self.rejecting

    @cached_property
    def letters_to_accept(self) -> tuple[int, ...]:
        """Per state: fewest further letters to reach acceptance (UNREACHABLE for the sink)."""
        return letters_to_accept(self.num_states, self.accepting, self._edges())

    @cached_property
    def changes_to_accept(self) -> tuple[int, ...]:
        """Per state: fewest letter changes on any accepted continuation (see ``_distances``)."""
        return changes_to_accept(self.num_states, self.accepting, self._cubes)

    def _edges(self) -> list[tuple[int, int]]:
        return [(t.src, t.dst) for t in self.transitions]

    def to_json(self) -> dict:
        """The documented JSON document (``docs/spec-language.md``)."""
        return {
            "format": JSON_FORMAT,
            "version": JSON_VERSION,
            "formula": self.state_labels[self.initial],
            "states": self.size,
            "num_states": self.num_states,
            "initial": self.initial,
            "accepting": sorted(self.accepting),
            "rejecting": self.rejecting,
            "propositions": list(self.propositions),
            "state_labels": list(self.state_labels),
            "transitions": [
                {"from": t.src, "to": t.dst, "guard": [c.to_json() for c in t.guard]}
                for t in self.transitions
            ],
        }

    def to_dot(self) -> str:
        """Graphviz text: accepting states double circles, the rejecting sink dashed."""
        lines = ["digraph dfa {", "  rankdir=LR;", '  __start [shape=point, label=""];']
        for s, label in enumerate(self.state_labels):
            shape = "doublecircle" if s in self.accepting else "circle"
            style = ", style=dashed, color=gray" if s == self.rejecting else ""
            lines.append(f'  {s} [shape={shape}, label="{s}\\n{_dot_escape(label)}"{style}];')
        lines.append(f"  __start -> {self.initial};")
        for t in self.transitions:
            lines.append(f'  {t.src} -> {t.dst} [label="{_dot_escape(guard_text(t.guard))}"];')
        lines.append("}")
        return "\n".join(lines) + "\n"


def _dot_escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')
