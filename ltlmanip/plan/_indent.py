"""Indented JSON text, the same characters as ``json.dumps(doc, indent=n)``, made faster.

With ``indent`` the standard library encodes in Python, one generator step per token;
without it, in C. A plan's document is mostly short lists of floats (a trajectory
point's positions, velocities, accelerations), so :func:`dumps_indented` walks the
containers in Python, as ``json`` does, and hands every list of plain numbers to the C
encoder, then breaks its ``", "`` separators into indented lines (a number's text holds
no ``", "``). Everything else is encoded as ``json`` encodes it; ``tests/test_plan_indent.py``
holds the two equal on generated documents.
"""

from __future__ import annotations

import json
from json.encoder import encode_basestring_ascii

_compact = json.JSONEncoder().encode
"""``json.dumps`` without indent (the C encoder), for lists of plain numbers."""


def dumps_indented(doc: object, indent: int = 1) -> str:
    """``json.dumps(doc, indent=indent)``: str keys and values, ints, floats (NaN and the
    infinities as ``json`` writes them), bools, None, lists, tuples and dicts."""
    out: list[str] = []
    _encode(doc, 0, " " * indent, out)
    return "".join(out)


def _floats(items: list | tuple, sep: str) -> str | None:
    """The items' texts joined by ``sep`` if every one is a finite float, else None."""
    try:
        text = sep.join(map(float.__repr__, items))  # json's text of a float
    except TypeError:  # not a float
        return None
    return None if "n" in text else text  # 'nan', 'inf': json writes NaN, Infinity


def _encode(obj: object, depth: int, step: str, out: list[str]) -> None:
    """Append ``obj``'s text at nesting ``depth`` (``step`` is one level's indent)."""
    if isinstance(obj, str):
        out.append(encode_basestring_ascii(obj))
    elif isinstance(obj, (list, tuple)):
        if not obj:
            out.append("[]")
            return
        inner = "\n" + step * (depth + 1)
        floats = _floats(obj, "," + inner)
        if floats is not None:
            out.append("[" + inner + floats)
        else:
            out.append("[")
            for i, item in enumerate(obj):
                out.append(inner if i == 0 else "," + inner)
                _encode(item, depth + 1, step, out)
        out.append("\n" + step * depth + "]")
    elif isinstance(obj, dict):
        if not obj:
            out.append("{}")
            return
        inner = "\n" + step * (depth + 1)
        out.append("{")
        for i, (key, value) in enumerate(obj.items()):
            out.append(inner if i == 0 else "," + inner)
            out.append(_key(key) + ": ")
            _encode(value, depth + 1, step, out)
        out.append("\n" + step * depth + "}")
    elif type(obj) is float and "n" not in (text := float.__repr__(obj)):
        out.append(text)
    else:  # another number, a bool, None (or what json refuses, with json's error)
        out.append(_compact(obj))


def _key(key: object) -> str:
    """A dict key's text, as ``json`` writes it (keys that are not strings become strings)."""
    if isinstance(key, str):
        return encode_basestring_ascii(key)
    if key is None or isinstance(key, (bool, int, float)):
        return encode_basestring_ascii(_compact(key))
    raise TypeError(f"keys must be str, int, float, bool or None, not {type(key).__name__}")
