"""``ltlmanip compare SCENE SPEC``: manipulation vs naive abstraction (thesis Tables 5.1, 5.2)."""

from __future__ import annotations

import csv
import io
import json
import statistics
from typing import Any, Literal

import click

COLUMNS = (
    "abstraction",
    "generated",
    "expanded",
    "time_mean_s",
    "time_std_s",
    "speedup_pct",
    "cost",
    "grasps",
    "places",
    "moves",
    "actions",
)


@click.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.argument("spec", type=click.Path(dir_okay=False))
@click.option(
    "--task-only",
    is_flag=True,
    help="Compare the first guide's search only (Table 5.2); default: full plans (Table 5.1).",
)
@click.option(
    "--runs",
    type=click.IntRange(min=1),
    default=5,
    show_default=True,
    help="Searches per abstraction for the timing mean and spread.",
)
@click.option(
    "--search",
    default=None,
    help="Product search [default: dijkstra with --task-only, as in the thesis; else astar].",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "csv", "json"]),
    default="table",
    show_default=True,
)
def compare(
    scene: str,
    spec: str,
    task_only: bool,
    runs: int,
    search: str | None,
    fmt: Literal["table", "csv", "json"],
) -> None:
    """Plan SPEC in SCENE with each abstraction and print them side by side.

    With --task-only: the first guide's |P|, search time, cost and actions
    (Dijkstra, as in the thesis); the speed-up column is the thesis' Table
    5.2 one: how much longer the naive abstraction's search takes, in percent
    of this abstraction's time. Without it: full synergy runs (default
    search and planner), with |P|, Ttask and Tmotion as in Table 5.1, and the
    joint-space path length; run i uses seed i, each in its own process.
    """
    from ltlmanip.errors import UnknownNameError
    from ltlmanip.planning import SEARCHES

    if search is not None and search not in SEARCHES:
        raise UnknownNameError("search", search, SEARCHES, where="--search")
    if task_only:
        rows = compare_rows(scene, spec, runs=runs, search=search or "dijkstra")
        click.echo(render(rows, fmt), nl=fmt != "csv")
    else:
        rows = full_rows(scene, spec, runs=runs, search=search or "astar")
        click.echo(render_full(rows, fmt), nl=fmt != "csv")


def compare_rows(scene: str, spec: str, *, runs: int, search: str = "dijkstra") -> list[dict]:
    """One row per abstraction: first-guide statistics over ``runs`` searches."""
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.errors import UnsatisfiableError
    from ltlmanip.planning import SEARCHES, check_guide
    from ltlmanip.problem import load_problem

    problem = load_problem(scene, spec)
    if len(problem.scene.robots) > 1:
        from ltlmanip.errors import InputError

        raise InputError(
            f"{scene}: compare --task-only searches the one-robot abstractions, and this scene "
            f"has {len(problem.scene.robots)} robots ({', '.join(problem.scene.robot_names)}); "
            "plan --task-only [--abstraction naive] prints the joint guide of each"
        )
    rows: list[dict[str, Any]] = []
    for name, cls in ABSTRACTIONS.items():
        graph = cls(problem.scene, tuple(problem.dfa.propositions))
        results = [SEARCHES[search](graph, problem.dfa) for _ in range(runs)]
        first = results[0]
        guide = first.guide
        if guide is None:
            raise UnsatisfiableError(
                f"{spec}: unsatisfiable in this scene {scene} "
                f"({first.stats.generated} product nodes, {name})"
            )
        check_guide(problem.scene, problem.dfa, guide, abstraction=name)
        assert all(r.guide is not None and r.guide.nodes == guide.nodes for r in results), (
            "search not deterministic"
        )
        times = [r.stats.time for r in results]
        counts = guide.counts()
        rows.append(
            {
                "abstraction": name,
                "generated": first.stats.generated,
                "expanded": first.stats.expanded,
                "time_mean_s": statistics.fmean(times),
                "time_std_s": statistics.stdev(times) if len(times) > 1 else 0.0,
                "cost": first.stats.cost,
                "grasps": counts["grasp"],
                "places": counts["place"],
                "moves": counts["move"] + counts["hold"],
                "actions": [a.describe() for a in guide.actions],
            }
        )
    naive = next(r["time_mean_s"] for r in rows if r["abstraction"] == "naive")
    for row in rows:
        row["speedup_pct"] = 100.0 * (naive / row["time_mean_s"] - 1.0)
    return [{k: row[k] for k in COLUMNS} for row in rows]


