"""Hypothesis strategies: random co-safe formulas and finite words."""

from __future__ import annotations

from hypothesis import strategies as st

from ltlmanip import ltl


def atom_names(k: int) -> list[str]:
    return [f"p{i}@x" for i in range(k)]


def _atom(names: list[str]) -> st.SearchStrategy[ltl.Formula]:
    return st.sampled_from(names).map(lambda n: ltl.Atom(*n.split("@")))


def cosafe_formulas(names: list[str], max_leaves: int = 8) -> st.SearchStrategy[ltl.Formula]:
    """Co-safe formulas over ``names``, using every operator including G under negation.

    ``pos`` generates co-safe formulas, ``neg`` formulas whose negation is co-safe.
    """
    atom = _atom(names)
    consts = st.sampled_from([ltl.TrueF(), ltl.FalseF()])
    base = st.one_of(atom, atom.map(ltl.Not), consts)

    def extend(children):
        return st.one_of(
            st.tuples(children, children).map(lambda p: ltl.And(*p)),
            st.tuples(children, children).map(lambda p: ltl.Or(*p)),
            st.tuples(children, children).map(lambda p: ltl.Until(*p)),
            children.map(ltl.Next),
            children.map(ltl.Finally),
        )

    pos = st.recursive(base, extend, max_leaves=max_leaves)
    boolean = st.recursive(
        base,
        lambda c: st.one_of(
            st.tuples(c, c).map(lambda p: ltl.And(*p)),
            st.tuples(c, c).map(lambda p: ltl.Or(*p)),
            st.tuples(c, c).map(lambda p: ltl.Iff(*p)),
            c.map(ltl.Not),
        ),
        max_leaves=3,
    )
    sugar = st.one_of(
        st.tuples(boolean, pos).map(lambda p: ltl.Implies(*p)),
        pos.map(lambda f: ltl.Not(ltl.Globally(ltl.Not(f)))),
        pos.map(lambda f: ltl.Not(ltl.Next(ltl.Not(f)))),
        st.tuples(pos, pos).map(lambda p: ltl.Not(ltl.Or(ltl.Not(p[0]), ltl.Not(p[1])))),
    )
    return st.one_of(pos, pos, boolean, sugar)


def words(names: list[str], max_len: int = 7) -> st.SearchStrategy[list[frozenset[str]]]:
    letter = st.frozensets(st.sampled_from(names))
    return st.lists(letter, max_size=max_len)


def formula_and_words(max_props: int = 5):
    """(names, formula, list of words) over 2..max_props propositions."""
    return (
        st.integers(2, max_props)
        .map(atom_names)
        .flatmap(
            lambda names: st.tuples(
                st.just(names),
                cosafe_formulas(names),
                st.lists(words(names), min_size=1, max_size=6),
            )
        )
    )
