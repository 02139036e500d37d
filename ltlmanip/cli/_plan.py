"""``ltlmanip plan SCENE SPEC``: the main job — a full plan, or with --task-only a guide."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from ltlmanip._output import check_output
from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.cli._lifetime import long_lived
from ltlmanip.errors import (
    PlanInvalidError,
    PlanningTimeoutError,
)
from ltlmanip.planning import DEFAULT_MAX_MEMORY, SEARCHES, SearchResult

DEFAULT_SEARCH = "astar"


@click.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.argument("spec", type=click.Path(dir_okay=False))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False),
    default="plan.json",
    show_default=True,
    help="Where to write the plan (JSON, docs/plan-format.md).",
)
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
@click.option(
    "--task-only",
    is_flag=True,
    help="Only search the product for a guide and print its actions (no motion).",
)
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
    default=DEFAULT_SEARCH,
    show_default=True,
    help="Product search: astar (exact; the default), wastar (bounded: cost <= --weight x "
    "the minimum, fewer nodes), gbfs (satisficing: fastest on specs that name many objects, "
    "cost not minimal, a proven lower bound printed), dijkstra (the thesis' reference).",
)
@click.option(
    "--weight",
    type=click.FloatRange(min=1.0),
    default=None,
    help="Bound W of --search wastar: the guide costs at most W x the minimum [default: 2].",
)
@click.option(
    "--max-memory",
    default="4G",
    show_default=True,
    help="Memory budget of each product search and of building A*'s heuristic (bytes, or "
    "with K/M/G: 512M, 2G); past it the search stops with exit code 7.",
)
@click.option(
    "--planner", default=None, help="OMPL geometric planner [default: the scene's, else KPIECE1]."
)
@click.option(
    "--query-time",
    type=click.FloatRange(min=0, min_open=True),
    default=None,
    help="Seconds per motion-query attempt [default: scene's, else 2].",
)
@click.option(
    "--time-limit",
    type=click.FloatRange(min=0, min_open=True),
    default=None,
    help="Global time limit in seconds [default: scene's, else 120].",
)
@click.option(
    "--seed",
    type=int,
    default=0,
    show_default=True,
    help="Seed of the motion planner's random number generator.",
)
@click.option(
    "--clearance",
    type=click.FloatRange(min=0, max=0.1),
    default=None,
    help="Metres kept between the robot (and a held object) and obstacles and resting "
    "objects [default: the scene's [planner] clearance, else 0.005]; 0 allows grazing.",
)
@click.option(
    "--robots",
    default=None,
    metavar="NAMES",
    help="Several robots: the comma-separated robots that act [default: all]; the others "
    "stay parked at their start configurations.",
)
@click.option(
    "--cost",
    type=click.Choice(["makespan", "sum"]),
    default="makespan",
    show_default=True,
    help="Several robots: what the joint search minimises: the makespan (a step lasts as "
    "long as its longest action) or the sum of the actions' costs.",
)
@click.option(
    "--no-validate", is_flag=True, help="Skip the independent validation of the finished plan."
)
@click.option("--view", is_flag=True, help="Open the web view on the plan when done.")
@click.option(
    "--html",
    type=click.Path(dir_okay=False),
    default=None,
    help="Also write a self-contained HTML page that plays the plan.",
)
@click.option("-q", "--quiet", is_flag=True, help="Print only errors.")
@click.option("-v", "--verbose", is_flag=True, help="Print every step of the loop.")
def plan(
    scene,
    spec,
    output,
    force,
    task_only,
    abstraction,
    search,
    weight,
    max_memory,
    planner,
    query_time,
    time_limit,
    seed,
    clearance,
    robots,
    cost,
    no_validate,
    view,
    html,
    quiet,
    verbose,
) -> None:
    """Plan SPEC (co-safe LTL) in SCENE and write the plan to --output.

    Runs the synergy loop: search the product of the spec's DFA and the
    scene's abstraction for a guide, plan each of its motions with OMPL,
    feed failures back as weights, repeat until every motion is solved.
    Exit 0 with a validated plan, 3 if no plan exists, 4 if the time limit
    ran out (the partial plan is still written), 7 if a product search hit
    --max-memory.

    The default search, astar, returns a minimum-cost guide; on specs that
    name many objects ("put every object on its bin", up to 30 objects on
    each other's bins) it is exact and fast too, since its bound counts the
    relocation each cycle of blocking objects needs. Where it expands many
    nodes, --search wastar --weight W returns a guide costing at most W
    times the minimum, usually with fewer. Where neither finishes, --search
    gbfs finds a guide fast and prints a proven lower bound on the minimum
    ("minimum >= L"; equal to the cost: proven minimal). Specs whose
    minimal DFA has more than 64 states ("each of 16 objects on its bin at
    some point") are stepped lazily, the bounds read from the states'
    residual formulas (docs/search.md).
    """
    memory = _memory_option(max_memory)
    if weight is not None and search != "wastar":
        raise click.BadParameter(
            f"--weight needs --search wastar, not {search}", param_hint="--weight"
        )
    acting = _robots_option(robots)
    if task_only:
        lines = task_only_lines(
            scene,
            spec,
            abstraction=abstraction,
            search=search,
            weight=weight,
            max_memory=memory,
            robots=acting,
            cost=cost,
        )
        for line in lines:
            click.echo(line)
        return
    # The start-up builds what lives until the process ends, without collections: the
    # modules, the problem, and the backends, which load numba's kernels (10^5 objects).
    with long_lived():
        from ltlmanip.api import PlanOptions, load_problem, open_backends, plan_problem
        from ltlmanip.plan import write_plan

        # Inputs first, then the outputs, both before any planning.
        problem = load_problem(scene, spec)
        out = check_output(output, force=force, alternative="-o OTHER.json to write it elsewhere")
        if html is not None:
            check_output(html, force=force, alternative="--html OTHER.html")
        options = PlanOptions(
            abstraction=abstraction,
            search=search,
            planner=planner,
            query_time=query_time,
            time_limit=time_limit,
            seed=seed,
            weight=weight,
            max_memory=memory,
            clearance=clearance,
            robots=acting,
            cost=cost,
        )
        # One backend per robot (robot, collision world, pre-image cache) serves planning
        # and the validation after it; the validator rebuilds every world from its replay.
        backend = open_backends(problem, options)
    try:
        reporter = _Reporter(quiet=quiet, verbose=verbose)
        try:
            result = plan_problem(problem, options, progress=reporter, backend=backend)
        finally:
            reporter.close()
        write_plan(result, out, force=force)
        _report(result, out, quiet=quiet)
        if not no_validate:
            _validate(problem, result, backend, out, quiet=quiet)
    finally:
        for b in backend.values():
            b.close()
    if view or html:
        from ltlmanip.cli._interrupt import bounded_interrupt
        from ltlmanip.view import show_plan

        with bounded_interrupt():
            show_plan(
                problem.scene,
                result,
                html=html,
                force=force,
                view=view,
                announce=lambda s: click.echo(s, err=quiet),
            )


def _report(result, out: Path, *, quiet: bool) -> None:
    """Summary line and diagnostics; a partial plan (time limit) is an error after writing."""
    from ltlmanip.plan import PlanStatus

    t = result.totals
    if not quiet:
        click.echo(
            f"wrote {out}: {len(result.actions)} actions, {t.iterations} iterations, "
            f"|A| = {t.dfa_size}, |P| = {t.generated}, task {t.task_time:.2f} s, "
            f"motion {t.motion_time:.2f} s, total {t.wall_time:.2f} s"
        )
        for note in result.diagnostics:
            click.echo(f"note: {note}", err=True)
    if result.status is PlanStatus.PARTIAL:
        raise PlanningTimeoutError(
            f"time limit reached before every motion was solved; partial plan in {out}"
        )


def _validate(problem, result, backend, out, *, quiet: bool) -> None:
    from ltlmanip.plan import validate_plan

    report = validate_plan(problem.scene, problem.dfa, result, backend, formula=problem.formula)
    if not report.ok:
        lines = "\n".join(f"  {f}" for f in report.findings)
        raise PlanInvalidError(f"{out} failed its independent validation:\n{lines}")
    if not quiet:
        click.echo(
            f"validated: {report.waypoints} trajectory points re-checked densely, word accepted"
        )


def _memory_option(text: str) -> int:
    from ltlmanip.planning import parse_bytes

    try:
        return parse_bytes(text)
    except ValueError as err:
        raise click.BadParameter(str(err), param_hint="--max-memory") from None


def task_only_plan(
    scene: str,
    spec: str,
    *,
    abstraction: str,
    search: str,
    weight: float | None = None,
    max_memory: float | None = DEFAULT_MAX_MEMORY,
) -> SearchResult:
    """Load the problem and find the first guide (checked); raise if none exists."""
    from ltlmanip.problem import first_guide, load_problem

    return first_guide(
        load_problem(scene, spec),
        abstraction=abstraction,
        search=search,
        weight=weight,
        max_memory=max_memory,
    )


def _robots_option(text: str | None) -> tuple[str, ...] | None:
    if text is None:
        return None
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise click.BadParameter("name at least one robot", param_hint="--robots")
    return names


def task_only_lines(
    scene: str,
    spec: str,
    *,
    abstraction: str,
    search: str,
    robots: tuple[str, ...] | None = None,
    cost: str = "makespan",
    **options,
) -> list[str]:
    """The text ``plan --task-only`` prints: numbered actions, then a summary line."""
    from dataclasses import replace

    from ltlmanip.problem import first_guide, load_problem

    problem = load_problem(scene, spec)  # once: its DFA may be the costliest part of the run
    if len(problem.scene.robots) > 1:
        names = problem.scene.robot_names
        if robots is None or len(robots) > 1:
            return _joint_task_lines(problem, abstraction, search, robots, cost, options)
        from ltlmanip.errors import UnknownNameError

        if robots[0] not in names:
            raise UnknownNameError("robot", robots[0], names, where="--robots")
        # one robot acts: the one-robot abstraction from its start area, as plan does
        problem = replace(problem, scene=problem.scene.one_robot(robots[0]))
    result = first_guide(problem, abstraction=abstraction, search=search, **options)
    guide, stats = result.guide, result.stats
    assert guide is not None
    lines = [f"{i}. {act.describe()}" for i, act in enumerate(guide.actions, start=1)]
    if not lines:
        lines.append("(the spec already holds in the initial state: nothing to do)")
    lines.append(
        f"guide: {len(guide.actions)} actions, cost {stats.cost:g}; |P| = {stats.generated} "
        f"generated, {stats.expanded} expanded in {stats.time * 1000:.1f} ms "
        f"({abstraction}, {_search_name(search, options.get('weight'))}"
        + (f", minimum >= {stats.lower_bound:g}" if stats.lower_bound is not None else "")
        + "); checked"
    )
    return lines


def _joint_task_lines(problem, abstraction, search, robots, cost, options) -> list[str]:
    """``plan --task-only`` with several robots: the steps of the first joint guide."""
    from ltlmanip._joint_api import joint_graph, joint_search_fn
    from ltlmanip.abstraction import joint_steps
    from ltlmanip.api import PlanOptions, acting_robots, open_backends
    from ltlmanip.errors import UnsatisfiableError

    opts = PlanOptions(
        abstraction=abstraction,
        search=search,
        weight=options.get("weight"),
        max_memory=options.get("max_memory", DEFAULT_MAX_MEMORY),
        robots=robots,
        cost=cost,
    )
    acting = acting_robots(problem, opts)
    search = joint_search_fn(opts)  # a search the joint product has not: before the robots load
    # the robots' reach and where they cannot be together: the guide would mean nothing
    # without them (IK and robot-robot checks, no motion planning)
    backends = open_backends(problem, opts)
    try:
        graph, weights = joint_graph(problem, opts, acting, backends)
    finally:
        for b in backends.values():
            b.close()
    result = search(graph, problem.dfa, weights)
    guide, stats = result.guide, result.stats
    if guide is None:
        raise UnsatisfiableError(
            f"{problem.inputs['spec']}: unsatisfiable in this scene {problem.inputs['scene']}: "
            f"the whole reachable joint product ({stats.generated} nodes) has no accepting node"
        )
    steps = joint_steps(graph, guide.nodes)
    _check_joint_guide(problem, graph, result)
    lines = []
    for k, step in enumerate(steps, start=1):
        parts = []
        for a in step.actions:
            what = f"{a.kind} {a.obj}" if a.obj else a.kind
            where = (
                f"{a.source or 'start'} -> {a.location}"
                if a.kind in ("move", "hold")
                else (f"at {a.location}")
            )
            parts.append(f"{a.robot}: {what} {where}")
        lines.append(f"{k}. " + "; ".join(parts))
    if not lines:
        lines.append("(the spec already holds in the initial state: nothing to do)")
    lines.append(
        f"joint guide: {len(steps)} steps, {cost} {stats.cost:g}; |P| = {stats.generated} "
        f"generated, {stats.expanded} expanded in {stats.time * 1000:.1f} ms "
        f"({abstraction}, {_search_name(search, options.get('weight'))}, robots "
        f"{', '.join(acting)}); checked"
    )
    return lines


def _check_joint_guide(problem, graph, result) -> None:
    """Replay the joint guide's steps in a world of their own and check the word against
    the DFA and the formula (the validator's task level): a bug, not bad input, if not."""
    import time

    from ltlmanip.plan import RunSettings, joint_task_plan, validate_plan

    settings = RunSettings(
        abstraction=graph.style,
        search=result.search,
        planner="",
        seed=0,
        query_time=0.0,
        time_limit=0.0,
        task_only=True,
        clearance=0.0,
    )
    plan = joint_task_plan(problem, graph, result, settings, time.perf_counter())
    report = validate_plan(problem.scene, problem.dfa, plan, None, formula=problem.formula)
    if not report.ok:
        raise AssertionError(f"the joint guide fails its replay: {'; '.join(report.findings)}")


def _search_name(search: str, weight: float | None) -> str:
    if search != "wastar":
        return search
    from ltlmanip.planning import WASTAR_WEIGHT

    return f"wastar W={weight if weight is not None else WASTAR_WEIGHT:g}"


class _Reporter:
    """Progress of the synergy loop: a live line on a terminal, plain lines otherwise."""

    def __init__(self, *, quiet: bool, verbose: bool):
        self.quiet, self.verbose = quiet, verbose
        self.tty = sys.stderr.isatty()
        self._last: str | None = None
        self._progress = None
        if self.tty and not quiet:
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            self._progress = Progress(
                TextColumn("[bold]iteration {task.fields[iteration]}[/] cost {task.fields[cost]}"),
                BarColumn(),
                TextColumn("{task.completed}/{task.total} segments"),
                TimeElapsedColumn(),
                TextColumn("{task.fields[message]}"),
                transient=True,
            )
            self._progress.start()
            self._task = self._progress.add_task("plan", total=1, iteration=0, cost="-", message="")

    def __call__(self, p) -> None:
        if self.quiet:
            return
        if self._progress is not None:
            self._progress.update(
                self._task,
                total=max(p.total, 1),
                completed=p.solved,
                iteration=p.iteration,
                cost=f"{p.guide_cost:g}",
                message=p.message,
            )
            return
        line = (
            f"iteration {p.iteration}: guide cost {p.guide_cost:g}, "
            f"{p.solved}/{p.total} segments solved, {p.elapsed:.1f} s"
        )
        if (self.verbose or p.solved in (0, p.total)) and line != self._last:
            click.echo(line, err=True)
            self._last = line

    def close(self) -> None:
        if self._progress is not None:
            self._progress.stop()
