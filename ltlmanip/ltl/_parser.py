"""Parser of the spec language (operator precedence on explicit stacks).

Precedence and associativity are Spot's, loosest first: ``->`` and ``<->``
(one level, right-assoc), ``|`` (left), ``xor`` (left), ``&`` (left), ``U``
``R`` ``W`` ``M`` (one level, right-assoc), then the unary ``!``, ``X``,
``F``, ``G``, which bind tightest. A ``<->`` after a ``->`` of the same chain
(``a -> b <-> c``) is refused: Spot reads ``a -> (b <-> c)``, earlier
versions of this parser ``(a -> b) <-> c``, so it needs parentheses.
"""

from __future__ import annotations

from pathlib import Path

from ltlmanip.errors import InputError, SpecSyntaxError, not_utf8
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
_LEVEL_OF = {kind: level for level, (kinds, _) in enumerate(_LEVELS) for kind in kinds}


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
        """Operator precedence on explicit stacks (no Python recursion, any nesting depth):
        ``operands`` holds finished subformulas, ``ops`` pending operators and open
        parentheses; a pending operator is applied once one binding looser follows."""
        if self.tok.kind == "end":
            raise self.error("empty spec: expected a formula", self.tok)
        operands: list[Formula] = []
        ops: list[Token] = []
        groups: list[Token] = []
        """Open '(' tokens, innermost last."""
        implies: list[Token | None] = [None]
        """Per open group (the whole text first): the last '->' of its loosest chain."""
        while True:
            self.operand(operands, ops, groups, implies)
            tok = self.tok
            while tok.kind == ")" and groups:
                self.reduce(operands, ops, -1)
                ops.pop()
                groups.pop()
                implies.pop()
                self.take()
                tok = self.tok
            if tok.kind in _BINARY:
                level = _LEVEL_OF[tok.kind]
                if level == 0:
                    if tok.kind == "<->" and implies[-1] is not None:
                        raise self.ambiguous_iff(implies[-1], tok)
                    if tok.kind == "->":
                        implies[-1] = tok
                self.reduce(operands, ops, level)
                ops.append(self.take())
                continue
            if groups:
                opened = groups[-1]
                raise self.error(
                    f"expected ')' to close the '(' at line {opened.line}, column "
                    f"{opened.column}, found {self.describe(tok)}",
                    tok,
                )
            if tok.kind == ")":
                raise self.error("unmatched ')'", tok)
            if tok.kind != "end":
                raise self.error(
                    f"unexpected {self.describe(tok)} after a complete formula "
                    "(missing operator between two formulas?)",
                    tok,
                )
            self.reduce(operands, ops, -1)
            return operands[0]

    def operand(
        self,
        operands: list[Formula],
        ops: list[Token],
        groups: list[Token],
        implies: list[Token | None],
    ) -> None:
        """Read prefix operators and '(' up to an atom or constant, which goes on ``operands``."""
        while True:
            tok = self.tok
            if tok.kind in _UNARY:
                ops.append(self.take())
            elif tok.kind == "(":
                ops.append(self.take())
                groups.append(tok)
                implies.append(None)
            elif tok.kind == "atom":
                self.take()
                obj, label = tok.text.split("@")
                operands.append(Atom(obj, label, span=(tok.line, tok.column)))
                return
            elif tok.kind in ("true", "false"):
                self.take()
                span = (tok.line, tok.column)
                operands.append(TrueF(span=span) if tok.kind == "true" else FalseF(span=span))
                return
            else:
                raise self.error(self.expected_formula(), tok)

    @staticmethod
    def reduce(operands: list[Formula], ops: list[Token], level: int) -> None:
        """Apply the pending operators that bind tighter than a binary operator of
        ``level`` arriving next (-1: all of them, up to the innermost open '(')."""
        while ops and ops[-1].kind != "(":
            tok = ops[-1]
            span = (tok.line, tok.column)
            if tok.kind in _UNARY:  # prefix operators bind tightest
                ops.pop()
                operand = operands.pop()
                if tok.bounds is not None:
                    operands.append(expand_bounded(tok.kind, tok.bounds, operand, span))
                else:
                    operands.append(_UNARY[tok.kind](operand, span=span))
                continue
            own = _LEVEL_OF[tok.kind]
            if own < level or (own == level and _LEVELS[level][1]):
                return  # binds looser, or the same level grouped to the right
            ops.pop()
            right = operands.pop()
            operands.append(_BINARY[tok.kind](operands.pop(), right, span=span))

    def ambiguous_iff(self, implies: Token, iff: Token) -> SpecSyntaxError:
        return self.error(
            f"'{iff.text}' after '{implies.text}' needs parentheses: Spot groups '->' and "
            "'<->' to the right ('a -> b <-> c' is 'a -> (b <-> c)'), earlier versions of "
            "ltlmanip read '(a -> b) <-> c'; write the one you mean",
            iff,
        )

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
    except UnicodeDecodeError as err:
        raise InputError(f"{path}: {not_utf8(err)}; a spec is a text file in UTF-8") from None
    except OSError as err:
        raise InputError(f"{path}: cannot read spec file: {err}") from None
    return parse(text, source=str(path))
