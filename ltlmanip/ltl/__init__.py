"""The spec language: co-safe LTL over atoms ``obj@label``.

Parse (:func:`parse`, :func:`parse_file`), check (:func:`check_cosafe`,
:func:`check_names`), inspect (:func:`atoms`, :func:`conjuncts`, :func:`postorder`) and
evaluate on finite words (:func:`evaluate`). ``str(formula)`` prints text that parses back to it.
"""

from ltlmanip.ltl._ast import (
    And,
    Atom,
    FalseF,
    Finally,
    Formula,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Release,
    StrongRelease,
    TrueF,
    Until,
    WeakUntil,
    Xor,
    atoms,
    conjuncts,
    postorder,
)
from ltlmanip.ltl._names import check_names
from ltlmanip.ltl._nnf import check_cosafe
from ltlmanip.ltl._parser import parse, parse_file
from ltlmanip.ltl._semantics import evaluate

__all__ = [
    "And",
    "Atom",
    "FalseF",
    "Finally",
    "Formula",
    "Globally",
    "Iff",
    "Implies",
    "Next",
    "Not",
    "Or",
    "Release",
    "StrongRelease",
    "TrueF",
    "Until",
    "WeakUntil",
    "Xor",
    "atoms",
    "check_cosafe",
    "check_names",
    "conjuncts",
    "evaluate",
    "parse",
    "parse_file",
    "postorder",
]
