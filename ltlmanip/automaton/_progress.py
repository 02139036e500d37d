"""Formula progression: the residual obligation after reading one letter.

``progress(t, mask)`` is the textbook recursive progression (used by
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
)


def progress(terms: Terms, t: Term, mask: int) -> Term:
    """Residual of ``t`` after the letter ``mask`` (bit i set = proposition i holds)."""
    memo: dict[int, Term] = {}

    def go(u: Term) -> Term:
        hit = memo.get(u.uid)
        if hit is not None:
            return hit
        k = u.kind
        if k in (TRUE, FALSE):
            out = u
        elif k == LIT:
            out = terms.true if bool(mask >> u.args[0] & 1) == u.args[1] else terms.false
        elif k == NEXT:
            out = u.args[0]
        elif k == EVENTUALLY:
            out = terms.disj((go(u.args[0]), u))
        elif k == UNTIL:
            out = terms.disj((go(u.args[1]), terms.conj((go(u.args[0]), u))))
        elif k == AND:
            out = terms.conj(go(c) for c in u.args)
        else:
            out = terms.disj(go(c) for c in u.args)
        memo[u.uid] = out
        return out

    return terms.dnf(go(t))


class Stepper:
    """Memoised one-step unfolding over a :class:`Terms` table.

    ``expand(t)`` rewrites ``t`` so that every temporal operator sits under
    ``X`` (``F φ = φ | X F φ``, ``φ U ψ = ψ | (φ & X(φ U ψ))``); its literals
    then speak of the current letter only. ``restrict`` fixes one
    proposition; once no literal is left, ``unwrap`` drops the outer ``X``es
    and gives the residual.
    """

    def __init__(self, terms: Terms):
        self.terms = terms
        self._expand: dict[int, Term] = {}
        self._restrict: dict[tuple[int, int, bool], Term] = {}
        self._unwrap: dict[int, Term] = {}

    def expand(self, t: Term) -> Term:
        hit = self._expand.get(t.uid)
        if hit is not None:
            return hit
        T, k = self.terms, t.kind
        if k in (TRUE, FALSE, LIT, NEXT):
            out = t
        elif k == EVENTUALLY:
            out = T.disj((self.expand(t.args[0]), T.next(t)))
        elif k == UNTIL:
            out = T.disj((self.expand(t.args[1]), T.conj((self.expand(t.args[0]), T.next(t)))))
        elif k == AND:
            out = T.conj(self.expand(c) for c in t.args)
        else:
            out = T.disj(self.expand(c) for c in t.args)
        self._expand[t.uid] = out
        return out

    def restrict(self, e: Term, prop: int, value: bool) -> Term:
        """``e`` with proposition ``prop`` fixed to ``value`` (``e`` expanded)."""
        if not e.cur >> prop & 1:
            return e
        key = (e.uid, prop, value)
        hit = self._restrict.get(key)
        if hit is not None:
            return hit
        T = self.terms
        if e.kind == LIT:
            out = T.true if e.args[1] == value else T.false
        elif e.kind == AND:
            out = T.conj(self.restrict(c, prop, value) for c in e.args)
        else:
            out = T.disj(self.restrict(c, prop, value) for c in e.args)
        self._restrict[key] = out
        return out

    def unwrap(self, e: Term) -> Term:
        """The residual of an expanded term without current literals."""
        hit = self._unwrap.get(e.uid)
        if hit is not None:
            return hit
        k = e.kind
        if k in (TRUE, FALSE):
            out = e
        elif k == NEXT:
            out = e.args[0]
        elif k == AND:
            out = self.terms.conj(self.unwrap(c) for c in e.args)
        elif k == OR:
            out = self.terms.disj(self.unwrap(c) for c in e.args)
        else:
            raise AssertionError(f"unwrap of a term with current literals: kind {k}")
        self._unwrap[e.uid] = out
        return out
