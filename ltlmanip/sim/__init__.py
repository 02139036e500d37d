"""Physics replay of a plan in MuJoCo (the only package that imports ``mujoco``), with
every robot of the scene in one model.

``mujoco`` is an optional dependency (``pip install 'ltlmanip[sim]'``): it is
imported when a model is built, and its absence raises
:class:`ltlmanip.errors.SimUnavailableError`.
"""

from ltlmanip.sim._build import build_sim
from ltlmanip.sim._model import GeomKind, SimModel, SimObject, SimRobot
from ltlmanip.sim._reference import sample as sample_reference
from ltlmanip.sim._replay import replay_plan
from ltlmanip.sim._report import ActionTrack, Contact, ObjectEnd, PhysicsReport, PhysicsStatus
from ltlmanip.sim._require import require_mujoco
from ltlmanip.sim._settings import SimSettings

__all__ = [
    "ActionTrack",
    "Contact",
    "GeomKind",
    "ObjectEnd",
    "PhysicsReport",
    "PhysicsStatus",
    "SimModel",
    "SimObject",
    "SimRobot",
    "SimSettings",
    "build_sim",
    "replay_plan",
    "require_mujoco",
    "sample_reference",
]
