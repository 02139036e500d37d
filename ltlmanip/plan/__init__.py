"""Plans: data model, JSON format, independent validation."""

from ltlmanip.plan._json import load_plan, plan_from_dict, plan_to_dict, write_plan
from ltlmanip.plan._model import (
    PLAN_FORMAT,
    PLAN_VERSION,
    READABLE_VERSIONS,
    IterationStats,
    Plan,
    PlanAction,
    PlanStatus,
    Totals,
    Trajectory,
)

__all__ = [
    "PLAN_FORMAT",
    "PLAN_VERSION",
    "READABLE_VERSIONS",
    "IterationStats",
    "Plan",
    "PlanAction",
    "PlanStatus",
    "Totals",
    "Trajectory",
    "load_plan",
    "plan_from_dict",
    "plan_to_dict",
    "write_plan",
]
