"""Check a formula's atoms against the objects and labels of a scene."""

from __future__ import annotations

from collections.abc import Iterable

from ltlmanip.errors import UnknownNameError
from ltlmanip.ltl._ast import Atom, Formula
from ltlmanip.ltl._lexer import _BINARY_LETTERS, _UNARY_LETTERS

_OPERATOR_LETTERS = set(_UNARY_LETTERS + _BINARY_LETTERS)
"""Letters Spot's lexer can split off the front of a word as operators."""


def check_names(
    formula: Formula, objects: Iterable[str], labels: Iterable[str], *, source: str
) -> None:
    """Raise :class:`UnknownNameError` for the first atom naming an unknown object or label.

    ``obj@label`` needs ``obj`` among ``objects`` and ``label`` among ``labels``;
    the error names the spec position and lists the valid names.
    """
    objects, labels = sorted(set(objects)), sorted(set(labels))
    for node in formula.walk():
        if not isinstance(node, Atom):
            continue
        where = f"{source}:{node.span[0]}:{node.span[1]}" if node.span else source
        where = f"{where}: in atom '{node.name}'"
        if node.obj not in objects:
            err = UnknownNameError("object", node.obj, objects, where=where)
            err.args = (err.args[0] + _fused_hint(node, objects),)
            raise err
        if node.label not in labels:
            raise UnknownNameError("label", node.label, labels, where=where)


def _fused_hint(atom: Atom, objects: list[str]) -> str:
    """A hint when a scene object was read as operator letters + ``atom`` (``Glass@T1`` as
    ``G lass@T1``; ``Robot@T1`` right after an atom as ``R obot@T1``)."""
    for name in objects:
        head = name[: len(name) - len(atom.obj)]
        if name.endswith(atom.obj) and head and set(head) <= _OPERATOR_LETTERS:
            fused = f"{name}@{atom.label}"
            spaced = f"{' '.join(head)} {atom.name}"
            return (
                f". The object {name!r} exists: Spot's syntax reads {fused} as {spaced} "
                "(F, G, X at the start of a word, and U, R, V, W, M right after an atom or "
                f"')', are operators); quote the atom: \"{fused}\""
            )
    return ""
