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
    IterationStats,
    Plan,
    PlanAction,
    PlanStatus,
    Totals,
    Trajectory,
)

__all__ = [
    "EXPORT_FORMATS",
    "PLAN_FORMAT",
    "PLAN_VERSION",
    "READABLE_VERSIONS",
    "IterationStats",
    "Plan",
    "PlanAction",
    "PlanStatus",
    "Totals",
    "Trajectory",
    "joint_trajectories",
    "load_plan",
    "plan_from_dict",
    "plan_to_dict",
    "timed_trajectories",
    "trajectory_csv",
    "write_plan",
]
