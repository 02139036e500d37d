"""``plan.json``: versioned JSON of a :class:`~ltlmanip.plan.Plan` (docs/plan-format.md)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import orjson

from ltlmanip._output import write_output
from ltlmanip.errors import OutputExistsError, PlanFileError, not_utf8
from ltlmanip.plan._indent import dumps_indented
from ltlmanip.plan._model import (
    ACTION_KINDS,
    PLAN_FORMAT,
    PLAN_VERSION,
    READABLE_VERSIONS,
    Plan,
    PlanAction,
    PlanStatus,
    Totals,
    Trajectory,
)
from ltlmanip.synergy import IterationStats
from ltlmanip.world import SOLE_ROBOT


def plan_to_dict(plan: Plan) -> dict:
    """The JSON document of a plan."""
    return {
        "format": PLAN_FORMAT,
        "version": PLAN_VERSION,
        "status": plan.status.value,
        "inputs": plan.inputs,
        "options": plan.options,
        "actions": [_action_to_dict(a) for a in plan.actions],
        "word": [list(letter) for letter in plan.word],
        "dfa_run": list(plan.dfa_run),
        "iterations": [_iteration_to_dict(it) for it in plan.iterations],
        "totals": vars(plan.totals).copy(),
        "diagnostics": list(plan.diagnostics),
        "robots": list(plan.robots),
    }


def _action_to_dict(action: PlanAction) -> dict:
    traj = action.trajectory
    return {
        "kind": action.kind,
        "object": action.obj,
        "location": action.location,
        "source": action.source,
        "placements": {obj: loc for obj, loc in action.placements},
        "grasp": action.grasp,
        "robot": action.robot,
        "step": action.step,
        "trajectory": None if traj is None else _trajectory_to_dict(traj),
    }


def _trajectory_to_dict(traj: Trajectory) -> dict:
    if not traj.timed:  # a version-1 trajectory read back: keep what it has
        return {
            "joint_names": list(traj.joint_names),
            "positions": [list(q) for q in traj.positions],
            "times": list(traj.times),
        }
    return {
        "joint_names": list(traj.joint_names),
        "points": [
            {"time": t, "positions": list(q), "velocities": list(v), "accelerations": list(a)}
            for t, q, v, a in zip(
                traj.times, traj.positions, traj.velocities, traj.accelerations, strict=True
            )
        ],
    }


def _iteration_to_dict(it: IterationStats) -> dict:
    out = vars(it).copy()
    out["weight_changes"] = list(it.weight_changes)
    return out


def plan_from_dict(doc: dict, *, source: str = "<plan>") -> Plan:
    """Parse a plan document; raises PlanFileError naming what is wrong."""
    if not isinstance(doc, dict) or doc.get("format") != PLAN_FORMAT:
        raise PlanFileError(f"{source}: not an ltlmanip plan (missing 'format': {PLAN_FORMAT!r})")
    version = doc.get("version")
    if version not in READABLE_VERSIONS:
        raise PlanFileError(
            f"{source}: plan format version {version!r} is not supported "
            f"(this ltlmanip reads versions {', '.join(map(str, READABLE_VERSIONS))}; "
            f"it writes version {PLAN_VERSION})"
        )
    try:
        return Plan(
            status=PlanStatus(doc["status"]),
            inputs=dict(doc["inputs"]),
            options=dict(doc["options"]),
            actions=tuple(_action_from_dict(a) for a in doc["actions"]),
            word=tuple(tuple(letter) for letter in doc["word"]),
            dfa_run=tuple(int(s) for s in doc["dfa_run"]),
            iterations=tuple(
                IterationStats(**{**it, "weight_changes": tuple(it.get("weight_changes", ()))})
                for it in doc["iterations"]
            ),
            totals=Totals(**doc["totals"]),
            diagnostics=tuple(doc.get("diagnostics", ())),
            robots=tuple(str(r) for r in doc.get("robots", (SOLE_ROBOT,))),
        )
    except (KeyError, TypeError, ValueError) as err:
        raise PlanFileError(f"{source}: malformed plan document: {err!r}") from None


def _action_from_dict(doc: dict) -> PlanAction:
    if doc["kind"] not in ACTION_KINDS:
        raise ValueError(f"action kind {doc['kind']!r} is not one of {', '.join(ACTION_KINDS)}")
    traj = doc["trajectory"]
    return PlanAction(
        kind=doc["kind"],
        obj=doc["object"],
        location=doc["location"],
        source=doc["source"],
        placements=tuple(sorted(doc.get("placements", {}).items())),
        grasp=doc.get("grasp"),
        robot=str(doc.get("robot", SOLE_ROBOT)),
        step=None if doc.get("step") is None else int(doc["step"]),
        trajectory=None if traj is None else _trajectory_from_dict(traj),
    )


def _trajectory_from_dict(doc: dict) -> Trajectory:
    names = tuple(doc["joint_names"])
    if "points" not in doc:  # version 1: waypoints and times only
        return Trajectory(
            joint_names=names,
            positions=tuple(_config(q, names) for q in doc["positions"]),
            times=tuple(float(t) for t in doc["times"]),
        )
    points = doc["points"]
    return Trajectory(
        joint_names=names,
        positions=tuple(_config(p["positions"], names) for p in points),
        times=tuple(float(p["time"]) for p in points),
        velocities=tuple(_config(p["velocities"], names) for p in points),
        accelerations=tuple(_config(p["accelerations"], names) for p in points),
    )


def _config(values, names: tuple[str, ...]) -> tuple[float, ...]:
    if len(values) != len(names):
        raise ValueError(f"a trajectory point has {len(values)} values for {len(names)} joints")
    return tuple(map(float, values))


def load_plan(path: str | Path) -> Plan:
    """Read ``plan.json``."""
    path = Path(path)
    try:
        doc = parse_json(path.read_bytes())
    except FileNotFoundError:
        raise PlanFileError(f"{path}: no such plan file") from None
    except json.JSONDecodeError as err:
        raise PlanFileError(f"{path}:{err.lineno}:{err.colno}: invalid JSON: {err.msg}") from None
    except UnicodeDecodeError as err:
        raise PlanFileError(f"{path}: {not_utf8(err)}; a plan is a JSON file in UTF-8") from None
    return plan_from_dict(doc, source=str(path))


def parse_json(data: bytes) -> Any:
    """A JSON document: orjson's parser, about a third of the standard library's time on a
    plan's many floats (docs/benchmarks.md); where it refuses the text (NaN and Infinity,
    which ``json`` writes for a plan's non-finite numbers, or text that is not JSON),
    ``json``'s, which also names the line and column of an error."""
    try:
        return orjson.loads(data)
    except orjson.JSONDecodeError:
        return json.loads(data)


def write_plan(plan: Plan, path: str | Path, *, force: bool = False) -> None:
    """Write ``plan.json`` atomically; refuses to overwrite unless ``force``."""
    path = Path(path)
    if path.exists() and not force:  # refuse before serialising
        raise OutputExistsError(path)
    # json.dumps(doc, indent=1) + "\n", character for character, in less time (_indent)
    write_output(path, dumps_indented(plan_to_dict(plan), indent=1) + "\n", force=force)
