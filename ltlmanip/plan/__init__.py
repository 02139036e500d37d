"""Plans: data model, JSON format, independent validation."""

from ltlmanip.plan._export import (
    EXPORT_FORMATS,
    joint_trajectories,
    timed_trajectories,
    trajectory_csv,
)
from ltlmanip.plan._json import load_plan, plan_from_dict, plan_to_dict, write_plan
from ltlmanip.plan._model import (
    PLAN_FORMAT,
    PLAN_VERSION,
    READABLE_VERSIONS,
    ActionKind,
    IterationStats,
    Plan,
    PlanAction,
    PlanStatus,
    Totals,
    Trajectory,
)
from ltlmanip.plan._plot import plot_joints
from ltlmanip.plan._validate import ValidationReport, letter_of, validate_plan

__all__ = [
    "EXPORT_FORMATS",
    "PLAN_FORMAT",
    "PLAN_VERSION",
    "READABLE_VERSIONS",
    "ActionKind",
    "IterationStats",
    "Plan",
    "PlanAction",
    "PlanStatus",
    "Totals",
    "Trajectory",
    "ValidationReport",
    "joint_trajectories",
    "letter_of",
    "load_plan",
    "plan_from_dict",
    "plan_to_dict",
    "plot_joints",
    "timed_trajectories",
    "trajectory_csv",
    "validate_plan",
    "write_plan",
]
