"""``ltlmanip motion SCENE --from ... --to ...``: one motion query, for debugging."""

from __future__ import annotations

import json

import click

from ltlmanip.errors import InputError, PlanInvalidError, PlanningTimeoutError, UnknownNameError
from ltlmanip.motion import PLANNERS  # this module is imported only for `motion`


def _endpoint(scene, text: str, option: str) -> tuple[str, str] | None:
    if text == "start":
        return None
    obj, sep, loc = text.partition("@")
    if not sep:
        raise InputError(f"{option} {text!r}: expected 'start' or OBJECT@LOCATION")
    if obj not in {o.name for o in scene.objects}:
        raise UnknownNameError("object", obj, [o.name for o in scene.objects], where=option)
    if loc not in {lc.name for lc in scene.locations}:
        raise UnknownNameError("location", loc, [lc.name for lc in scene.locations], where=option)
    return obj, loc


@click.command()
@click.argument("scene_file", metavar="SCENE", type=click.Path(dir_okay=False))
@click.option(
    "--from",
    "from_",
    default="start",
    show_default=True,
    help="'start' or OBJECT@LOCATION (the pre-image of that grasp/place).",
)
@click.option("--to", "to", required=True, help="OBJECT@LOCATION whose pre-image is the goal.")
@click.option("--held", default=None, help="Object held during the motion (attached to the EE).")
@click.option(
    "--planner",
    default="KPIECE1",
    show_default=True,
    type=click.Choice(sorted(PLANNERS)),
)
@click.option(
    "--time", "budget", default=5.0, show_default=True, type=float, help="Seconds for the query."
)
@click.option("--seed", default=0, show_default=True, type=int)
@click.option(
    "--robot",
    default=None,
    help="Several robots: the one that moves [default: the first]; the others stay parked "
    "at their start configurations.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def motion(scene_file, from_, to, held, planner, budget, seed, robot, as_json) -> None:
    """Plan one motion between pre-images of SCENE and re-validate it densely.

    Objects rest at their initial locations, except the --held one; when the
    motion starts at OBJ@LOC with OBJ not held, OBJ rests at LOC. Exit 4 if
    the query times out, 5 if the returned path fails re-validation.
    """
    from ltlmanip.motion import build_backend
    from ltlmanip.scene import load_scene
    from ltlmanip.world import MotionQuery, MotionStatus, WorldState

    scene = load_scene(scene_file)
    a, b = _endpoint(scene, from_, "--from"), _endpoint(scene, to, "--to")
    if held is not None and held not in {o.name for o in scene.objects}:
        raise UnknownNameError("object", held, [o.name for o in scene.objects], where="--held")
    where = {o.name: o.initial for o in scene.objects}
    if a is not None and a[0] != held:
        where[a[0]] = a[1]
    placements = tuple(sorted((o, loc) for o, loc in where.items() if o != held))
    world = WorldState(placements, held)
    if robot is not None and robot not in scene.robot_names:
        raise UnknownNameError("robot", robot, scene.robot_names, where="--robot")
    several = len(scene.robots) > 1
    name = robot or (scene.robot_names[0] if several else None)
    backend = build_backend(
        scene, robot=name, parked="start" if several else None, planner=planner, seed=seed
    )
    try:
        configs = []
        for ep in (a, b):
            if ep is None:
                configs.append(backend.start_config)
                continue
            pre = backend.preimage(*ep)
            if pre.config is None:
                raise InputError(f"no pre-image: {pre.reason}")
            configs.append(pre.config)
        result = backend.plan(MotionQuery(configs[0], configs[1], world), budget)
        recheck = backend.check_path(result.path, world) if result.path else None
    finally:
        backend.close()
    if as_json:
        click.echo(
            json.dumps(
                {
                    "status": result.status.value,
                    "time": result.time,
                    "tree_size": result.tree_size,
                    "joints": list(backend.joint_names),
                    "path": [list(q) for q in result.path],
                    "recheck": recheck or "ok",
                    "message": result.message,
                },
                indent=1,
            )
        )
    else:
        click.echo(
            f"{result.status.value}: {len(result.path)} waypoints, {result.time:.3f} s, "
            f"tree {result.tree_size} states ({planner}, seed {seed})"
        )
        if result.path:
            click.echo(f"dense re-validation: {recheck or 'ok'}")
    if result.status is MotionStatus.TIMEOUT:
        raise PlanningTimeoutError(f"motion query timed out: {result.message}")
    if result.status is MotionStatus.INVALID:
        raise InputError(f"motion query invalid: {result.message}")
    if recheck:
        raise PlanInvalidError(f"returned path fails dense re-validation: {recheck}")
