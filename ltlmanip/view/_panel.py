"""Text of the viewer's side panel: action list, DFA state, propositions, statistics.

Pure string building: markdown for the live GUI, and a small HTML/JS overlay for
the self-contained page (whose recording cannot carry viser GUI elements).
"""

from __future__ import annotations

import html
import json

from ltlmanip.plan import Plan, PlanAction
from ltlmanip.view._timeline import Moment, Timeline


def action_label(action: PlanAction) -> str:
    """One-line description: 'grasp can @ table', 'hold can → trash', 'move → shelf'."""
    obj = f" {action.obj}" if action.obj else ""
    if action.kind in ("grasp", "place"):
        where = f" @ {action.location}" if action.location else ""
        return f"{action.kind}{obj}{where}"
    where = f" → {action.location}" if action.location else ""
    return f"{action.kind}{obj}{where}"


def action_rows(timeline: Timeline) -> list[str]:
    """'t=1.5s  grasp can @ table' for each action, in order ('t=1.5s  left: grasp ...'
    with several robots)."""
    several = len(timeline.robots) > 1
    return [
        f"{timeline.action_start(i):6.1f}s  {a.robot + ': ' if several else ''}{action_label(a)}"
        for i, a in enumerate(timeline.actions)
    ]


def under_way(timeline: Timeline, moment: Moment) -> set[int]:
    """Indices of the actions of the step under way at ``moment``."""
    return {i for i, k in enumerate(timeline.step_of) if k == moment.step}


def actions_markdown(timeline: Timeline, moment: Moment) -> str:
    """Markdown list of the actions with the current step's highlighted."""
    if not timeline.actions:
        return "_no actions_"
    lines = []
    current = under_way(timeline, moment)
    for i, row in enumerate(action_rows(timeline)):
        text = row.strip().replace("  ", " ")
        lines.append(f"{i + 1}. **▶ {text}**" if i in current else f"{i + 1}. {text}")
    if moment.action >= len(timeline.actions):
        lines.append("\n**✓ plan complete**")
    return "\n".join(lines)


def holding_text(timeline: Timeline, moment: Moment) -> str:
    """What the gripper holds ('can', 'nothing'); with several robots, each one's
    ('left: can, right: nothing')."""
    if len(timeline.robots) < 2:
        return moment.held or "nothing"
    return ", ".join(
        f"{r}: {h or 'nothing'}" for r, h in zip(timeline.robots, moment.held_by, strict=False)
    )


def status_text(moment: Moment) -> tuple[str, str]:
    """(DFA state, true propositions) as short strings."""
    state = f"q{moment.dfa_state}" if moment.dfa_state >= 0 else "–"
    props = ", ".join(moment.letter) if moment.letter else "(none)"
    return state, props


def status_markdown(timeline: Timeline, moment: Moment) -> str:
    """Markdown of the current action, DFA state and true propositions."""
    state, props = status_text(moment)
    n = len(timeline.actions)
    if moment.action < n:
        current = sorted(under_way(timeline, moment))
        numbers = ", ".join(str(i + 1) for i in current)
        labels = "; ".join(_labelled(timeline, timeline.actions[i]) for i in current)
        doing = f"{numbers}/{n}: {labels}"
    else:
        doing = "done" if n else "scene only"
    held = holding_text(timeline, moment)
    return (
        f"**t** = {moment.time:.1f} s / {timeline.duration:.1f} s  \n"
        f"**action** {doing}  \n**holding** {held}  \n"
        f"**DFA state** {state}  \n**true** {props}"
    )


def _labelled(timeline: Timeline, action: PlanAction) -> str:
    """:func:`action_label`, after the robot's name with several robots."""
    several = len(timeline.robots) > 1
    return f"{action.robot}: {action_label(action)}" if several else action_label(action)


def stats_markdown(plan: Plan) -> str:
    """Per-iteration guide/search statistics and what the loop learned."""
    if not plan.iterations:
        return "_no iteration statistics in this plan_"
    lines = [
        "| it | guide cost | generated | expanded | solved/tried | failed |",
        "|---|---|---|---|---|---|",
    ]
    for it in plan.iterations:
        failed = it.timed_out + it.infeasible
        lines.append(
            f"| {it.iteration} | {it.guide_cost:.3g} | {it.generated} | {it.expanded} "
            f"| {it.solved}/{it.tried} | {failed} |"
        )
    changes = [(it.iteration, c) for it in plan.iterations for c in it.weight_changes]
    if changes:
        lines.append("\n**weight changes**\n")
        for iteration, c in changes[:40]:
            lines.append(
                f"- it {iteration}: {c.get('segment', '?')} {c.get('status', '')} "
                f"→ weight {c.get('weight', '?')}"
            )
    t = plan.totals
    lines.append(
        f"\n|Aφ| = {t.dfa_size}, |P| = {t.generated}, {t.iterations} iterations, "
        f"task {t.task_time:.2f} s, motion {t.motion_time:.2f} s"
    )
    return "\n".join(lines)


_OVERLAY_JS = """
(function () {
  var id = "ltlmanip-panel";
  var el = document.getElementById(id);
  if (!el) {
    el = document.createElement("div");
    el.id = id;
    el.style.cssText = "position:fixed;top:12px;right:12px;z-index:5;max-width:340px;" +
      "max-height:70vh;overflow:auto;background:rgba(255,255,255,0.93);" +
      "border:1px solid #ccc;border-radius:6px;padding:8px 10px;" +
      "font:12px/1.45 monospace;color:#222;box-shadow:0 1px 6px rgba(0,0,0,.15)";
    document.body.appendChild(el);
  }
  el.innerHTML = %s;
})();
"""


def overlay_js(timeline: Timeline, moment: Moment) -> str:
    """JavaScript that shows the panel for ``moment`` in a self-contained page."""
    state, props = status_text(moment)
    rows = []
    current = under_way(timeline, moment)
    for i, row in enumerate(action_rows(timeline)):
        style = "background:#ffe08a;font-weight:bold" if i in current else ""
        rows.append(f'<div style="{style}">{i + 1:2d} {html.escape(row)}</div>')
    done = moment.action >= len(timeline.actions) and timeline.actions
    body = (
        f"<b>{html.escape(timeline.scene.name)}</b><br>"
        f"DFA state <b>{state}</b><br>true: <b>{html.escape(props)}</b>"
        f"<br>holding: {html.escape(holding_text(timeline, moment))}"
        f"<hr style='margin:4px 0'>{''.join(rows)}"
        + ("<div style='color:#1a7f37;font-weight:bold'>✓ plan complete</div>" if done else "")
    )
    return _OVERLAY_JS % json.dumps(body)
