"""``ltlmanip check SCENE [SPEC]``: validate and summarise a scene (and a spec over it)."""

from __future__ import annotations

import click

from ltlmanip.cli._check_robots import reach_table, robot_lines, start_areas
from ltlmanip.scene import SOLE_ROBOT

GRIPPER_CLEARANCE = 0.003
"""Least gap (m) the open gripper should leave around an object it holds; closer, and the
physics replay's fingers press on the object (``docs/physics.md``)."""


@click.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.argument("spec", type=click.Path(dir_okay=False), required=False)
def check(scene: str, spec: str | None) -> None:
    """Validate SCENE (and SPEC against it) and print a summary.

    Lists objects, locations with labels, the location graph, |Aφ| of the
    spec and the reachable size of each abstraction. A scene with a robot has
    it loaded as ``plan`` loads it (URDF, meshes, start configuration), so a
    robot error shows here too (exit 2). A scene with several robots has each
    loaded, and a table of which robot reaches (has a grasp/place pre-image
    of) each object at each location. Warns, on stderr without failing,
    about objects as wide as the open gripper and objects resting on nothing.
    """
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.scene import load_scene

    loaded = load_scene(scene)
    for line in scene_summary(loaded):
        click.echo(line)
    warnings: list[str] = []
    if several_robots(loaded):
        warnings = check_robots(loaded)
    elif loaded.robot is not None:
        from ltlmanip.motion import build_backend

        with build_backend(loaded, planner=loaded.planner.planner) as backend:
            # RobotError when a joint has no acceleration limit, as plan's timing would raise
            accelerations = backend.acceleration_limits
            click.echo(robot_summary(backend.model, accelerations))
            warnings = physics_warnings(loaded, backend.world)
    if spec is not None:
        from ltlmanip.automaton import LazyDfa
        from ltlmanip.problem import LAZY_STATES, load_problem

        problem = load_problem(scene, spec)
        dfa = problem.dfa
        click.echo(f"spec {spec}: {problem.formula}")
        click.echo(f"  propositions: {', '.join(dfa.propositions) or '(none)'}")
        if isinstance(dfa, LazyDfa):
            click.echo(
                f"  |Aφ|: not built (more than {LAZY_STATES} states, or past the size budget); "
                "plan steps the DFA lazily"
            )
        else:
            click.echo(f"  |Aφ| = {dfa.size} DFA states (minimal, rejecting sink not counted)")
    if len(loaded.robots) > 1:
        # the one-robot sizes would mislead: the joint product is searched on the fly
        click.echo(
            f"joint abstraction of {len(loaded.robots)} robots (manip or naive): one action per "
            "robot and step; plan --task-only prints the product nodes its search generates"
        )
    else:
        for name, cls in sorted(ABSTRACTIONS.items()):
            size = cls.reachable_size(loaded)
            click.echo(f"reachable {name} abstraction: about {size:,} nodes")
    for warning in warnings:
        click.echo(f"warning: {warning}", err=True)


def several_robots(scene) -> bool:
    """Whether ``scene`` names its robots or their start areas (``[[robots]]``), rather than
    having one ``[robot]`` (or none)."""
    if not scene.robots:
        return False
    return scene.robot_names != (SOLE_ROBOT,) or scene.robot.start_area is not None


def check_robots(scene) -> list[str]:
    """Load each robot of ``scene`` as ``plan`` does (its own backend, the others not in
    its way), print it and the reach table; return the physics warnings (each once).
    RobotError when two robots touch, or come within the clearance, at their starts."""
    from ltlmanip.motion import build_backend

    reached: dict[str, dict[str, frozenset[str]]] = {}
    warnings: list[str] = []
    for i, robot in enumerate(scene.robots):
        with build_backend(scene, robot=robot.name, planner=scene.planner.planner) as backend:
            click.echo(robot_summary(backend.model, backend.acceleration_limits, robot.name))
            for other in scene.robots[i + 1 :]:
                _starts_apart(scene, backend, robot, other)
            reached[robot.name] = _reached(scene, backend)
            warnings += [w for w in physics_warnings(scene, backend.world) if w not in warnings]
    for line in reach_table(scene, reached):
        click.echo(line)
    return warnings


def _reached(scene, backend) -> dict[str, frozenset[str]]:
    """location -> the objects ``backend``'s robot has a grasp/place pre-image for there."""
    from ltlmanip.world import PreimageStatus

    return {
        loc.name: frozenset(
            o.name
            for o in scene.objects
            if backend.preimage(o.name, loc.name).status is PreimageStatus.OK
        )
        for loc in scene.locations
    }


