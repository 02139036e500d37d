"""Plans: data model, assembly from the loop's result, JSON format, independent validation.

A lazy face (:mod:`ltlmanip._lazy`): the data model, the JSON format and the validator
are imported with the package; assembly (which imports the synergy loop), timing, the
exports and the plot at their first use, so ``validate`` never imports the planner.
"""

from typing import TYPE_CHECKING

from ltlmanip._lazy import lazy_face
from ltlmanip.plan._json import load_plan, plan_from_dict, plan_to_dict, write_plan
from ltlmanip.plan._model import (
    PLAN_FORMAT,
    PLAN_VERSION,
    READABLE_VERSIONS,
    ActionKind,
    Plan,
    PlanAction,
    PlanStatus,
    Totals,
    Trajectory,
)
from ltlmanip.plan._validate import ValidationReport, validate_plan

if TYPE_CHECKING:
    from ltlmanip.plan._assemble import (
        RunSettings,
        assemble_joint_plan,
        assemble_plan,
        joint_task_plan,
        replay_word,
        task_only_plan,
    )
    from ltlmanip.plan._clock import RobotTrack, robot_tracks, timed_trajectories
    from ltlmanip.plan._export import (
        EXPORT_FORMATS,
        EXPORT_UNITS,
        ExportUnit,
        joint_trajectories,
        trajectory_csv,
    )
    from ltlmanip.plan._plot import plot_joints
    from ltlmanip.plan._schedule import StepTimer, delayed
    from ltlmanip.plan._timer import MotionTimer

__getattr__, __dir__ = lazy_face(
    __name__,
    {
        "_assemble": (
            "RunSettings",
            "assemble_joint_plan",
            "assemble_plan",
            "joint_task_plan",
            "replay_word",
            "task_only_plan",
        ),
        "_clock": ("RobotTrack", "robot_tracks", "timed_trajectories"),
        "_export": (
            "EXPORT_FORMATS",
            "EXPORT_UNITS",
            "ExportUnit",
            "joint_trajectories",
            "trajectory_csv",
        ),
        "_plot": ("plot_joints",),
        "_schedule": ("StepTimer", "delayed"),
        "_timer": ("MotionTimer",),
    },
)

__all__ = [
    "EXPORT_FORMATS",
    "EXPORT_UNITS",
    "PLAN_FORMAT",
    "PLAN_VERSION",
    "READABLE_VERSIONS",
    "ActionKind",
    "ExportUnit",
    "MotionTimer",
    "Plan",
    "PlanAction",
    "PlanStatus",
    "RobotTrack",
    "RunSettings",
    "StepTimer",
    "Totals",
    "Trajectory",
    "ValidationReport",
    "assemble_joint_plan",
    "assemble_plan",
    "delayed",
    "joint_task_plan",
    "joint_trajectories",
    "load_plan",
    "plan_from_dict",
    "plan_to_dict",
    "plot_joints",
    "replay_word",
    "robot_tracks",
    "task_only_plan",
    "timed_trajectories",
    "trajectory_csv",
    "validate_plan",
    "write_plan",
]
