"""Recursive-descent parser of the spec language.

Precedence and associativity are Spot's, loosest first: ``->`` and ``<->``
(one level, right-assoc), ``|`` (left), ``xor`` (left), ``&`` (left), ``U``
``R`` ``W`` ``M`` (one level, right-assoc), then the unary ``!``, ``X``,
``F``, ``G``, which bind tightest. A ``<->`` after a ``->`` of the same chain
(``a -> b <-> c``) is refused: Spot reads ``a -> (b <-> c)``, earlier
versions of this parser ``(a -> b) <-> c``, so it needs parentheses.
"""

from __future__ import annotations

from pathlib import Path

from ltlmanip.errors import InputError, SpecSyntaxError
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
    _Binary,
)
from ltlmanip.ltl._bounded import expand as expand_bounded
from ltlmanip.ltl._lexer import Token, tokenize

_UNARY = {"!": Not, "X": Next, "F": Finally, "G": Globally}
_BINARY: dict[str, type[_Binary]] = {
    "->": Implies,
    "<->": Iff,
    "|": Or,
    "xor": Xor,
    "&": And,
    "U": Until,
    "R": Release,
    "W": WeakUntil,
    "M": StrongRelease,
}
_LEVELS: tuple[tuple[frozenset[str], bool], ...] = (
    (frozenset({"->", "<->"}), True),
    (frozenset({"|"}), False),
    (frozenset({"xor"}), False),
    (frozenset({"&"}), False),
    (frozenset({"U", "R", "W", "M"}), True),
)
"""Binary operator kinds and right-associativity, loosest first; index = level."""


class _Parser:
    def __init__(self, text: str, source: str):
        self.text, self.source = text, source
        self.tokens = tokenize(text, source)
        self.i = 0

    @property
    def tok(self) -> Token:
        return self.tokens[self.i]

    def error(self, message: str, tok: Token) -> SpecSyntaxError:
        return SpecSyntaxError(
            message, source=self.source, text=self.text, line=tok.line, column=tok.column
        )

    def parse(self) -> Formula:
        if self.tok.kind == "end":
            raise self.error("empty spec: expected a formula", self.tok)
        formula = self.binary(0)
        if self.tok.kind == ")":
            raise self.error("unmatched ')'", self.tok)
        if self.tok.kind != "end":
            raise self.error(
                f"unexpected {self.describe(self.tok)} after a complete formula "
                "(missing operator between two formulas?)",
                self.tok,
            )
        return formula

    def binary(self, level: int) -> Formula:
        if level == len(_LEVELS):
            return self.unary()
        ops, right_assoc = _LEVELS[level]
        left = self.binary(level + 1)
        if right_assoc:
            return self.right_chain(left, level)
        while self.tok.kind in ops:
            tok = self.take()
            right = self.binary(level + 1)
            left = _BINARY[tok.kind](left, right, span=(tok.line, tok.column))
        return left

    def right_chain(self, first: Formula, level: int) -> Formula:
        """``x0 op x1 op … xn`` grouped to the right, as Spot groups it."""
        operands: list[Formula] = [first]
        operators: list[Token] = []
        while self.tok.kind in _LEVELS[level][0]:
            tok = self.take()
            if tok.kind == "<->" and any(op.kind == "->" for op in operators):
                raise self.ambiguous_iff(operators[-1], tok)
            operators.append(tok)
            operands.append(self.binary(level + 1))
        out = operands[-1]
        for tok, left in zip(reversed(operators), reversed(operands[:-1]), strict=True):
            out = _BINARY[tok.kind](left, out, span=(tok.line, tok.column))
        return out

    def ambiguous_iff(self, implies: Token, iff: Token) -> SpecSyntaxError:
        return self.error(
            f"'{iff.text}' after '{implies.text}' needs parentheses: Spot groups '->' and "
            "'<->' to the right ('a -> b <-> c' is 'a -> (b <-> c)'), earlier versions of "
            "ltlmanip read '(a -> b) <-> c'; write the one you mean",
            iff,
        )

    def unary(self) -> Formula:
        tok = self.tok
        if tok.kind in _UNARY:
            self.take()
            span = (tok.line, tok.column)
            if tok.bounds is not None:
                return expand_bounded(tok.kind, tok.bounds, self.unary(), span)
            return _UNARY[tok.kind](self.unary(), span=span)
        return self.primary()

    def primary(self) -> Formula:
        tok = self.tok
        span = (tok.line, tok.column)
        if tok.kind == "atom":
            self.take()
            obj, label = tok.text.split("@")
            return Atom(obj, label, span=span)
        if tok.kind in ("true", "false"):
            self.take()
            return TrueF(span=span) if tok.kind == "true" else FalseF(span=span)
        if tok.kind == "(":
            self.take()
            inner = self.binary(0)
            if self.tok.kind != ")":
                raise self.error(
                    f"expected ')' to close the '(' at line {tok.line}, column {tok.column}, "
                    f"found {self.describe(self.tok)}",
                    self.tok,
                )
            self.take()
            return inner
        raise self.error(self.expected_formula(), tok)

    def expected_formula(self) -> str:
        tok, prev = self.tok, self.tokens[self.i - 1] if self.i else None
        after = f" after '{prev.text}'" if prev is not None else ""
        return (
            f"expected a formula{after}, found {self.describe(tok)}; a formula starts with "
            "an atom obj@label, true, false, '(', '!', 'X', 'F' or 'G' (Spot's 1, 0, ~, "
            "X[!], <>, [] too)"
        )

    @staticmethod
    def describe(tok: Token) -> str:
        return "the end of the input" if tok.kind == "end" else f"'{tok.text}'"

    def take(self) -> Token:
        tok = self.tok
        self.i += 1
        return tok


def parse(text: str, *, source: str = "<formula>") -> Formula:
    """Parse one formula; raise :class:`SpecSyntaxError` with file:line:col and a caret."""
    return _Parser(text, source).parse()


def parse_file(path: Path | str) -> Formula:
    """Parse the one formula of a ``.ltl`` file (``#`` comments, free whitespace)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: spec file not found") from None
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read spec file: {err}") from None
    return parse(text, source=str(path))
