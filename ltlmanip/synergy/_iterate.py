"""The loop both synergy loops share: search a guide, try it, learn, until done or out of time.

:func:`iterate` owns the iterations' bookkeeping (the searches' deadline, the time
limit, the :class:`IterationStats` of each iteration); the one-robot loop and the
joint loop give it only what differs: how one guide is tried.
"""

from __future__ import annotations

import enum
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from ltlmanip.errors import PlanningTimeoutError
from ltlmanip.synergy._stats import IterationStats


class LoopStatus(enum.Enum):
    COMPLETE = "complete"
    NO_PLAN = "no_plan"
    TIMEOUT = "timeout"


@dataclass
class Iteration:
    """Mutable per-iteration counters, frozen into IterationStats at the end."""

    tried: int = 0
    solved: int = 0
    timed_out: int = 0
    cached: int = 0
    infeasible: int = 0
    banned: int = 0
    motion_time: float = 0.0
    changes: list[dict] = field(default_factory=list)

    def change(self, what: str, status: str, spent: float, n: int, weight) -> None:
        """Record what the loop learned about one segment, step or action (plan.json
        ``weight_changes``)."""
        self.changes.append(
            {"segment": what, "status": status, "time": spent, "transitions": n, "weight": weight}
        )


Attempt = Callable[[object, Iteration, int], tuple[tuple, bool, int]]
"""``attempt(guide, it, iteration)`` -> (items solved, every item solved, items in all);
it counts into ``it`` (its ``motion_time`` included)."""


@dataclass(frozen=True)
class Iterated:
    """What :func:`iterate` found."""

    status: LoopStatus
    items: tuple
    """The last guide's items solved (all of them when COMPLETE)."""
    guide: object | None
    iterations: tuple[IterationStats, ...]
    task_time: float
    motion_time: float


def iterate(loop, attempt: Attempt) -> Iterated:
    """Run ``loop`` (its ``search``, ``abstraction``, ``dfa``, ``weights``, ``config`` with
    ``time_limit``, ``diagnostics`` and ``_start``) until a guide is solved, none exists
    or the time limit is reached; ``attempt`` tries one guide."""
    limit = loop.config.time_limit
    iterations: list[IterationStats] = []
    task_time = motion_time = 0.0
    guide, items = None, ()
    while True:
        n = len(iterations) + 1
        try:
            result = loop.search(
                loop.abstraction, loop.dfa, loop.weights, deadline=loop._start + limit
            )
        except PlanningTimeoutError:
            status = LoopStatus.TIMEOUT
            loop.diagnostics.append(
                f"time limit of {limit:g} s reached during the product search of iteration {n}"
            )
            break
        task_time += result.stats.time
        if result.guide is None:
            status = LoopStatus.NO_PLAN
            break
        guide = result.guide
        it = Iteration()
        items, done, total = attempt(guide, it, n)
        motion_time += it.motion_time
        iterations.append(
            IterationStats(
                iteration=n,
                guide_cost=guide.cost,
                generated=result.stats.generated,
                expanded=result.stats.expanded,
                task_time=result.stats.time,
                motion_time=it.motion_time,
                segments=total,
                tried=it.tried,
                solved=it.solved,
                timed_out=it.timed_out,
                cached=it.cached,
                infeasible=it.infeasible,
                weight_changes=tuple(it.changes),
                banned_pairs=it.banned,
            )
        )
        if done:
            status = LoopStatus.COMPLETE
            break
        if time.perf_counter() - loop._start >= limit:
            status = LoopStatus.TIMEOUT
            loop.diagnostics.append(f"time limit of {limit:g} s reached after {n} iterations")
            break
    return Iterated(
        status=status,
        items=tuple(items),
        guide=guide,
        iterations=tuple(iterations),
        task_time=task_time,
        motion_time=motion_time,
    )
