"""OMPL's geometric planners by name, without importing OMPL (a backend that only
checks, as the validator's, checks a planner name but never plans)."""

from __future__ import annotations

PLANNER_NAMES = (
    "KPIECE1",
    "BKPIECE1",
    "LBKPIECE1",
    "RRT",
    "RRTConnect",
    "RRTstar",
    "PRM",
    "PRMstar",
)
"""The ``ompl.geometric`` planners a query may use (the CLI's ``--planner`` choices)."""
