"""Discrete abstractions of a scene: implicit graphs the product search walks.

:data:`ABSTRACTIONS` maps the ``--abstraction`` names to classes built as
``Cls(scene, propositions)``.
"""

from ltlmanip.abstraction._manipulation import ManipulationAbstraction
from ltlmanip.abstraction._naive import NaiveAbstraction
from ltlmanip.abstraction._protocol import (
    GRIPPER,
    Abstraction,
    AbstractState,
    Action,
    Moves,
)

ABSTRACTIONS: dict[str, type[ManipulationAbstraction] | type[NaiveAbstraction]] = {
    "manip": ManipulationAbstraction,
    "naive": NaiveAbstraction,
}
"""Registry name -> abstraction class."""

__all__ = [
    "ABSTRACTIONS",
    "GRIPPER",
    "AbstractState",
    "Abstraction",
    "Action",
    "ManipulationAbstraction",
    "Moves",
    "NaiveAbstraction",
]
