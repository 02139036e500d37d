"""Spot's bounded operators ``X[n]``, ``F[n..m]``, ``G[n..m]`` (TSLF sugar).

As in Spot (``tl.pdf``, "Syntactic sugar"), they are rewritten when parsed:
``X[n] φ`` is ``X … X φ`` (n times), ``F[n..m] φ`` is ``X^n (φ | X (φ | … X
φ))`` with m - n nested ``X``, ``G[n..m] φ`` the same with ``&``, and ``F[n..]``
/ ``G[n..]`` are ``X^n F φ`` / ``X^n G φ``. The strong forms (``X[n!]``,
``F[n..m!]``) are the same here, since our ``X`` is strong next. Spot's range
separators ``..``, ``:``, ``,``, ``to`` and unbounded ends ``$``, ``inf`` or
nothing are read.
"""

from __future__ import annotations

import re

from ltlmanip.ltl._ast import And, Finally, Formula, Globally, Next, Or, Span

MAX_BOUND = 100
"""Largest count or range end accepted (the rewriting nests that many ``X``)."""

BRACKET = re.compile(
    r"\s*\[\s*(?P<lo>\d+)?\s*(?:(?P<sep>\.\.|:|,|to)\s*(?P<hi>\d+|\$|inf)?\s*)?(?P<bang>!?)\]"
)
"""``[n]``, ``[n..m]``, ``[n..]``, each optionally ending ``!]``; ``[!]`` is Spot's X[!]."""

Bounds = tuple[int, int | None]
"""(n, m) of ``X[n]`` (m = n), ``F[n..m]``, ``G[n..m]``; m None = unbounded."""


def read_bounds(op: str, match: re.Match[str]) -> Bounds | str:
    """The bounds written after ``op`` (``X``, ``F`` or ``G``), or what is wrong with them."""
    lo, sep, hi = match.group("lo"), match.group("sep"), match.group("hi")
    written = f"{op}{match.group(0).strip()}"
    if op == "X":
        if lo is None or sep is not None:
            return f"'{written}': X takes one count, X[n] (or X[!], strong next)"
        n = int(lo)
        return (n, n) if n <= MAX_BOUND else _too_large(written)
    if lo is None or sep is None:
        return f"'{written}': {op} takes a range, {op}[n..m] or {op}[n..] (Spot's {op}[n:m])"
    n, m = int(lo), None if hi in (None, "$", "inf") else int(hi)
    if max(n, m or 0) > MAX_BOUND:
        return _too_large(written)
    if m is not None and m < n:
        return f"'{written}': the range is empty ({n} > {m})"
    return (n, m)


def _too_large(written: str) -> str:
    return f"'{written}': counts and range ends above {MAX_BOUND} are not supported"


def expand(op: str, bounds: Bounds, operand: Formula, span: Span) -> Formula:
    """The formula Spot rewrites ``op[n..m] operand`` to (every new node gets ``span``)."""
    n, m = bounds
    if op == "X":
        inner = operand
    elif m is None:
        inner = (Finally if op == "F" else Globally)(operand, span=span)
    else:
        join = Or if op == "F" else And
        inner = operand
        for _ in range(m - n):
            inner = join(operand, Next(inner, span=span), span=span)
    for _ in range(n):
        inner = Next(inner, span=span)
    return inner
