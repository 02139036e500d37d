"""A memory budget for product searches, checked from node counts (cheap, deterministic).

A search's memory is almost all in a few containers whose sizes it knows:
the ``best`` and ``parent`` dicts (one entry per generated node), the heap
(one tuple per push) and, for A*, the successor lists of expanded nodes. The
bytes per item below were calibrated against the peak RSS of a run stopped
by the budget (bar phi2 clutter 8/20; CPython 3.11, 64-bit; the figures are in
``docs/benchmarks.md``) and rounded up, so the estimate errs high.
``resource.getrusage`` was not used: its peak RSS is per process and
never goes down, so a second search in one process (the synergy loop, the
benchmarks) could not be measured by it, and it counts the motion backend
too.
"""

from __future__ import annotations

from dataclasses import dataclass
from time import perf_counter

from ltlmanip.errors import PlanningTimeoutError, SearchMemoryError

DEFAULT_MAX_MEMORY = 4 * 1024**3
"""Default budget per search in bytes (4 GiB)."""
NODE_BYTES = 340
"""Per generated product node: its ``best`` and ``parent`` dict entries (keys, floats)."""
HEAP_BYTES = 160
"""Per heap entry (tuple, float f, counter int)."""
SUCCESSOR_BYTES = 170
"""Per cached successor of an expanded node (A*'s reuse lists)."""
CHECK_EVERY = 4096
"""Expansions between two budget (and deadline) checks."""
RELAXED_NODE_BYTES = 450
"""Per relaxed-graph node of the heuristic (its key tuple, index entry, letter; calibrated
on bar clutter 8/20), and a config's share before the nodes exist."""
RELAXED_EDGE_BYTES = 40
"""Per relaxed edge (source and target in lists, then numpy arrays)."""
VALUE_BYTES = 80
"""Per relaxed product node (DFA states x relaxed nodes): its value as a Python float in a
list, the numpy array and scipy's work arrays (measured 43-66 B at the peak)."""


@dataclass(frozen=True)
class BuildLimits:
    """What bounds building A*'s heuristic: the search's deadline and memory budget.

    The relaxed graph and its product with the DFA are built before the
    first expansion, and on a spec that names many objects they are what
    grows (configs are roughly the label classes to the power of the named
    objects), so they are held to the same limits as the search.
    """

    deadline: float | None = None
    """``time.perf_counter()`` value past which the build raises PlanningTimeoutError."""
    max_memory: float | None = DEFAULT_MAX_MEMORY
    """Bytes (None: no limit) past which it raises SearchMemoryError."""
    problem: str = ""
    """The problem's size for the messages ('8 objects, 20 locations (manip abstraction)')."""

    def check(self, what: str, used: int) -> None:
        """Raise if the deadline has passed or ``used`` bytes exceed the budget."""
        if self.deadline is not None and perf_counter() > self.deadline:
            raise PlanningTimeoutError(f"building the search heuristic ran out of time at {what}")
        if self.max_memory is not None and used > self.max_memory:
            raise SearchMemoryError(
                f"astar's heuristic stopped at the search's memory budget of "
                f"{format_bytes(self.max_memory)} (--max-memory): about {format_bytes(used)} "
                f"for {what}, on {self.problem}; its relaxation grows with the objects the "
                "spec names: name fewer, or give a larger --max-memory"
            )


NO_LIMITS = BuildLimits(max_memory=None)
"""No deadline, no memory budget (a heuristic built outside a search: tests, PDDL export)."""


def estimate(generated: int, heap: int, successors: int = 0) -> int:
    """Estimated bytes held by a search with these container sizes."""
    return generated * NODE_BYTES + heap * HEAP_BYTES + successors * SUCCESSOR_BYTES


def check_search(
    name: str, product, deadline: float | None, max_memory: float | None, generated: int,
    expanded: int, heap: int, successors: int = 0,
) -> None:  # fmt: skip
    """What a search checks every :data:`CHECK_EVERY` expansions: the deadline (raises
    :class:`PlanningTimeoutError`), then the memory estimate against ``max_memory`` bytes
    (raises :class:`SearchMemoryError` naming the problem's size)."""
    if deadline is not None and perf_counter() > deadline:
        raise PlanningTimeoutError(
            f"product search ran out of time after {generated} nodes generated"
        )
    if max_memory is None:
        return
    used = estimate(generated, heap, successors)
    if used > max_memory:
        problem = problem_size(product.abstraction, len(product.states))
        raise SearchMemoryError(
            f"{name} search stopped at its memory budget of {format_bytes(max_memory)} "
            f"(--max-memory): about {format_bytes(used)} in use after {generated:,} product "
            f"nodes generated and {expanded:,} expanded, with no guide yet, on {problem}; "
            "the product is too large for this search: try --search wastar --weight 2 "
            "(bounded), fewer objects or locations, or a larger --max-memory"
        )


def format_bytes(n: float) -> str:
    """'512 MiB', '4 GiB', '1.5 GiB'."""
    for unit, size in (("GiB", 1024**3), ("MiB", 1024**2), ("KiB", 1024)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def parse_bytes(text: str) -> int:
    """'4G', '4GiB', '512M', '2.5g', '1000000' -> bytes; ValueError for anything else."""
    s = text.strip().lower().removesuffix("ib").removesuffix("b")
    scale = {"k": 1024, "m": 1024**2, "g": 1024**3, "t": 1024**4}.get(s[-1:] if s else "", 1)
    number = s[:-1] if scale != 1 else s
    try:
        value = float(number)
    except ValueError:
        raise ValueError(
            f"not a memory size: {text!r} (give bytes or a number with K, M, G or T, e.g. 4G)"
        ) from None
    if not value > 0 or value * scale > 2**62:
        raise ValueError(f"a memory size must be positive and finite, got {text!r}")
    return int(value * scale)


def problem_size(abstraction, n_states: int | None = None) -> str:
    """'8 objects, 20 locations, 7 DFA states seen (manip abstraction)'."""
    lay = abstraction.layout
    states = "" if n_states is None else f", {n_states} DFA states seen"
    return (
        f"{len(lay.object_names)} objects, {len(lay.location_names)} locations"
        f"{states} ({abstraction.name} abstraction)"
    )
