"""Discrete abstractions of a scene: implicit graphs the product search walks.

:data:`ABSTRACTIONS` maps the ``--abstraction`` names to classes built as
``Cls(scene, propositions)``. :class:`JointAbstraction` is the several-robot
one (``style`` 'manip' or 'naive', ``cost`` 'makespan' or 'sum'); both kinds
offer :class:`SearchGraph`, what the product search needs.

A lazy face (:mod:`ltlmanip._lazy`): the several-robot names are imported at their
first use, so a one-robot run never builds the joint abstraction's classes.
"""

from typing import TYPE_CHECKING

from ltlmanip._lazy import lazy_face
from ltlmanip.abstraction._manipulation import ManipulationAbstraction
from ltlmanip.abstraction._naive import NaiveAbstraction
from ltlmanip.abstraction._protocol import (
    GRIPPER,
    Abstraction,
    AbstractState,
    Action,
    Moves,
    SearchGraph,
)

if TYPE_CHECKING:
    from ltlmanip.abstraction._joint import (
        MANIPULATION_COST,
        TIE_BREAK,
        JointAbstraction,
        JointStyle,
        StepCost,
        joint_steps,
    )
    from ltlmanip.abstraction._joint_state import (
        JointState,
        JointStep,
        RobotAction,
        RobotPosition,
        Stance,
        held_by,
    )

__getattr__, __dir__ = lazy_face(
    __name__,
    {
        "_joint": (
            "MANIPULATION_COST",
            "TIE_BREAK",
            "JointAbstraction",
            "JointStyle",
            "StepCost",
            "joint_steps",
        ),
        "_joint_state": (
            "JointState",
            "JointStep",
            "RobotAction",
            "RobotPosition",
            "Stance",
            "held_by",
        ),
    },
)

ABSTRACTIONS: dict[str, type[ManipulationAbstraction] | type[NaiveAbstraction]] = {
    "manip": ManipulationAbstraction,
    "naive": NaiveAbstraction,
}
"""Registry name -> abstraction class."""

__all__ = [
    "ABSTRACTIONS",
    "GRIPPER",
    "MANIPULATION_COST",
    "TIE_BREAK",
    "AbstractState",
    "Abstraction",
    "Action",
    "JointAbstraction",
    "JointState",
    "JointStep",
    "JointStyle",
    "ManipulationAbstraction",
    "Moves",
    "NaiveAbstraction",
    "RobotAction",
    "RobotPosition",
    "SearchGraph",
    "Stance",
    "StepCost",
    "held_by",
    "joint_steps",
]
