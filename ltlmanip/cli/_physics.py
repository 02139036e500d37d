"""``validate --physics``: the MuJoCo replay's report as tables."""

from __future__ import annotations

import math
from collections.abc import Mapping

import click

from ltlmanip.errors import PlanFileError
from ltlmanip.plan import Plan, PlanStatus
from ltlmanip.robot import RobotModel
from ltlmanip.scene import Scene
from ltlmanip.sim import PhysicsReport, replay_plan, require_mujoco


def check_physics_inputs(plan: Plan, plan_file: str) -> None:
    """Fail early (exit 2) without MuJoCo or without trajectories to simulate."""
    require_mujoco()
    if plan.status is PlanStatus.TASK_ONLY:
        raise PlanFileError(
            f"{plan_file}: a task-only plan has no trajectories; --physics needs a motion plan"
        )


def run_physics(
    scene: Scene,
    plan: Plan,
    model: RobotModel | None = None,
    *,
    models: Mapping[str, RobotModel] | None = None,
) -> list[str]:
    """Replay ``plan``, print the report, return its findings (prefixed ``physics:``).

    ``model``: the scene's first robot's already-loaded model (the validator's), so the
    URDF is not loaded a second time; ``models``: any robot's, by robot name."""
    report = replay_plan(scene, plan, model=model, models=models)
    click.echo(render_physics(report))
    return [f"physics: {f}" for f in report.findings]


def _table(head: tuple[str, ...], rows: list[tuple], right_from: int = 4) -> list[str]:
    widths = [max(len(str(r[i])) for r in [head, *rows]) for i in range(len(head))]

    def fmt(cells) -> str:
        return "  ".join(
            str(c).ljust(w) if i < right_from else str(c).rjust(w)
            for i, (c, w) in enumerate(zip(cells, widths, strict=True))
        ).rstrip()

    return [fmt(head), *(fmt(r) for r in rows)]


def render_physics(report: PhysicsReport) -> str:
    """The report as text: per-action tracking, object end poses, unplanned contacts, verdict."""
    lines = [
        f"physics replay ({report.engine}): {len(report.actions)} actions, "
        f"{report.sim_time:.1f} s simulated in {report.simulate_time:.2f} s "
        f"(model built in {report.build_time:.2f} s)",
        "",
        *_action_lines(report),
        "",
        *_object_lines(report),
    ]
    if report.contacts:
        lines += ["", "unplanned contacts:", *_contact_lines(report)]
    return "\n".join([*lines, "", _verdict(report)])


def _flag(value_mm: float, limit_mm: float) -> str:
    return f"{value_mm:.1f}" + (" !" if value_mm > limit_mm else "")


def _action_lines(report: PhysicsReport) -> list[str]:
    """One row per action; with several robots a ``robot`` column follows the number."""
    limit = report.settings.tracking_tolerance * 1000
    several = len({a.robot for a in report.actions}) > 1
    rows = [
        (
            a.index,
            *((a.robot,) if several else ()),
            a.kind,
            a.obj or "-",
            a.location or "-",
            f"{a.start:.2f}",
            f"{a.duration:.2f}",
            _flag(a.max_error * 1000, limit),
            a.contacts or "",
            "missed" if a.missed else "",
        )
        for a in report.actions
    ]
    head: tuple[str, ...] = ("#", "action", "object", "location", "start s", "dur s")
    head += ("TCP err mm", "contacts", "")
    if several:
        head = ("#", "robot", *head[1:])
    return _table(head, rows, right_from=5 if several else 4)


def _object_lines(report: PhysicsReport) -> list[str]:
    limit = report.settings.rest_tolerance * 1000
    rows = [
        (
            o.name,
            o.location or "(held)",
            "fell off !" if o.fell else _flag(o.error * 1000, limit),
            f"{math.degrees(o.tilt):.1f}",
        )
        for o in report.objects
    ]
    return _table(("object", "planned at", "end error mm", "tilt deg"), rows, right_from=2)


def _contact_lines(report: PhysicsReport) -> list[str]:
    rows = [
        (c.action, c.first, c.second, f"{c.start:.2f}", f"{c.end:.2f}", f"{c.depth * 1000:.1f}")
        for c in report.contacts
    ]
    return _table(("action", "robot", "touches", "from s", "to s", "depth mm"), rows, 3)


def _verdict(report: PhysicsReport) -> str:
    st = report.settings
    worst = max((o.error for o in report.objects), default=0.0) * 1000
    ends = f"objects end within {worst:.1f} mm (limit {st.rest_tolerance * 1000:.0f})"
    if any(o.fell for o in report.objects):
        ends = "an object fell off the scene"
    missed = sum(a.missed for a in report.actions)
    if missed:
        ends += f", {missed} missed grasps"
    arms = sum(c.between_robots for c in report.contacts)
    between = f" ({arms} between robots)" if arms else ""
    return (
        f"physics: {report.status.value}: TCP tracking {report.max_tracking_error * 1000:.1f} mm "
        f"(limit {st.tracking_tolerance * 1000:.0f}), {len(report.contacts)} unplanned contacts"
        f"{between}, {ends}"
    )
