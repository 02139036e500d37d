"""Co-safe LTL -> minimal DFA (:func:`build_dfa`) and lazy stepping (:class:`LazyDfa`)."""

from ltlmanip.automaton._build import DEFAULT_MAX_SIZE, build_dfa
from ltlmanip.automaton._dfa import Cube, Dfa, Guard, Transition, guard_text
from ltlmanip.automaton._distances import UNREACHABLE
from ltlmanip.automaton._lazy import LazyDfa

__all__ = [
    "DEFAULT_MAX_SIZE",
    "UNREACHABLE",
    "Cube",
    "Dfa",
    "Guard",
    "LazyDfa",
    "Transition",
    "build_dfa",
    "guard_text",
]
