"""Memoised bottom-up evaluation over a DAG without Python recursion.

``fold(root, key, split)`` is the explicit-stack form of

    def go(item):
        children, combine = split(item)
        return combine([go(c) for c in children])

with results memoised under ``key(item)``. ``split`` is called in the order
the recursion would call it (pre-order, children left to right), so an
error it raises names the same culprit.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import Generic, TypeVar

Item = TypeVar("Item")
Result = TypeVar("Result")

Split = Callable[[Item], tuple[Sequence[Item], Callable[[list[Result]], Result]]]


class _Frame(Generic[Item, Result]):
    __slots__ = ("children", "combine")

    def __init__(self, children: Sequence[Item], combine: Callable[[list[Result]], Result]):
        self.children, self.combine = children, combine


def fold(root: Item, key: Callable[[Item], Hashable], split: Split[Item, Result]) -> Result:
    """The value of ``root`` (see the module doc)."""
    done: dict[Hashable, Result] = {}
    pending: dict[Hashable, _Frame[Item, Result]] = {}
    stack = [root]
    while stack:
        item = stack[-1]
        k = key(item)
        if k in done:
            stack.pop()
            continue
        frame = pending.get(k)
        if frame is None:
            children, combine = split(item)
            frame = pending[k] = _Frame(children, combine)
            todo = [c for c in reversed(children) if key(c) not in done]
            if todo:
                stack.extend(todo)
                continue
        stack.pop()
        del pending[k]
        done[k] = frame.combine([done[key(c)] for c in frame.children])
    return done[key(root)]
