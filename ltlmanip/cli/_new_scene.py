"""``ltlmanip new-scene PATH``: a commented starter scene and sample spec to edit."""

from __future__ import annotations

import os
from pathlib import Path

import click

from ltlmanip._output import check_output, write_output
from ltlmanip.errors import InputError, OutputExistsError


@click.command("new-scene")
@click.argument("path", type=click.Path(dir_okay=False))
@click.option(
    "--robot",
    default="panda",
    show_default=True,
    help="panda, panda_rail (the arm on a 3 m rail), or the path of your own URDF.",
)
@click.option(
    "--locations",
    "n_locations",
    type=int,
    default=4,
    show_default=True,
    help="Locations on the table (2-12); the last is labelled goal.",
)
@click.option(
    "--objects",
    "n_objects",
    type=int,
    default=2,
    show_default=True,
    help="Objects, on the first locations (fewer than the locations).",
)
@click.option(
    "--robots",
    "n_robots",
    type=int,
    default=1,
    show_default=True,
    help="Arms at the table (1-2); two stand side by side, each with its own end of the "
    "table and a shared middle (at least 3 locations).",
)
@click.option("--force", is_flag=True, help="Overwrite existing files.")
def new_scene(
    path: str, robot: str, n_locations: int, n_objects: int, n_robots: int, force: bool
) -> None:
    """Write a commented scene to PATH (.toml) and a sample spec next to it (.ltl).

    A bundled robot's URDF is copied to robots/ beside the scene, so the new
    folder is self-contained; your own URDF is referenced where it is. The
    result passes `ltlmanip check`, and `ltlmanip plan` solves a one-arm one.
    """
    from ltlmanip.robot import BUNDLED_ROBOTS, bundled_urdf, urdf_outline
    from ltlmanip.scene import StarterRobot, bundled_robot, starter_scene, starter_spec

    scene_path = Path(path)
    if scene_path.suffix != ".toml":
        raise InputError(f"{scene_path}: a scene file name must end in .toml")
    spec_path = scene_path.with_suffix(".ltl")
    copy: tuple[Path, str] | None = None
    if robot in BUNDLED_ROBOTS:
        starter = bundled_robot(robot, f"robots/{robot}.urdf")
        copy = (scene_path.parent / "robots" / f"{robot}.urdf", bundled_urdf(robot).read_text())
    else:
        urdf = Path(robot)
        if urdf.suffix.lower() != ".urdf" and not urdf.exists():
            raise InputError(
                f"--robot {robot!r}: neither a bundled robot ({', '.join(BUNDLED_ROBOTS)}) "
                "nor a URDF file"
            )
        outline = urdf_outline(urdf)
        parent = scene_path.parent.resolve()
        ref = Path(os.path.relpath(urdf.resolve(), parent)).as_posix()
        starter = StarterRobot(
            urdf=ref, joints=outline.joints, start=outline.start, ee_link=outline.ee_link
        )
    text = starter_scene(
        scene_path.stem, starter, n_locations=n_locations, n_objects=n_objects, n_robots=n_robots
    )
    spec = starter_spec(scene_path.name, n_objects, n_robots=n_robots)
    # Refuse before writing anything: every output is checked first.
    scene_path.parent.mkdir(parents=True, exist_ok=True)
    check_output(scene_path, force=force)
    check_output(spec_path, force=force)
    if copy is not None and copy[0].exists() and copy[0].read_text() != copy[1] and not force:
        raise OutputExistsError(copy[0], alternative="choose another folder")
    if copy is not None:
        copy[0].parent.mkdir(exist_ok=True)
        if not copy[0].exists() or copy[0].read_text() != copy[1]:
            write_output(copy[0], copy[1], force=True)
            click.echo(f"wrote {copy[0]}")
    write_output(scene_path, text, force=force)
    write_output(spec_path, spec, force=force)
    click.echo(f"wrote {scene_path}")
    click.echo(f"wrote {spec_path}")
    click.echo(f"next: ltlmanip check {scene_path} {spec_path}")
    click.echo(f"      ltlmanip plan {scene_path} {spec_path} -o plan.json")
