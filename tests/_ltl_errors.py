"""The syntax error or co-safety refusal a spec text raises, for the tests of both spellings."""

from __future__ import annotations

import pytest

from ltlmanip.errors import NotCoSafeError, SpecSyntaxError
from ltlmanip.ltl import check_cosafe, parse


def syntax_error(text: str) -> SpecSyntaxError:
    """Parse ``text`` as file ``t.ltl`` and return the SpecSyntaxError it must raise."""
    with pytest.raises(SpecSyntaxError) as info:
        parse(text, source="t.ltl")
    return info.value


def not_cosafe(text: str) -> str:
    """Parse ``text``, check it as file ``s.ltl`` and return the NotCoSafeError message it
    must raise."""
    with pytest.raises(NotCoSafeError) as info:
        check_cosafe(parse(text), source="s.ltl")
    return str(info.value)
