"""Which of a scene's robots a backend moves, which stand parked, and their configurations."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal

from ltlmanip.errors import RobotError, UnknownNameError
from ltlmanip.robot import RobotModel
from ltlmanip.scene import SOLE_ROBOT, RobotSpec, Scene
from ltlmanip.world import Config, Parked

ParkedSpec = Mapping[str, Config] | Literal["start"] | None
"""Robots a backend sees standing still in every check: robot name -> configuration,
``"start"`` (every other robot at its ``start``), or None (none)."""


def scene_where(scene: Scene) -> str:
    """How messages name the scene: its file, or its name."""
    return str(scene.path or scene.name)


def robot_key(scene: Scene, spec: RobotSpec, field: str, *, first: bool = True) -> str:
    """How a message names a key of ``spec``: ``robot.start`` in a ``[robot]`` scene,
    ``robots[1] (right): start`` among several (``first`` False: ``joints``, for a
    second mention in the same message)."""
    if len(scene.robots) == 1 and spec.name == SOLE_ROBOT:
        return f"robot.{field}"
    if not first:
        return field
    index = next(i for i, r in enumerate(scene.robots) if r.name == spec.name)
    return f"robots[{index}] ({spec.name}): {field}"


def pick_robot(scene: Scene, robot: str | None) -> RobotSpec:
    """The robot named ``robot`` (None: the scene's first, ``scene.robot``); RobotError
    without robots."""
    if scene.robot is None:
        raise RobotError(
            f"{scene_where(scene)}: the scene has no [robot]; motion planning needs one"
        )
    if robot is None:
        return scene.robot
    names = [r.name for r in scene.robots]
    if robot not in names:
        raise UnknownNameError("robot", robot, names, where=scene_where(scene))
    return scene.robot_named(robot)


def checked_config(scene: Scene, spec: RobotSpec, field: str, model: RobotModel, values) -> Config:
    """``values`` as a configuration of ``spec``'s planning joints; RobotError naming the
    robot's key ``field`` if it has the wrong length or leaves the joint limits."""
    where = scene_where(scene)
    if len(values) != model.n_joints:
        raise RobotError(
            f"{where}: {robot_key(scene, spec, field)} has {len(values)} values but "
            f"{robot_key(scene, spec, 'joints', first=False)} names {model.n_joints}: "
            f"{', '.join(model.joint_names)}"
        )
    for name, v, lo, hi in zip(model.joint_names, values, model.lower, model.upper, strict=True):
        if not lo - 1e-9 <= v <= hi + 1e-9:
            raise RobotError(
                f"{where}: {robot_key(scene, spec, field)}: {name} = {v} is outside its limits "
                f"[{lo:.4f}, {hi:.4f}]"
            )
    return tuple(float(v) for v in values)


def parked_robots(
    scene: Scene, moving: RobotSpec, parked: ParkedSpec, models: Mapping[str, RobotModel]
) -> tuple[Parked, ...]:
    """The robots ``parked`` names (other than ``moving``), each at its checked
    configuration, holding nothing; sorted by name."""
    if parked is None:
        return ()
    others = [r for r in scene.robots if r.name != moving.name]
    if parked == "start":
        configs: Mapping[str, Config] = {r.name: r.start for r in others}
    else:
        configs = parked
        names = [r.name for r in others]
        for name in configs:
            if name not in names:
                where = f"{scene_where(scene)}: robots parked beside {moving.name!r}"
                raise UnknownNameError("robot", name, names, where=where)
    return tuple(
        Parked(name, checked_config(scene, scene.robot_named(name), "parked", models[name], q))
        for name, q in sorted(configs.items())
    )
