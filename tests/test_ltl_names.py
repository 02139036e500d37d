"""Atoms checked against a scene's objects and labels."""

from __future__ import annotations

import pytest

from ltlmanip.errors import UnknownNameError
from ltlmanip.ltl import atoms, check_names, parse

OBJECTS, LABELS = ["cup", "plate"], ["cus1", "cus2", "trash"]


def test_atoms():
    assert atoms(parse("F (cup@cus1 & !plate@trash) U cup@cus1")) == {"cup@cus1", "plate@trash"}
    assert atoms(parse("true")) == frozenset()


def test_known_names_pass():
    check_names(parse("F cup@cus1 & F plate@trash"), OBJECTS, LABELS, source="s.ltl")


def test_unknown_object_lists_valid_objects():
    with pytest.raises(UnknownNameError) as info:
        check_names(parse("F cup@cus1 &\n F cpu@cus2"), OBJECTS, LABELS, source="s.ltl")
    message = str(info.value)
    assert message.startswith("s.ltl:2:4: in atom 'cpu@cus2': unknown object 'cpu'")
    assert "did you mean 'cup'?" in message and "valid objects: cup, plate" in message


def test_unknown_label_lists_valid_labels():
    with pytest.raises(
        UnknownNameError, match=r"unknown label 'bin'.*valid labels: cus1, cus2, trash"
    ):
        check_names(parse("F cup@bin"), OBJECTS, LABELS, source="s.ltl")


def test_no_labels_at_all():
    with pytest.raises(UnknownNameError, match=r"valid labels: \(none\)"):
        check_names(parse("F cup@bin"), OBJECTS, [], source="s.ltl")
