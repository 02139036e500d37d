"""Progress a state through all letters at once, as a decision diagram.

The transition function of a state ``t`` is the diagram over propositions
whose leaf for a letter is the residual term's uid. It is built by Shannon
expansion of ``expand(t)`` on the smallest proposition still occurring in it,
so propositions the residual does not depend on are never split on: a state
of ``F a1 & … & F ak`` over ``n`` propositions costs ``2^k`` leaves, not ``2^n``.
"""

from __future__ import annotations

from collections.abc import Callable

from ltlmanip.automaton._diagram import Diagrams, leaf
from ltlmanip.automaton._progress import Stepper
from ltlmanip.automaton._terms import Term, Terms

CHECK_EVERY = 4096
"""Expansion steps between two calls of the size-budget check."""


class SymbolicStep:
    """Builds transition diagrams (leaves = residual uids) and remembers the residuals."""

    def __init__(self, terms: Terms, diagrams: Diagrams, check: Callable[[], None] = lambda: None):
        self.check = check
        """Called every :data:`CHECK_EVERY` expansion steps (the builder's size budget)."""
        self.work = 0
        """Expansion steps so far, each weighted by the width (children + 1) of the term
        split: a measure of the time and memory the diagrams cost."""
        self.stepper = Stepper(terms)
        self.diagrams = diagrams
        self.residuals: dict[int, Term] = {}
        """uid -> residual term, for every leaf produced so far."""
        self._memo: dict[int, int] = {}

    def transitions(self, state: Term) -> int:
        """The diagram of ``letter -> uid of progress(state, letter)``."""
        return self._split(self.stepper.expand(state))

    def _split(self, root: Term) -> int:
        """Shannon expansion of ``root`` on an explicit stack (lowest variable first)."""
        memo, stepper = self._memo, self.stepper
        stack = [root]
        steps = 0
        while stack:
            steps += 1
            if steps % CHECK_EVERY == 0:
                self.check()
            e = stack[-1]
            self.work += 1 + len(e.args)
            if e.uid in memo:
                stack.pop()
                continue
            if e.cur == 0:
                residual = stepper.terms.dnf(stepper.unwrap(e))
                self.residuals[residual.uid] = residual
                memo[e.uid] = leaf(residual.uid)
                stack.pop()
                continue
            var = (e.cur & -e.cur).bit_length() - 1
            low = stepper.restrict(e, var, False)
            high = stepper.restrict(e, var, True)
            todo = [x for x in (high, low) if x.uid not in memo]
            if todo:
                stack += todo
                continue
            stack.pop()
            memo[e.uid] = self.diagrams.node(var, memo[low.uid], memo[high.uid])
        return memo[root.uid]
