"""Reduced ordered decision diagrams with integer leaves (multi-terminal BDDs).

A node is an int: ``leaf(v) = -1 - v`` for a leaf with value ``v >= 0``, an
index ``>= 0`` into the table for a test ``(var, low, high)``. Variables are
tested in increasing order and no node has ``low == high``, so two diagrams
of one table denote the same function iff they are the same int.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator


def leaf(value: int) -> int:
    """The node of the constant function ``value``."""
    return -1 - value


def leaf_value(node: int) -> int:
    return -1 - node


class Diagrams:
    """A unique table of decision nodes."""

    def __init__(self) -> None:
        self.var: list[int] = []
        self.low: list[int] = []
        self.high: list[int] = []
        self._unique: dict[tuple[int, int, int], int] = {}

    def node(self, var: int, low: int, high: int) -> int:
        """The node testing ``var``: ``low`` if it is false, ``high`` if true."""
        if low == high:
            return low
        key = (var, low, high)
        found = self._unique.get(key)
        if found is None:
            found = len(self.var)
            self._unique[key] = found
            self.var.append(var)
            self.low.append(low)
            self.high.append(high)
        return found

    def evaluate(self, node: int, mask: int) -> int:
        """The leaf value for the assignment ``mask`` (bit i = variable i)."""
        while node >= 0:
            node = self.high[node] if mask >> self.var[node] & 1 else self.low[node]
        return leaf_value(node)

    def relabel(self, root: int, f: Callable[[int], int], memo: dict[int, int]) -> int:
        """The diagram with every leaf value ``v`` replaced by ``f(v)`` (reduced again).

        A node's children have smaller indices, so the nodes not in ``memo`` are
        relabelled in increasing index order, without recursion."""
        if root < 0:
            return leaf(f(leaf_value(root)))
        if root in memo:
            return memo[root]
        todo, stack = {root}, [root]
        while stack:
            n = stack.pop()
            for c in (self.low[n], self.high[n]):
                if c >= 0 and c not in memo and c not in todo:
                    todo.add(c)
                    stack.append(c)
        for n in sorted(todo):
            lo, hi = self.low[n], self.high[n]
            lo = leaf(f(leaf_value(lo))) if lo < 0 else memo[lo]
            hi = leaf(f(leaf_value(hi))) if hi < 0 else memo[hi]
            memo[n] = self.node(self.var[n], lo, hi)
        return memo[root]

    def path_counts(self, roots: list[int]) -> list[int]:
        """Root-to-leaf paths of each root (what :meth:`paths` would yield), counted
        without enumerating them."""
        todo: set[int] = set()
        stack = [r for r in roots if r >= 0]
        while stack:
            n = stack.pop()
            if n not in todo:
                todo.add(n)
                stack += [c for c in (self.low[n], self.high[n]) if c >= 0]
        count: dict[int, int] = {}
        for n in sorted(todo):
            lo, hi = self.low[n], self.high[n]
            count[n] = (1 if lo < 0 else count[lo]) + (1 if hi < 0 else count[hi])
        return [1 if r < 0 else count[r] for r in roots]

    def leaves(self, root: int) -> list[int]:
        """Leaf values of ``root``, in low-before-high order, each once."""
        out: dict[int, None] = {}
        seen: set[int] = set()
        stack = [root]
        while stack:
            n = stack.pop()
            if n < 0:
                out.setdefault(leaf_value(n), None)
            elif n not in seen:
                seen.add(n)
                stack.append(self.high[n])
                stack.append(self.low[n])
        return list(out)

    def paths(self, root: int) -> Iterator[tuple[int, int, int]]:
        """Every root-to-leaf path as ``(pos_mask, neg_mask, leaf value)``: disjoint cubes."""
        stack = [(root, 0, 0)]
        while stack:
            n, pos, neg = stack.pop()
            if n < 0:
                yield pos, neg, leaf_value(n)
                continue
            bit = 1 << self.var[n]
            stack.append((self.high[n], pos | bit, neg))
            stack.append((self.low[n], pos, neg | bit))
