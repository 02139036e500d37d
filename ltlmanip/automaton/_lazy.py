"""Step a formula's automaton lazily: progression memoised on (state, letter)."""

from __future__ import annotations

from ltlmanip import ltl
from ltlmanip.automaton._dfa import MemoStepping
from ltlmanip.automaton._progress import progress
from ltlmanip.automaton._terms import FALSE, TRUE, Term, Terms


class LazyDfa(MemoStepping):
    """The (unminimised) progression automaton of a co-safe formula, built on demand.

    States are numbered as they are discovered; state 0 is the formula itself
    and the residual ``false`` is numbered next, as :attr:`rejecting`. Same
    language as :func:`~ltlmanip.automaton.build_dfa`, same stepping interface;
    each step costs one progression of the state's residual, so a formula
    whose minimal DFA is exponential (``F a1 & … & F ak``) costs only the
    states a run or a search visits. Progression does not see every dead
    residual (``X X p & X X !p`` is dead but not ``false``): such a state
    simply never accepts.
    """

    def __init__(self, formula: ltl.Formula, *, source: str = "<formula>"):
        nnf = ltl.check_cosafe(formula, source=source)
        self.formula: ltl.Formula = nnf
        """The formula in negation normal form (state 0's residual)."""
        self.propositions: tuple[str, ...] = tuple(sorted(ltl.atoms(formula)))
        """Sorted propositions; bit i of a letter mask is ``propositions[i]``."""
        self._terms = Terms(self.propositions)
        self._index = {p: i for i, p in enumerate(self.propositions)}
        self._states: list[Term] = []
        self._number: dict[int, int] = {}
        self._rows: list[dict[int, int]] = []
        self.initial: int = self._state(self._terms.dnf(self._terms.from_nnf(nnf)))
        """The initial state (nothing read yet)."""
        self.rejecting: int = self._state(self._terms.false)
        """The state of the residual ``false`` (the initial one if the formula is false)."""

    def _state(self, term: Term) -> int:
        found = self._number.get(term.uid)
        if found is None:
            found = self._number[term.uid] = len(self._states)
            self._states.append(term)
            self._rows.append({})
        return found

    @property
    def num_states(self) -> int:
        """States discovered so far (the rejecting one included)."""
        return len(self._states)

    @property
    def size(self) -> int:
        """States discovered so far, without the rejecting one: not minimised, so not
        |Aφ|; what a search that stepped this automaton touched."""
        return len(self._states) - 1

    def state_label(self, state: int) -> str:
        """The residual formula of ``state``."""
        return str(self.residual(state))

    def residual(self, state: int) -> ltl.Formula:
        """The residual obligation of ``state`` (co-safe, in negation normal form): what a
        heuristic may split, e.g. a conjunction of eventualities into one per object."""
        return self._terms.to_formula(self._states[state])

    def _fill(self, state: int, mask: int) -> int:
        dst = self._state(progress(self._terms, self._states[state], mask))
        self._rows[state][mask] = dst
        return dst

    def is_accepting(self, state: int) -> bool:
        return self._states[state].kind == TRUE

    def is_rejecting(self, state: int) -> bool:
        return self._states[state].kind == FALSE
