"""Hash-consed formulas in canonical simplified form: the states of the DFA.

A :class:`Terms` table builds every formula once, so structurally equal
formulas are the same object and compare by identity. Constructors simplify
with rules that are sound for the finite-trace semantics of
:mod:`ltlmanip.ltl._semantics` (``true`` also holds at the end of a trace), so
a residual that holds on the empty rest of a word is always the term ``true``:
``&``/``|`` are flattened, deduplicated and sorted, constants absorbed,
``p & !p`` is ``false``; ``F true = true``, ``F F φ = F φ``, ``X false =
false``, ``φ U true = true``, ``false U ψ = ψ``, ``true U ψ = F ψ``.
(``p | !p`` is *not* ``true``: it still needs a letter.)

Children are made before their parents, so they have smaller uids: every
transform here visits the subterms it needs in uid order (:func:`subterms`)
instead of recursing, and nesting depth is not limited by Python's stack.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from ltlmanip import ltl

TRUE, FALSE, LIT, NEXT, EVENTUALLY, UNTIL, AND, OR = range(8)


@dataclass(frozen=True, eq=False, slots=True)
class Term:
    """One canonical formula node; equal terms of one table are identical."""

    kind: int
    """TRUE, FALSE, LIT, NEXT, EVENTUALLY, UNTIL, AND or OR."""
    args: tuple
    """LIT: (prop index, positive); NEXT/EVENTUALLY: (φ,); UNTIL: (φ, ψ); AND/OR: children."""
    uid: int
    """Creation number within the table (children have smaller uids)."""
    cur: int
    """Bit mask of propositions in literals not under a temporal operator."""


def subterms(root: Term, into: Callable[[Term], Iterable[Term]]) -> list[Term]:
    """``root`` and the terms reachable from it through ``into`` (a term's children still
    to compute), each once, in uid order: children before their parents."""
    seen = {root.uid: root}
    stack = [root]
    while stack:
        for c in into(stack.pop()):
            if c.uid not in seen:
                seen[c.uid] = c
                stack.append(c)
    return [seen[k] for k in sorted(seen)]


class Terms:
    """A hash-consing table of terms over fixed propositions (bit i = ``props[i]``)."""

    def __init__(self, props: tuple[str, ...]):
        self.props = props
        self.index = {p: i for i, p in enumerate(props)}
        self._table: dict[tuple, Term] = {}
        self.true = self._make(TRUE, ())
        self.false = self._make(FALSE, ())
        self._dnf: dict[int, Term] = {}
        self._formulas: dict[int, ltl.Formula] = {}
        self._order: dict[int, str] = {}

    def _make(self, kind: int, args: tuple, cur: int = 0) -> Term:
        key = (kind, args)
        term = self._table.get(key)
        if term is None:
            term = Term(kind, args, len(self._table), cur)
            self._table[key] = term
        return term

    def lit(self, prop: int, positive: bool) -> Term:
        return self._make(LIT, (prop, positive), 1 << prop)

    def next(self, f: Term) -> Term:
        return f if f is self.false else self._make(NEXT, (f,))

    def eventually(self, f: Term) -> Term:
        if f.kind in (TRUE, FALSE, EVENTUALLY):
            return f
        return self._make(EVENTUALLY, (f,))

    def until(self, f: Term, g: Term) -> Term:
        if g.kind in (TRUE, FALSE) or f is self.false or f is g:
            return g
        if f is self.true:
            return self.eventually(g)
        return self._make(UNTIL, (f, g))

    def conj(self, parts) -> Term:
        return self._junction(AND, parts, self.true, self.false)

    def disj(self, parts) -> Term:
        return self._junction(OR, parts, self.false, self.true)

    def _junction(self, kind: int, parts, unit: Term, zero: Term) -> Term:
        seen: dict[int, Term] = {}
        for part in parts:
            for sub in part.args if part.kind == kind else (part,):
                if sub is zero:
                    return zero
                if sub is not unit:
                    seen[sub.uid] = sub
        if kind == AND and self._clash(seen.values()):
            return self.false
        if not seen:
            return unit
        if len(seen) == 1:
            return next(iter(seen.values()))
        children = tuple(seen[k] for k in sorted(seen))
        cur = 0
        for c in children:
            cur |= c.cur
        return self._make(kind, children, cur)

    @staticmethod
    def _clash(parts) -> bool:
        pos = neg = 0
        for p in parts:
            if p.kind == LIT:
                if p.args[1]:
                    pos |= 1 << p.args[0]
                else:
                    neg |= 1 << p.args[0]
        return bool(pos & neg)

    def dnf(self, t: Term) -> Term:
        """``t`` as a disjunction of conjunctions of temporal atoms (LIT, NEXT, EVENTUALLY,
        UNTIL), without subsumed clauses. Residuals are kept in this form: there are only
        finitely many over the subterms of a formula, so progression always terminates."""
        hit = self._dnf.get(t.uid)
        if hit is None:
            hit = self.disj(self.conj(clause) for clause in self._clauses(t))
            self._dnf[t.uid] = hit
        return hit

    def _clauses(self, t: Term) -> list[frozenset[Term]]:
        """The clauses of ``t``'s DNF, built bottom-up over its junctions."""
        clauses: dict[int, list[frozenset[Term]]] = {}

        def into(u: Term) -> tuple[Term, ...]:
            return u.args if u.kind in (AND, OR) else ()

        for u in subterms(t, into):
            if u.kind == TRUE:
                out: list[frozenset[Term]] = [frozenset()]
            elif u.kind == FALSE:
                out = []
            elif u.kind == OR:
                out = _minimal([c for child in u.args for c in clauses[child.uid]])
            elif u.kind == AND:
                base = frozenset(c for c in u.args if c.kind != OR)
                out = [] if self._clash(base) else [base]
                for child in u.args:
                    if child.kind == OR:
                        out = _minimal(
                            [
                                a | b
                                for a in out
                                for b in clauses[child.uid]
                                if not self._clash(a | b)
                            ]
                        )
            else:
                out = [frozenset((u,))]
            clauses[u.uid] = out
        return clauses[t.uid]

    def from_nnf(self, f: ltl.Formula) -> Term:
        """The term of a co-safe NNF formula (as :func:`ltlmanip.ltl.check_cosafe` returns)."""
        done: dict[int, Term] = {}
        for node in ltl.postorder(f):
            done[id(node)] = self._from_node(node, [done[id(c)] for c in node.children()])
        return done[id(f)]

    def _from_node(self, f: ltl.Formula, parts: list[Term]) -> Term:
        if isinstance(f, ltl.TrueF):
            return self.true
        if isinstance(f, ltl.FalseF):
            return self.false
        if isinstance(f, ltl.Atom):
            return self.lit(self.index[f.name], True)
        if isinstance(f, ltl.Not) and isinstance(f.operand, ltl.Atom):
            return self.lit(self.index[f.operand.name], False)
        if isinstance(f, ltl.And):
            return self.conj(parts)
        if isinstance(f, ltl.Or):
            return self.disj(parts)
        if isinstance(f, ltl.Next):
            return self.next(parts[0])
        if isinstance(f, ltl.Finally):
            return self.eventually(parts[0])
        if isinstance(f, ltl.Until):
            return self.until(parts[0], parts[1])
        if isinstance(f, ltl.StrongRelease):  # φ M ψ = ψ U (φ & ψ); ψ is one shared term
            left, right = parts
            return self.until(right, self.conj((left, right)))
        raise TypeError(f"not a co-safe NNF formula: {f}")

    def to_formula(self, t: Term) -> ltl.Formula:
        """The term as a spec-language formula (children of &, |: literals first, each
        kind in text order)."""
        done = self._formulas

        def into(u: Term) -> tuple[Term, ...]:
            return u.args if u.kind in (NEXT, EVENTUALLY, UNTIL, AND, OR) else ()

        for u in subterms(t, lambda u: [c for c in into(u) if c.uid not in done]):
            if u.uid not in done:
                done[u.uid] = self._to_node(u)
        return done[t.uid]

    def _to_node(self, t: Term) -> ltl.Formula:
        done = self._formulas
        if t.kind == TRUE:
            return ltl.TrueF()
        if t.kind == FALSE:
            return ltl.FalseF()
        if t.kind == LIT:
            obj, label = self.props[t.args[0]].split("@")
            atom = ltl.Atom(obj, label)
            return atom if t.args[1] else ltl.Not(atom)
        if t.kind in (NEXT, EVENTUALLY):
            unary = ltl.Next if t.kind == NEXT else ltl.Finally
            return unary(done[t.args[0].uid])
        if t.kind == UNTIL:
            return ltl.Until(done[t.args[0].uid], done[t.args[1].uid])
        op = ltl.And if t.kind == AND else ltl.Or
        lits = [c for c in t.args if c.kind == LIT]
        rest = [c for c in t.args if c.kind != LIT]
        if len(lits) > 1:
            lits.sort(key=self._text)
        if len(rest) > 1:  # the text of a temporal part is only made to break a tie
            rest.sort(key=self._text)
        parts = [done[c.uid] for c in lits + rest]
        out = parts[0]
        for p in parts[1:]:
            out = op(out, p)
        return out

    def _text(self, t: Term) -> str:
        """The text of a term made by :meth:`to_formula` (each made once)."""
        found = self._order.get(t.uid)
        if found is None:
            found = self._order[t.uid] = str(self._formulas[t.uid])
        return found


def _minimal(clauses: list[frozenset[Term]]) -> list[frozenset[Term]]:
    """The clauses not implied by another (drop duplicates and strict supersets)."""
    out: list[frozenset[Term]] = []
    for c in sorted(set(clauses), key=len):
        if not any(kept <= c for kept in out):
            out.append(c)
    return out
