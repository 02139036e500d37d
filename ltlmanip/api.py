"""The library entry point: plan a (scene file, spec file) problem.

``ltlmanip plan``, ``compare`` and ``batch`` all go through :func:`plan_files`.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PlanOptions:
    """Options of one planning run; None means 'the scene's [planner] setting'."""

    abstraction: str = "manip"
    """Abstraction registry name: 'manip' or 'naive'."""
    search: str = "dijkstra"
    """Product-search registry name."""
    planner: str | None = None
    """OMPL geometric planner name (scene default: KPIECE1)."""
    query_time: float | None = None
    """Seconds per motion-query attempt."""
    time_limit: float | None = None
    """Global time limit in seconds."""
    seed: int = 0
    """Seed for the motion planner's random number generator."""
    task_only: bool = False
    """Compute only the first guide (no motion planning)."""
