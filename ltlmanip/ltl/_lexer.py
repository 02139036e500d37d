"""Split spec text into tokens, each with its 1-based line and column.

Both our spellings and Spot's are read; a token's ``kind`` is the canonical
operator (``&&`` and ``/\\`` are both kind ``&``) and its ``text`` is what was
written, for error messages. ``#`` starts a comment that runs to the end of
the line; ``/* … */`` (nestable) is Spot's comment. Words are runs of ASCII
letters, digits and ``_``; a word directly followed by ``@`` and another word
is an atom ``obj@label``, and ``"obj@label"`` is the same atom quoted.

Words are split as Spot's lexer splits them. Where a formula is expected, a
word that starts with ``F``, ``G`` or ``X`` not followed by a digit starts with
that operator (``GFa@x`` is ``G F a@x``, ``Fcan@T1`` is ``F can@T1``; an object
named ``Glass`` must be quoted: ``"Glass@T1"``). Right after an atom or ``)``,
a word that starts with ``U``, ``R``, ``V``, ``W`` or ``M`` starts with that
binary operator (``a@x Ub@y`` is ``a@x U b@y``). Every other word must be a
keyword. ``X[!]`` is Spot's strong next (our ``X``); ``X[n]``, ``F[n..m]``,
``G[n..m]`` carry their bounds on the token (:mod:`._bounded`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ltlmanip.errors import SpecSyntaxError
from ltlmanip.ltl._bounded import BRACKET, Bounds, read_bounds

KEYWORDS = {
    "X": "X",
    "F": "F",
    "G": "G",
    "U": "U",
    "R": "R",
    "V": "R",
    "W": "W",
    "M": "M",
    "xor": "xor",
    "1": "true",
    "0": "false",
}
"""Words that are operators or constants -> token kind (``true``/``false`` in any case too)."""

SYMBOLS = {
    "<->": "<->",
    "<-->": "<->",
    "<=>": "<->",
    "↔": "<->",
    "⇔": "<->",
    "->": "->",
    "-->": "->",
    "=>": "->",
    "→": "->",
    "⟶": "->",
    "⇒": "->",
    "⟹": "->",
    "&": "&",
    "&&": "&",
    "/\\": "&",
    "∧": "&",
    "∩": "&",
    "|": "|",
    "||": "|",
    "\\/": "|",
    "+": "|",
    "∨": "|",
    "∪": "|",
    "^": "xor",
    "⊕": "xor",
    "!": "!",
    "~": "!",
    "¬": "!",
    "[]": "G",
    "□": "G",
    "⬜": "G",
    "◻": "G",
    "<>": "F",
    "◇": "F",
    "⋄": "F",
    "♢": "F",
    "()": "X",
    "○": "X",
    "◯": "X",
    "Ⓧ": "X",
    "(": "(",
    ")": ")",
}
"""Symbol spellings (ours and Spot's) -> token kind; the longest match wins."""

_BY_FIRST: dict[str, list[str]] = {}
for _sym in sorted(SYMBOLS, key=len, reverse=True):
    _BY_FIRST.setdefault(_sym[0], []).append(_sym)
_BRACKET = re.compile(r"\s*\[")
_QUOTED = re.compile(r'"([A-Za-z0-9_]+)@([A-Za-z0-9_]+)"')
_OPERAND_END = ("atom", ")")
"""Token kinds after which Spot reads U/R/V/W/M at the start of a word as operators."""
_BINARY_LETTERS = "URVWM"
_UNARY_LETTERS = "FGX"

ALLOWED = (
    'atoms obj@label or "obj@label", true/1, false/0, !/~, &/&&, |/||, xor/^, ->/=>, '
    "<->/<=>, X/X[!], F/<>, G/[], U, R/V, W, M, parentheses, # comments"
)


@dataclass(frozen=True)
class Token:
    """One token of a spec."""

    kind: str
    """'atom', 'end', a keyword ('F', 'true', ...) or a symbol ('&', '(', ...): the
    canonical spelling, whatever spelling was written."""
    text: str
    """The token as written (empty for 'end')."""
    line: int
    column: int
    bounds: Bounds | None = None
    """For Spot's bounded ``X[n]``, ``F[n..m]``, ``G[n..m]``: (n, m), m None = unbounded."""


def _is_word_char(ch: str) -> bool:
    return ch.isascii() and (ch.isalnum() or ch == "_")


def _starts_unary(word: str) -> bool:
    """Spot reads the first letter of ``word`` as F, G or X (not ``F1``, an atom name)."""
    return word[0] in _UNARY_LETTERS and not (len(word) > 1 and word[1].isdigit())


class _Scanner:
    def __init__(self, text: str, source: str):
        self.text, self.source = text, source
        self.pos, self.line, self.col = 0, 1, 1
        self.out: list[Token] = []

    def error(self, message: str, line: int, column: int) -> SpecSyntaxError:
        return SpecSyntaxError(
            message, source=self.source, text=self.text, line=line, column=column
        )

    def advance(self, n: int) -> None:
        for ch in self.text[self.pos : self.pos + n]:
            self.line, self.col = (self.line + 1, 1) if ch == "\n" else (self.line, self.col + 1)
        self.pos += n

    def peek(self) -> str:
        return self.text[self.pos] if self.pos < len(self.text) else ""

    def word(self) -> str:
        end = self.pos
        while end < len(self.text) and _is_word_char(self.text[end]):
            end += 1
        return self.text[self.pos : end]

    def tokens(self) -> list[Token]:
        while True:
            self.skip_blank()
            if self.pos >= len(self.text):
                self.out.append(Token(kind="end", text="", line=self.line, column=self.col))
                return self.out
            self.token()

    def skip_blank(self) -> None:
        while self.pos < len(self.text):
            ch = self.text[self.pos]
            if ch == "#":
                while self.pos < len(self.text) and self.text[self.pos] != "\n":
                    self.advance(1)
            elif self.text.startswith("/*", self.pos):
                self.skip_comment()
            elif ch.isspace():
                self.advance(1)
            else:
                return

    def skip_comment(self) -> None:
        line, col, depth = self.line, self.col, 0
        while self.pos < len(self.text):
            if self.text.startswith("/*", self.pos):
                depth += 1
                self.advance(2)
            elif self.text.startswith("*/", self.pos):
                depth -= 1
                self.advance(2)
                if depth == 0:
                    return
            else:
                self.advance(1)
        raise self.error("unclosed comment: '/*' without a matching '*/'", line, col)

    def emit(self, kind: str, text: str, line: int, col: int) -> None:
        self.out.append(Token(kind=kind, text=text, line=line, column=col))

    def token(self) -> None:
        line, col = self.line, self.col
        if self.peek() == '"':
            return self.quoted(line, col)
        for sym in _BY_FIRST.get(self.peek(), ()):
            if self.text.startswith(sym, self.pos):
                self.advance(len(sym))
                return self.emit(SYMBOLS[sym], sym, line, col)
        word = self.word()
        if not word:
            raise self.bad_char(line, col)
        self.advance(len(word))
        after_operand = bool(self.out) and self.out[-1].kind in _OPERAND_END
        peeled = ""
        if after_operand and word[0] in _BINARY_LETTERS and word not in KEYWORDS:
            self.emit(KEYWORDS[word[0]], word[0], line, col)
            peeled, word, col = word[0], word[1:], col + 1
        self.operand_word(word, line, col, peeled)

    def operand_word(self, word: str, line: int, col: int, peeled: str = "") -> None:
        """Tokens of ``word`` (already consumed), read where a formula is expected;
        ``peeled``: the operator letters already split off its front."""
        while word:
            if word.lower() in ("true", "false") and self.peek() != "@":
                return self.emit(word.lower(), word, line, col)
            if _starts_unary(word):
                self.emit(word[0], word[0], line, col)
                peeled += word[0]
                word, col = word[1:], col + 1
                continue
            if self.peek() == "@":
                return self.atom(word, line, col)
            if word in KEYWORDS:
                return self.emit(KEYWORDS[word], word, line, col)
            raise self.not_a_word(word, line, col, peeled)
        if self.peek() == "@":
            self.advance(1)
            name = f"{peeled[-1]}@{self.word()}"
            raise self.error(
                f"'{peeled[-1]}' directly before '@' is read as an operator, as Spot reads "
                "F, G and X at the start of a word; quote an object name that starts "
                f'with F, G or X: "{name}"',
                line,
                col - 1,
            )
        self.bracket_after(peeled[-1])

    def bracket_after(self, op: str) -> None:
        """Spot's ``X[!]`` (strong next, our X) and bounded ``X[n]``, ``F[n..m]``, ``G[n..m]``."""
        opening = _BRACKET.match(self.text, self.pos)
        if opening is None or self.text.startswith("[]", opening.end() - 1):
            return
        match = BRACKET.match(self.text, self.pos)
        self.advance(opening.end() - 1 - self.pos)
        if match is None:
            raise self.error(
                f"after '{op}', '[' starts one of Spot's X[!], X[n], F[n..m], G[n..m] "
                "(n, m: numbers; F[n..] unbounded)",
                self.line,
                self.col,
            )
        bounds: Bounds | str | None = None
        if not (op == "X" and match.group("lo") is None and match.group("sep") is None):
            bounds = read_bounds(op, match)
        elif not match.group("bang"):
            bounds = f"'X{match.group(0).strip()}': X[n] needs a count (X[] is X G, X[!] is X)"
        if isinstance(bounds, str):
            raise self.error(bounds, self.line, self.col)
        last = self.out[-1]
        text = last.text + match.group(0).strip()
        self.out[-1] = Token(
            kind=last.kind, text=text, line=last.line, column=last.column, bounds=bounds
        )
        self.advance(match.end() - self.pos)

    def not_a_word(self, word: str, line: int, col: int, peeled: str) -> SpecSyntaxError:
        read = (
            f" (Spot's lexer reads '{peeled}{word}' as '{' '.join(peeled)} {word}': "
            "F, G, X at the start of a word where a formula is expected, and U, R, V, W, M "
            "right after an atom or ')', are operators)"
            if peeled
            else ""
        )
        return self.error(
            f"'{word}' is neither an atom nor an operator{read}: atoms are written "
            'obj@label (or "obj@label"); allowed: ' + ALLOWED,
            line,
            col,
        )

    def atom(self, obj: str, line: int, col: int) -> None:
        self.advance(1)
        label = self.word()
        if not label:
            raise self.error(
                f"expected a label after '{obj}@' (letters, digits, _)", self.line, self.col
            )
        self.advance(len(label))
        self.emit("atom", f"{obj}@{label}", line, col)

    def quoted(self, line: int, col: int) -> None:
        match = _QUOTED.match(self.text, self.pos)
        if match is not None:
            self.advance(match.end() - self.pos)
            return self.emit("atom", f"{match.group(1)}@{match.group(2)}", line, col)
        end = self.text.find('"', self.pos + 1)
        if end < 0 or "\n" in self.text[self.pos : end]:
            raise self.error('unclosed \'"\': a quoted atom is "obj@label"', line, col)
        raise self.error(
            f"a quoted atom is \"obj@label\" (letters, digits and _ on each side of '@'), "
            f"found {self.text[self.pos : end + 1]}",
            line,
            col,
        )

    def bad_char(self, line: int, col: int) -> SpecSyntaxError:
        ch = self.text[self.pos]
        if ch == "@":
            return self.error("expected an object name before '@'", line, col)
        hints = {
            "-": " (did you mean '->'?)",
            "<": " (did you mean '<->' or '<>'?)",
            "=": " (did you mean '=>' or '<=>'?)",
            "[": " (did you mean '[]', always, or X[!], strong next?)",
            "/": " (did you mean '/\\' or '/* comment */'?)",
            "\\": " (did you mean '\\/'?)",
        }
        return self.error(
            f"unexpected character {ch!r}{hints.get(ch, '')}; allowed: {ALLOWED}", line, col
        )


def tokenize(text: str, source: str) -> list[Token]:
    """All tokens of ``text``, ending with one 'end' token."""
    return _Scanner(text, source).tokens()
