"""The syntax error a spec text raises, for the parser tests of both spellings."""

from __future__ import annotations

import pytest

from ltlmanip.errors import SpecSyntaxError
from ltlmanip.ltl import parse


def syntax_error(text: str) -> SpecSyntaxError:
    """Parse ``text`` as file ``t.ltl`` and return the SpecSyntaxError it must raise."""
    with pytest.raises(SpecSyntaxError) as info:
        parse(text, source="t.ltl")
    return info.value
