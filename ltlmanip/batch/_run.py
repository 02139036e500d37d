"""One batch run inside its worker process: plan, then flatten the plan into a result row.

A row is a flat JSON object: the run's inputs, its status, every statistic of
the plan's totals, the per-iteration statistics, and (added by the parent
process) wall time and peak memory. ``docs/batch.md`` lists the fields.
"""

from __future__ import annotations

import itertools
import json
import logging
import math
import time

from ltlmanip import __version__
from ltlmanip.batch._manifest import RunSpec
from ltlmanip.errors import LtlManipError, PlanningTimeoutError, UnsatisfiableError

log = logging.getLogger(__name__)

STATUSES = (
    "complete",
    "partial",
    "task_only",
    "unsatisfiable",
    "timeout",
    "error",
    "crash",
)
"""Row statuses: the plan's own three, then no plan exists, killed or out of time,
bad input (an ltlmanip error), and the worker died without a result."""

INPUT_FIELDS = (
    "sweep",
    "scene",
    "spec",
    "abstraction",
    "search",
    "planner",
    "seed",
    "task_only",
    "time_limit",
    "query_time",
)
PLAN_FIELD = "_plan"
"""Row field carrying the plan's JSON text back to the client; never written to results."""
ITERATION_SUMS = ("expanded", "segments", "tried", "solved", "timed_out", "cached", "infeasible")
"""Per-iteration counters that a row also carries summed over iterations."""


def base_row(spec: RunSpec) -> dict:
    """The input part of a row, the same for every outcome."""
    row = {"run_id": spec.run_id}
    row.update({k: getattr(spec, k) for k in INPUT_FIELDS})
    row["version"] = __version__
    return row


def run_one(spec_doc: dict) -> dict:
    """Plan one run in this process and return its row (without wall time / memory)."""
    from ltlmanip.api import PlanOptions, load_problem, plan_problem

    spec = RunSpec.from_dict(spec_doc)
    options = PlanOptions(
        abstraction=spec.abstraction,
        search=spec.search,
        planner=spec.planner,
        query_time=spec.query_time,
        time_limit=spec.time_limit,
        seed=spec.seed,
        task_only=spec.task_only,
    )
    row = base_row(spec)
    start = time.perf_counter()
    problem = None
    try:
        problem = load_problem(spec.scene_path, spec.spec_path)
        plan = plan_problem(problem, options)
    except UnsatisfiableError as err:
        row.update(status="unsatisfiable", error=str(err))
    except PlanningTimeoutError as err:
        row.update(status="timeout", error=str(err))
    except LtlManipError as err:
        row.update(status="error", error=f"{type(err).__name__}: {err}")
    else:
        row.update(plan_row(plan))
        if spec.write_plan:
            row[PLAN_FIELD] = plan_text(plan)
    row["run_time"] = time.perf_counter() - start
    if problem is not None:
        row.update(n_objects=len(problem.scene.objects), n_locations=len(problem.scene.locations))
    else:  # the problem did not load; the scene alone may still (e.g. a bad spec)
        row.update(scene_size(spec.scene_path))
    return row


def plan_text(plan) -> str:
    """The plan as ``ltlmanip plan -o`` writes it."""
    from ltlmanip.plan import plan_to_dict

    return json.dumps(plan_to_dict(plan), indent=1) + "\n"


def plan_row(plan) -> dict:
    """Status and statistics of a :class:`~ltlmanip.plan.Plan` as flat row fields."""
    row = {"status": plan.status.value, "error": None, **vars(plan.totals)}
    row["plan_time"] = row.pop("wall_time")  # the row's wall_time is the whole worker's
    row["actions"] = len(plan.actions)
    row["path_length"] = path_length(plan)
    row["scene_sha256"] = plan.inputs.get("scene_sha256")
    row["spec_sha256"] = plan.inputs.get("spec_sha256")
    its = [_iteration(it) for it in plan.iterations]
    for k in ITERATION_SUMS:
        row[k] = sum(it[k] for it in its)
    row["iteration_stats"] = its
    row["diagnostics"] = len(plan.diagnostics)
    return row


def path_length(plan) -> float:
    """Joint-space length of all the plan's trajectories (rad, m for prismatic joints)."""
    return sum(
        math.dist(a, b)
        for action in plan.actions
        if action.trajectory is not None
        for a, b in itertools.pairwise(action.trajectory.positions)
    )


def _iteration(it) -> dict:
    out = {k: v for k, v in vars(it).items() if k != "weight_changes"}
    out["weight_changes"] = len(it.weight_changes)
    return out


def scene_size(scene_path: str) -> dict:
    """Number of objects and locations of the scene, for plots against scene size."""
    from ltlmanip.scene import load_scene

    try:
        scene = load_scene(scene_path, check_files=False)
    except LtlManipError:
        return {"n_objects": None, "n_locations": None}
    return {"n_objects": len(scene.objects), "n_locations": len(scene.locations)}
