"""The plan file's indented JSON writer gives ``json.dumps(doc, indent=n)``'s exact text."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlmanip.plan._indent import dumps_indented

scalars = (
    st.none()
    | st.booleans()
    | st.integers(min_value=-(2**70), max_value=2**70)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=8)  # quotes, backslashes, control and non-ASCII characters
)
keys = st.text(max_size=6) | st.integers() | st.floats() | st.booleans() | st.none()
documents = st.recursive(
    scalars,
    lambda inner: (
        st.lists(inner, max_size=5)
        | st.lists(st.floats(), max_size=8)  # the plan's bulk: lists of floats, NaN included
        | st.tuples(inner, inner)
        | st.dictionaries(keys, inner, max_size=5)
    ),
    max_leaves=40,
)


@given(documents, st.integers(min_value=0, max_value=3))
def test_the_text_is_json_dumps_indented(doc, indent):
    assert dumps_indented(doc, indent) == json.dumps(doc, indent=indent)


def test_a_plan_shaped_document_round_trips():
    point = {"time": 0.5, "positions": [0.1, -2.5e-07, 3.0], "velocities": [0.0, 0.0, 0.0]}
    doc = {"actions": [{"trajectory": {"points": [point, point]}, "object": None}], "x": []}
    text = dumps_indented(doc)
    assert text == json.dumps(doc, indent=1)
    assert json.loads(text) == doc


def test_special_floats_and_refusals_as_json():
    assert dumps_indented([math.nan, math.inf, -math.inf, 1.0]) == json.dumps(
        [math.nan, math.inf, -math.inf, 1.0], indent=1
    )
    with pytest.raises(TypeError, match="not JSON serializable"):
        dumps_indented({"a": {1, 2}})
    with pytest.raises(TypeError, match="keys must be str, int, float, bool or None"):
        dumps_indented({(1, 2): 3})
