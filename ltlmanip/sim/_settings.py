"""Physics-replay settings: simulation, controller gains and pass tolerances."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SimSettings:
    """How the plan is simulated and judged. The defaults are what ``validate --physics`` uses."""

    timestep: float = 0.002
    """MuJoCo step in seconds (implicit-fast integrator)."""
    bandwidth: float = 20.0
    """Natural frequency (Hz) of each joint's PD loop: ``kp = I ω²``, ``kv = 2 ζ I ω`` with ``I``
    the joint's inertia (mass-matrix diagonal) at the start configuration."""
    damping_ratio: float = 1.0
    """ζ of each joint's PD loop (1: critically damped)."""
    armature: float = 0.1
    """Rotor inertia added to each planning joint whose URDF gives none (kg·m², or kg)."""
    gravity_compensation: bool = True
    """The arm's controller cancels gravity on its links (as the Panda's does); objects fall."""
    settle: float = 0.5
    """Seconds simulated after the last action, arm holding still, before objects are measured."""
    tracking_tolerance: float = 0.02
    """Max distance (m) between the planned and the simulated TCP for a pass."""
    rest_tolerance: float = 0.01
    """Max distance (m) between where an object ends and where the plan puts it, for a pass."""
    grasp_tolerance: float = 0.02
    """At a grasp's contact, the object must be within this distance (m) of where the grasp
    pose puts it relative to the simulated gripper, or the grasp misses (no weld)."""
    support_gap: float = 0.002
    """An obstacle within this distance (m) of an object resting at a location supports it there."""


DEFAULT_SETTINGS = SimSettings()
