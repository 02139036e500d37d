"""``ltlmanip validate SCENE SPEC PLAN``: replay a plan and check everything, independently."""

from __future__ import annotations

import click

from ltlmanip.cli._lifetime import long_lived
from ltlmanip.errors import PlanInvalidError


@click.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.argument("spec", type=click.Path(dir_okay=False))
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option(
    "--physics",
    is_flag=True,
    help="Also replay the plan in MuJoCo (pip install 'ltlmanip[sim]'): TCP tracking, "
    "unplanned contacts, where objects end; see docs/physics.md.",
)
def validate(scene: str, spec: str, plan_file: str, physics: bool) -> None:
    """Check PLAN against SCENE and SPEC, independently of the planner.

    Replays the plan: every trajectory must start where the last ended, at
    rest, stay within joint limits and be collision-free as executed (the
    quintics between its points, sampled densely), and keep its velocities
    and accelerations within the scene's scaled limits;
    objects move only while grasped; the resulting word must be accepted by
    the spec's DFA. With --physics the plan is also simulated in MuJoCo and
    must track within 2 cm, make no unplanned contact and leave every object
    within 1 cm of where it should be. Exit 0 only when all of this holds, 5
    otherwise.
    """
    # the modules, the problem, the plan and the backends live until the process ends
    with long_lived():
        from ltlmanip.api import load_problem
        from ltlmanip.plan import PlanStatus, load_plan, validate_plan

        problem = load_problem(scene, spec)
        plan = load_plan(plan_file)
        if physics:
            from ltlmanip.cli._physics import check_physics_inputs

            check_physics_inputs(plan, plan_file)
        checkers: dict = {}
        if plan.status is not PlanStatus.TASK_ONLY:
            from ltlmanip.api import PlanOptions, open_backends

            several = len(problem.scene.robots) > 1
            acting = tuple(plan.robots) if several else None
            # FK in numpy: the same numbers as the planner's compiled kernels, without
            # loading numba, which would take most of this process's time
            # (docs/benchmarks.md)
            checkers = open_backends(problem, PlanOptions(robots=acting), compiled=False)
    try:
        report = validate_plan(
            problem.scene, problem.dfa, plan, checkers or None, formula=problem.formula
        )
    finally:
        for c in checkers.values():
            c.close()
    if plan.inputs.get("scene_sha256") not in (None, problem.inputs["scene_sha256"]):
        click.echo(f"note: {scene} changed since the plan was made", err=True)
    if plan.inputs.get("spec_sha256") not in (None, problem.inputs["spec_sha256"]):
        click.echo(f"note: {spec} changed since the plan was made", err=True)
    findings = list(report.findings)
    if physics:
        from ltlmanip.cli._physics import run_physics

        # the backend's RobotModel is plain arrays, still valid after checker.close()
        checker = next(iter(checkers.values()), None)
        model = checker.model if checker is not None else None
        findings += run_physics(problem.scene, plan, model)
    if findings:
        lines = "\n".join(f"  {f}" for f in findings)
        raise PlanInvalidError(f"{plan_file} is not a valid plan:\n{lines}")
    click.echo(
        f"{plan_file}: valid ({report.actions} actions, {report.waypoints} trajectory "
        "points re-validated densely, word accepted"
        + (", physics replay passed)" if physics else ")")
    )
