"""Plans: data model, JSON format, independent validation."""

from ltlmanip.plan._json import load_plan, plan_from_dict, plan_to_dict, write_plan
from ltlmanip.plan._model import (
    PLAN_FORMAT,
    PLAN_VERSION,
    ActionKind,
    IterationStats,
    Plan,
    PlanAction,
    PlanStatus,
    Totals,
    Trajectory,
)
from ltlmanip.plan._validate import ValidationReport, letter_of, validate_plan

__all__ = [
    "PLAN_FORMAT",
    "PLAN_VERSION",
    "ActionKind",
    "IterationStats",
    "Plan",
    "PlanAction",
    "PlanStatus",
    "Totals",
    "Trajectory",
    "ValidationReport",
    "letter_of",
    "load_plan",
    "plan_from_dict",
    "plan_to_dict",
    "validate_plan",
    "write_plan",
]
