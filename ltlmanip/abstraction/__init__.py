"""Discrete abstractions of a scene: implicit graphs the product search walks.

:data:`ABSTRACTIONS` maps the ``--abstraction`` names to classes built as
``Cls(scene, propositions)``. :class:`JointAbstraction` is the several-robot
one (``style`` 'manip' or 'naive', ``cost`` 'makespan' or 'sum'); both kinds
offer :class:`SearchGraph`, what the product search needs.
"""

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
