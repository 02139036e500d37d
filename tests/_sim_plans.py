"""Plans for the physics-replay tests, made by the real ``ltlmanip plan`` in a temp dir."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner

from ltlmanip.api import PlanOptions, plan_files
from ltlmanip.cli.main import cli
from ltlmanip.plan import write_plan
from ltlmanip.robot import link_pose, load_robot
from ltlmanip.scene import load_scene

ROOT = Path(__file__).resolve().parent.parent
PROBLEMS = {
    "serving": (ROOT / "scenes" / "serving.toml", ROOT / "specs" / "serving_phi4.ltl"),
    "bar": (ROOT / "scenes" / "bar_k3_occupied.toml", ROOT / "specs" / "bar_phi1.ltl"),
}


def make_plan(out_dir: Path, name: str, *extra: str) -> Path:
    scene, spec = PROBLEMS[name]
    out = out_dir / f"{name}.json"
    result = CliRunner().invoke(cli, ["plan", str(scene), str(spec), "-o", str(out), "-q", *extra])
    assert result.exit_code == 0, result.output
    return out


def make_task_only_plan(out_dir: Path, name: str) -> Path:
    scene, spec = PROBLEMS[name]
    out = out_dir / f"{name}-task-only.json"
    write_plan(plan_files(scene, spec, PlanOptions(task_only=True)), out)
    return out


def dive_into_table(plan: Path, out: Path) -> float:
    """Write ``plan`` with its first motion bent down through the table; returns the planned
    TCP height (m) at the bent waypoint (the table top is at z = 0)."""
    doc = json.loads(plan.read_text())
    traj = doc["actions"][0]["trajectory"]
    points = traj.get("points")  # plan format 2: timed points; format 1: positions, times
    P = np.asarray([p["positions"] for p in points] if points else traj["positions"])
    t = [p["time"] for p in points] if points else traj["times"]
    mid = (P[0] + P[-1]) / 2
    mid[0] += 0.4  # over the empty spot T2, clear of the napkins and the bottle,
    mid[1] += 0.9  # shoulder forward: the gripper goes 5 cm below the table top
    if points:  # stop there: first point, the dive at rest, last point
        still = [0.0] * len(mid)
        dive = {"time": (t[0] + t[-1]) / 2, "positions": mid.tolist()}
        traj["points"] = [points[0], {**dive, "velocities": still, "accelerations": still}]
        traj["points"].append(points[-1])
    else:
        traj["positions"] = [P[0].tolist(), mid.tolist(), *P[1:].tolist()]
        traj["times"] = [t[0], (t[0] + t[-1]) / 2, *t[1:]]
    out.write_text(json.dumps(doc))
    robot = load_scene(PROBLEMS["serving"][0]).robot
    model = load_robot(robot.urdf, ee_link=robot.ee_link, joints=robot.joints)
    return float(link_pose(model, mid)[2, 3])