def render(rows: list[dict], fmt: str) -> str:
    if fmt == "json":
        return json.dumps(rows, indent=2)
    if fmt == "csv":
        return _csv([{**row, "actions": "; ".join(row["actions"])} for row in rows], COLUMNS)
    head = f"{'abstraction':<12}{'|P|':>10}{'expanded':>10}{'time (s)':>18}{'% speed-up':>12}"
    head += f"{'cost':>7}{'grasps':>8}{'places':>8}{'moves':>7}"
    lines = [head, "-" * len(head)]
    for r in rows:
        timing = f"{r['time_mean_s']:.4f} ± {r['time_std_s']:.4f}"
        speed = "-" if r["abstraction"] == "naive" else f"{r['speedup_pct']:.1f}"
        lines.append(
            f"{r['abstraction']:<12}{r['generated']:>10,}{r['expanded']:>10,}{timing:>18}"
            f"{speed:>12}{r['cost']:>7g}{r['grasps']:>8}{r['places']:>8}{r['moves']:>7}"
        )
    for r in rows:
        lines.append(f"{r['abstraction']} guide: " + ", ".join(r["actions"]))
    return "\n".join(lines)


FULL_COLUMNS = (
    "abstraction",
    "runs",
    "generated",
    "iterations",
    "task_time_s",
    "motion_time_s",
    "wall_time_s",
    "path_length",
    "actions",
)


def full_rows(
    scene: str,
    spec: str,
    *,
    runs: int,
    search: str = "astar",
    abstractions: tuple[str, ...] | None = None,
) -> list[dict]:
    """One row per abstraction: means over ``runs`` full synergy runs, seeds 0..runs-1.

    Each run is a batch run in its own process (OMPL takes one seed per process),
    one at a time so the timings do not compete. ``per_seed`` lists every run.
    """
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.batch import LocalEngine
    from ltlmanip.problem import load_problem

    load_problem(scene, spec)  # bad input is reported here, before any process starts
    names = tuple(ABSTRACTIONS) if abstractions is None else abstractions
    specs = [_run_spec(scene, spec, a, search, seed) for a in names for seed in range(runs)]
    done: dict[tuple[str, int], dict] = {}
    LocalEngine(jobs=1).run(
        specs, lambda row: done.__setitem__((row["abstraction"], row["seed"]), row)
    )
    rows = []
    for name in names:
        group = [done[(name, seed)] for seed in range(runs)]
        _raise_if_failed(group, spec, scene)
        rows.append(
            {
                "abstraction": name,
                "runs": runs,
                "generated": statistics.fmean(r["generated"] for r in group),
                "iterations": statistics.fmean(r["iterations"] for r in group),
                "task_time_s": statistics.fmean(r["task_time"] for r in group),
                "motion_time_s": statistics.fmean(r["motion_time"] for r in group),
                "wall_time_s": statistics.fmean(r["plan_time"] for r in group),
                "path_length": statistics.fmean(r["path_length"] for r in group),
                "actions": group[0]["actions"],
                "per_seed": [{k: r[k] for k in ("seed", *PER_SEED)} for r in group],
            }
        )
    return rows


PER_SEED = ("iterations", "generated", "motion_time", "path_length", "actions")
"""Fields of each run listed under a row's ``per_seed`` (JSON output)."""


def _run_spec(scene: str, spec: str, abstraction: str, search: str, seed: int):
    from pathlib import Path

    from ltlmanip.batch import make_run

    return make_run(
        sweep="compare",
        scene=scene,
        spec=spec,
        scene_path=str(Path(scene).resolve()),
        spec_path=str(Path(spec).resolve()),
        abstraction=abstraction,
        search=search,
        planner=None,
        seed=seed,
        task_only=False,
        time_limit=None,
        query_time=None,
        kill_grace=0.0,
    )


def _raise_if_failed(group: list[dict], spec: str, scene: str) -> None:
    """A run that did not end in a complete plan ends the comparison with its error."""
    from ltlmanip.errors import LtlManipError, PlanningTimeoutError, UnsatisfiableError

    for row in group:
        where = f"{row['abstraction']}, seed {row['seed']}"
        if row["status"] == "complete":
            continue
        if row["status"] == "unsatisfiable":
            raise UnsatisfiableError(f"{spec}: unsatisfiable in this scene {scene} ({where})")
        if row["status"] in ("partial", "timeout"):
            raise PlanningTimeoutError(f"{where}: {row.get('error') or 'time limit reached'}")
        raise LtlManipError(f"{where}: {row['status']}: {row.get('error')}")


def render_full(rows: list[dict], fmt: str) -> str:
    if fmt == "json":
        return json.dumps(rows, indent=2)
    if fmt == "csv":
        return _csv(rows, FULL_COLUMNS)
    head = (
        f"{'abstraction':<12}{'runs':>5}{'|P|':>10}{'iters':>7}{'Ttask (s)':>11}"
        f"{'Tmotion (s)':>13}{'wall (s)':>10}{'path (rad)':>12}{'actions':>9}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r['abstraction']:<12}{r['runs']:>5}{r['generated']:>10,.0f}{r['iterations']:>7.1f}"
            f"{r['task_time_s']:>11.3f}{r['motion_time_s']:>13.2f}{r['wall_time_s']:>10.2f}"
            f"{r['path_length']:>12.2f}{r['actions']:>9}"
        )
    return "\n".join(lines)


def _csv(rows: list[dict], columns: tuple[str, ...]) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()
