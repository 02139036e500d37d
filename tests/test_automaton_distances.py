"""letters_to_accept and changes_to_accept against brute force over explicit letters."""

from __future__ import annotations

from collections import deque

import pytest
from _ltl_strategies import formula_and_words
from hypothesis import HealthCheck, given, settings

from ltlmanip.automaton import UNREACHABLE, build_dfa
from ltlmanip.ltl import parse


def _brute_letters(dfa) -> list[int]:
    masks = range(1 << len(dfa.propositions))
    out = []
    for q in range(dfa.num_states):
        dist, todo = {q: 0}, deque([q])
        while todo:
            s = todo.popleft()
            for m in masks:
                t = dfa.step_mask(s, m)
                if t not in dist:
                    dist[t] = dist[s] + 1
                    todo.append(t)
        out.append(min((d for s, d in dist.items() if dfa.is_accepting(s)), default=UNREACHABLE))
    return out


def _brute_changes(dfa) -> list[int]:
    """min over current letters of the fewest letter changes (0-1 BFS on (state, letter))."""
    masks = range(1 << len(dfa.propositions))
    out = []
    for q in range(dfa.num_states):
        dist = {(q, m): 0 for m in masks}
        todo = deque(dist)
        best = UNREACHABLE
        while todo:
            s, cur = node = todo.popleft()
            if dfa.is_accepting(s):
                best = min(best, dist[node])
                continue
            for m in masks:
                nxt, cost = (dfa.step_mask(s, m), m), dist[node] + (m != cur)
                if cost < dist.get(nxt, UNREACHABLE):
                    dist[nxt] = cost
                    todo.appendleft(nxt) if m == cur else todo.append(nxt)
        out.append(best)
    return out


@pytest.mark.parametrize(
    ("text", "letters", "changes"),
    [
        ("F a@x", (1, 0), (0, 0)),
        ("X X a@x", (3, 2, 1, UNREACHABLE, 0), (0, 0, 0, UNREACHABLE, 0)),
        ("F (a@x & X !a@x)", (2, 1, 0), (1, 0, 0)),
        ("F (a@x & X (!a@x & X a@x))", None, None),
    ],
)
def test_hand_checked(text, letters, changes):
    dfa = build_dfa(parse(text))
    if letters is not None:
        assert dfa.letters_to_accept == letters
        assert dfa.changes_to_accept == changes
    assert dfa.changes_to_accept[dfa.initial] == (2 if letters is None else changes[0])


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formula_and_words(max_props=3))
def test_match_brute_force(case):
    _, formula, _ = case
    dfa = build_dfa(formula)
    assert list(dfa.letters_to_accept) == _brute_letters(dfa)
    assert list(dfa.changes_to_accept) == _brute_changes(dfa)
