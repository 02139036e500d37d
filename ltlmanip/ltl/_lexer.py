"""Split spec text into tokens, each with its 1-based line and column.

``#`` starts a comment that runs to the end of the line. Words are runs of
letters, digits and ``_``; a word directly followed by ``@`` and another word
is an atom ``obj@label``. Every other word must be a keyword.
"""

from __future__ import annotations

from dataclasses import dataclass

from ltlmanip.errors import SpecSyntaxError

KEYWORDS = ("X", "F", "G", "U", "true", "false")
SYMBOLS = ("<->", "->", "!", "&", "|", "(", ")")
ALLOWED = "atoms obj@label, true, false, !, &, |, ->, <->, X, F, G, U, parentheses, # comments"


@dataclass(frozen=True)
class Token:
    """One token of a spec."""

    kind: str
    """'atom', 'end', a keyword ('F', 'true', ...) or a symbol ('&', '(', ...)."""
    text: str
    """The token as written (empty for 'end')."""
    line: int
    column: int


def _is_word_char(ch: str) -> bool:
    return ch.isascii() and (ch.isalnum() or ch == "_")


class _Scanner:
    def __init__(self, text: str, source: str):
        self.text, self.source = text, source
        self.pos, self.line, self.col = 0, 1, 1

    def error(self, message: str, line: int, column: int) -> SpecSyntaxError:
        return SpecSyntaxError(
            message, source=self.source, text=self.text, line=line, column=column
        )

    def advance(self, n: int) -> None:
        for ch in self.text[self.pos : self.pos + n]:
            self.line, self.col = (self.line + 1, 1) if ch == "\n" else (self.line, self.col + 1)
        self.pos += n

    def word(self) -> str:
        end = self.pos
        while end < len(self.text) and _is_word_char(self.text[end]):
            end += 1
        return self.text[self.pos : end]

    def tokens(self) -> list[Token]:
        out: list[Token] = []
        while True:
            self.skip_blank()
            if self.pos >= len(self.text):
                out.append(Token("end", "", self.line, self.col))
                return out
            out.append(self.token())

    def skip_blank(self) -> None:
        while self.pos < len(self.text):
            ch = self.text[self.pos]
            if ch == "#":
                while self.pos < len(self.text) and self.text[self.pos] != "\n":
                    self.advance(1)
            elif ch.isspace():
                self.advance(1)
            else:
                return

    def token(self) -> Token:
        line, col = self.line, self.col
        for sym in SYMBOLS:
            if self.text.startswith(sym, self.pos):
                self.advance(len(sym))
                return Token(sym, sym, line, col)
        word = self.word()
        if not word:
            raise self.bad_char(line, col)
        self.advance(len(word))
        if self.pos < len(self.text) and self.text[self.pos] == "@":
            return self.atom(word, line, col)
        if word in KEYWORDS:
            return Token(word, word, line, col)
        raise self.error(
            f"'{word}' is neither an atom nor an operator: atoms are written obj@label, "
            "and X, F, G, U must be separated from what follows by a space or '('",
            line,
            col,
        )

    def atom(self, obj: str, line: int, col: int) -> Token:
        self.advance(1)
        label = self.word()
        if not label:
            raise self.error(
                f"expected a label after '{obj}@' (letters, digits, _)", self.line, self.col
            )
        self.advance(len(label))
        return Token("atom", f"{obj}@{label}", line, col)

    def bad_char(self, line: int, col: int) -> SpecSyntaxError:
        ch = self.text[self.pos]
        if ch == "@":
            return self.error("expected an object name before '@'", line, col)
        hints = {"-": " (did you mean '->'?)", "<": " (did you mean '<->'?)"}
        return self.error(
            f"unexpected character {ch!r}{hints.get(ch, '')}; allowed: {ALLOWED}", line, col
        )


def tokenize(text: str, source: str) -> list[Token]:
    """All tokens of ``text``, ending with one 'end' token."""
    return _Scanner(text, source).tokens()
