"""Formula progression: the residual obligation after reading one letter.

``progress(t, mask)`` is the textbook progression (used by
:class:`~ltlmanip.automaton.LazyDfa`). ``expand`` / ``restrict`` / ``unwrap``
split the same step into pieces so that :mod:`._symbolic` can progress a
state through all letters at once, one proposition at a time.
"""

from __future__ import annotations

from ltlmanip.automaton._terms import (
    AND,
    EVENTUALLY,
    FALSE,
    LIT,
    NEXT,
    OR,
    TRUE,
    UNTIL,
    Term,
    Terms,
    subterms,
)


def progress(terms: Terms, t: Term, mask: int) -> Term:
    """Residual of ``t`` after the letter ``mask`` (bit i set = proposition i holds)."""
    memo: dict[int, Term] = {}

    def into(u: Term) -> tuple[Term, ...]:
        return u.args if u.kind in (EVENTUALLY, UNTIL, AND, OR) else ()

    for u in subterms(t, into):
        k = u.kind
        if k in (TRUE, FALSE):
            out = u
        elif k == LIT:
            out = terms.true if bool(mask >> u.args[0] & 1) == u.args[1] else terms.false
        elif k == NEXT:
            out = u.args[0]
        elif k == EVENTUALLY:
            out = terms.disj((memo[u.args[0].uid], u))
        elif k == UNTIL:
            left, right = memo[u.args[0].uid], memo[u.args[1].uid]
            out = terms.disj((right, terms.conj((left, u))))
        elif k == AND:
            out = terms.conj(memo[c.uid] for c in u.args)
        else:
            out = terms.disj(memo[c.uid] for c in u.args)
        memo[u.uid] = out
    return terms.dnf(memo[t.uid])


class Stepper:
    """Memoised one-step unfolding over a :class:`Terms` table.

    ``expand(t)`` rewrites ``t`` so that every temporal operator sits under
    ``X`` (``F φ = φ | X F φ``, ``φ U ψ = ψ | (φ & X(φ U ψ))``); its literals
    then speak of the current letter only. ``restrict`` fixes one
    proposition; once no literal is left, ``unwrap`` drops the outer ``X``es
    and gives the residual. Each visits the subterms it has not memoised yet
    in uid order (children first), without recursion.
    """

    def __init__(self, terms: Terms):
        self.terms = terms
        self._expand: dict[int, Term] = {}
        self._restrict: dict[tuple[int, int, bool], Term] = {}
        self._unwrap: dict[int, Term] = {}

    def expand(self, t: Term) -> Term:
        memo, T = self._expand, self.terms
        hit = memo.get(t.uid)
        if hit is not None:
            return hit

        def into(u: Term) -> list[Term]:
            if u.kind not in (EVENTUALLY, UNTIL, AND, OR):
                return []
            return [c for c in u.args if c.uid not in memo]

        for u in subterms(t, into):
            if u.uid in memo:
                continue
            k = u.kind
            if k in (TRUE, FALSE, LIT, NEXT):
                out = u
            elif k == EVENTUALLY:
                out = T.disj((memo[u.args[0].uid], T.next(u)))
            elif k == UNTIL:
                left, right = memo[u.args[0].uid], memo[u.args[1].uid]
                out = T.disj((right, T.conj((left, T.next(u)))))
            elif k == AND:
                out = T.conj(memo[c.uid] for c in u.args)
            else:
                out = T.disj(memo[c.uid] for c in u.args)
            memo[u.uid] = out
        return memo[t.uid]

    def restrict(self, e: Term, prop: int, value: bool) -> Term:
        """``e`` with proposition ``prop`` fixed to ``value`` (``e`` expanded)."""
        if not e.cur >> prop & 1:
            return e
        memo, T = self._restrict, self.terms
        hit = memo.get((e.uid, prop, value))
        if hit is not None:
            return hit

        def into(u: Term) -> list[Term]:
            if u.kind not in (AND, OR):
                return []
            return [c for c in u.args if c.cur >> prop & 1 and (c.uid, prop, value) not in memo]

        def get(c: Term) -> Term:
            return memo[(c.uid, prop, value)] if c.cur >> prop & 1 else c

        for u in subterms(e, into):
            key = (u.uid, prop, value)
            if key in memo:
                continue
            if u.kind == LIT:
                out = T.true if u.args[1] == value else T.false
            elif u.kind == AND:
                out = T.conj(get(c) for c in u.args)
            else:
                out = T.disj(get(c) for c in u.args)
            memo[key] = out
        return memo[(e.uid, prop, value)]

    def unwrap(self, e: Term) -> Term:
        """The residual of an expanded term without current literals."""
        memo = self._unwrap
        hit = memo.get(e.uid)
        if hit is not None:
            return hit

        def into(u: Term) -> list[Term]:
            return [c for c in u.args if c.uid not in memo] if u.kind in (AND, OR) else []

        for u in subterms(e, into):
            if u.uid in memo:
                continue
            k = u.kind
            if k in (TRUE, FALSE):
                out = u
            elif k == NEXT:
                out = u.args[0]
            elif k == AND:
                out = self.terms.conj(memo[c.uid] for c in u.args)
            elif k == OR:
                out = self.terms.disj(memo[c.uid] for c in u.args)
            else:
                raise AssertionError(f"unwrap of a term with current literals: kind {k}")
            memo[u.uid] = out
        return memo[e.uid]