def _starts_apart(scene, backend, robot, other) -> None:
    """RobotError if ``robot`` (``backend``'s) and ``other`` meet at their starts."""
    from ltlmanip.errors import RobotError

    contact = backend.first_robot_contact([robot.start], other.name, [other.start])
    if contact is not None:
        a, b = contact.parts
        raise RobotError(
            f"{scene.path or scene.name}: robots {robot.name!r} and {other.name!r} start in "
            f"collision: {a} and {b} touch or come within {backend.clearance * 1000:g} mm "
            "([planner] clearance); move a base or change a start"
        )


def robot_summary(model, accelerations: tuple[float, ...], name: str | None = None) -> str:
    """Two lines on the loaded robot model (of the robot ``name``, if named) and its
    acceleration limits."""
    meshes = sum(s.kind == "mesh" for s in model.shapes)
    links = len({s.link for s in model.shapes})
    which = "robot" if name is None else f"robot {name}:"
    return (
        f"{which} model {model.name}: {len(model.shapes)} collision shapes ({meshes} meshes) "
        f"on {links} links; start within the joint limits and collision-free\n"
        f"  acceleration limits: {', '.join(f'{a:g}' for a in accelerations)} (rad/s² or m/s²)"
    )


def physics_warnings(scene, world) -> list[str]:
    """What plans fine but fails in the physics replay: objects as wide as the open gripper,
    objects resting on nothing (``world`` a :class:`~ltlmanip.collision.CollisionWorld`).

    An object rests on an obstacle within the replay's ``support_gap`` of it, as the replay
    decides what supports an object at a location."""
    from ltlmanip.collision import gripper_clearance, support_clearance
    from ltlmanip.sim import SimSettings

    out = []
    for obj in scene.objects:
        for grasp in obj.grasps:
            gap, link = gripper_clearance(world, obj.name, grasp.name)
            if gap < GRIPPER_CLEARANCE:
                near = "touches it" if gap == 0 else f"is only {gap * 1000:.1f} mm from it"
                out.append(
                    f"object {obj.name!r}, grasp {grasp.name!r}: the open gripper's "
                    f"{link} {near} (keep {GRIPPER_CLEARANCE * 1000:g} mm): the object is as "
                    "wide as the open gripper, so in the physics replay the fingers press on "
                    "it and carry it off; make it narrower or open the gripper wider"
                )
    gap = SimSettings().support_gap

    def on_nothing(obj: str, location: str) -> bool:
        return not support_clearance(world, obj, location) <= gap

    for obj in scene.objects:
        if on_nothing(obj.name, obj.initial):
            out.append(
                f"object {obj.name!r} at {obj.initial!r} rests on nothing: no obstacle is "
                f"within {gap * 1000:g} mm of it there, so in the physics replay it falls; "
                "put a table or another obstacle under it"
            )
    occupied = {obj.initial for obj in scene.objects}
    for loc in scene.locations:
        if loc.name in occupied or not scene.objects:
            continue
        if all(on_nothing(obj.name, loc.name) for obj in scene.objects):
            out.append(
                f"location {loc.name!r} is on nothing: no obstacle is within {gap * 1000:g} mm "
                "of an object placed there, so in the physics replay it falls; put a table or "
                "another obstacle under it"
            )
    return out


def scene_summary(scene) -> list[str]:
    """Human-readable lines describing a loaded scene."""
    occupant = {o.initial: o.name for o in scene.objects}
    lines = [f"scene {scene.name}: {scene.description}".rstrip(": ")]
    if scene.robot is None:
        lines.append("robot: none (task-only scene)")
    elif several_robots(scene):
        lines += robot_lines(scene)
    else:
        r = scene.robot
        lines.append(
            f"robot: {r.urdf.name}, ee {r.ee_link}, {len(r.joints)} joints "
            f"({', '.join(r.joints)}), approach {r.approach:g} m"
        )
    lines.append(
        f"objects ({len(scene.objects)}): "
        + ", ".join(f"{o.name}@{o.initial}" for o in scene.objects)
    )
    lines.append(f"locations ({len(scene.locations)}):")
    for loc in scene.locations:
        labels = ", ".join(sorted(loc.labels)) or "-"
        here = f"  holds {occupant[loc.name]}" if loc.name in occupant else ""
        lines.append(f"  {loc.name:<8} labels: {labels}{here}")
    lines.append(f"labels: {', '.join(sorted(scene.labels)) or '(none)'}")
    g = scene.graph
    starts = start_areas(scene) if several_robots(scene) else f"robot starts at {scene.start_area}"
    lines.append(
        f"location graph: areas {', '.join(g.areas) or '(none)'}, {len(g.edges)} edges, {starts}"
    )
    lines.append(f"obstacles: {', '.join(o.name for o in scene.obstacles) or '(none)'}")
    return lines
