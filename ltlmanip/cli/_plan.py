"""``ltlmanip plan SCENE SPEC --task-only``: the first guide as numbered actions."""

from __future__ import annotations

import click

from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.errors import InputError, UnsatisfiableError
from ltlmanip.planning import SEARCHES, SearchResult


@click.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.argument("spec", type=click.Path(dir_okay=False))
@click.option("--task-only", is_flag=True, help="Only search the product for a guide (no motion).")
@click.option(
    "--abstraction",
    type=click.Choice(sorted(ABSTRACTIONS)),
    default="manip",
    show_default=True,
    help="Abstraction of the scene to search.",
)
@click.option(
    "--search",
    type=click.Choice(sorted(SEARCHES)),
    default="dijkstra",
    show_default=True,
    help="Product search.",
)
def plan(scene: str, spec: str, task_only: bool, abstraction: str, search: str) -> None:
    """Plan SPEC in SCENE; with --task-only print the guide's actions.

    Exit 3 when the spec is unsatisfiable in the scene.
    """
    if not task_only:
        raise InputError(
            "plan: motion planning is not wired into this command yet; "
            "pass --task-only for the task-level guide"
        )
    for line in task_only_lines(scene, spec, abstraction=abstraction, search=search):
        click.echo(line)


def task_only_plan(scene: str, spec: str, *, abstraction: str, search: str) -> SearchResult:
    """Load the problem and find the first guide (checked); raise if none exists."""
    from ltlmanip.api import load_problem
    from ltlmanip.planning import plan_task

    problem = load_problem(scene, spec)
    result = plan_task(
        problem.scene, problem.formula, abstraction=abstraction, search=search, dfa=problem.dfa
    )
    if not result.found:
        raise UnsatisfiableError(
            f"{spec}: unsatisfiable in this scene {scene}: the whole reachable product "
            f"({result.stats.generated} nodes, {abstraction} abstraction) has no accepting node"
        )
    return result


def task_only_lines(scene: str, spec: str, *, abstraction: str, search: str) -> list[str]:
    """The text ``plan --task-only`` prints: numbered actions, then a summary line."""
    result = task_only_plan(scene, spec, abstraction=abstraction, search=search)
    guide, stats = result.guide, result.stats
    assert guide is not None
    lines = [f"{i}. {act.describe()}" for i, act in enumerate(guide.actions, start=1)]
    if not lines:
        lines.append("(the spec already holds in the initial state: nothing to do)")
    lines.append(
        f"guide: {len(guide.actions)} actions, cost {stats.cost:g}; |P| = {stats.generated} "
        f"generated, {stats.expanded} expanded in {stats.time * 1000:.1f} ms "
        f"({abstraction}, {search}); checked"
    )
    return lines
