"""The plan's timing: a segment whose timed trajectory the validator would reject is refused,
and the synergy loop plans such a segment again (real OMPL, FCL, URDF)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ltlmanip.api import PlanOptions, load_problem, plan_problem
from ltlmanip.motion import build_backend
from ltlmanip.plan import MotionTimer, PlanStatus, validate_plan
from ltlmanip.world import WorldState

ROOT = Path(__file__).resolve().parent.parent
SERVING = (ROOT / "scenes/serving.toml", ROOT / "specs/serving_phi4.ltl")


@pytest.fixture(scope="module")
def problem():
    return load_problem(*SERVING)


def _world(problem) -> WorldState:
    return WorldState(tuple(sorted((o.name, o.initial) for o in problem.scene.objects)), None)


def test_a_path_through_the_table_is_refused_and_a_free_one_accepted(problem):
    with build_backend(problem.scene) as backend:
        timer = MotionTimer(problem.scene, backend)
        start = np.asarray(backend.start_config)
        down = start.copy()
        down[1] = 1.4  # shoulder forward: the hand goes through the table top
        refused = timer.accept((tuple(start), tuple(down)), _world(problem))
        assert refused is not None and "collides" in refused
        up = start.copy()
        up[0] += 0.3  # a turn at the base, well above the table
        assert backend.first_invalid(np.linspace(start, up, 200), _world(problem)) is None
        assert timer.accept((tuple(start), tuple(up)), _world(problem)) is None
        trajectory = timer.segment((tuple(start), tuple(up)), _world(problem))
        assert trajectory.timed and np.allclose(trajectory.positions[-1], up)
        assert timer.segment((tuple(start), tuple(up)), _world(problem)) is trajectory


@pytest.mark.slow
def test_the_loop_plans_a_refused_segment_again_and_the_plan_validates(problem, monkeypatch):
    """Every segment's first solved path is refused: the loop must plan each again and
    the plan that comes out must still pass the independent validation."""
    seen: dict[tuple, int] = {}
    accept = MotionTimer.accept

    def refuse_first(self, path, world):
        key = (path[0], path[-1], world)
        seen[key] = seen.get(key, 0) + 1
        if seen[key] == 1:
            return "refused once by the test"
        return accept(self, path, world)

    monkeypatch.setattr(MotionTimer, "accept", refuse_first)
    plan = plan_problem(problem, PlanOptions(seed=0))
    assert plan.status is PlanStatus.COMPLETE, plan.diagnostics
    assert any(n >= 2 for n in seen.values())  # a refused segment was planned again
    assert any("planned again: refused once by the test" in d for d in plan.diagnostics)
    refused = [c for it in plan.iterations for c in it.weight_changes if c["status"] == "refused"]
    assert refused
    with build_backend(problem.scene) as checker:
        report = validate_plan(problem.scene, problem.dfa, plan, checker, formula=problem.formula)
    assert report.ok, report.findings


def test_the_timed_re_check_gives_the_reference_verdict_near_contact(problem):
    """Segments that end (or bend) within millimetres of the table: the timer refuses
    exactly those whose timed trajectory has a dense sample the reference check (FCL
    behind one bounding sphere per shape, none of the planner's sphere phase) rejects."""
    from ltlmanip.trajectory import Points, dense

    world = _world(problem)
    rng = np.random.default_rng(19)
    verdicts = []
    with build_backend(problem.scene) as backend:
        timer = MotionTimer(problem.scene, backend)
        start = np.asarray(backend.start_config)
        lower, upper = (np.asarray(x) for x in zip(*backend.joint_limits, strict=True))

        def free(q) -> bool:
            return backend.first_invalid(q[None], world, reference=True) is None

        for _ in range(6):
            d = rng.normal(size=len(start))
            d[1] = abs(d[1]) + 1.0  # shoulder forward: towards the table
            far = np.clip(start + 1.5 * d / np.abs(d).max(), lower, upper)
            if free(far):
                continue
            good, bad = start, far
            for _ in range(16):  # the boundary along the line, to well under a millimetre
                mid = (good + bad) / 2
                good, bad = (mid, bad) if free(mid) else (good, mid)
            side = rng.normal(scale=0.05, size=len(start))
            for goal in (good, bad):
                for path in ((start, goal), (start, (start + goal) / 2 + side, goal)):
                    path = tuple(tuple(map(float, np.clip(q, lower, upper))) for q in path)
                    why = timer.accept(path, world)
                    t = timer.segment(path, world)
                    samples = dense(Points.of(t.times, t.positions, t.velocities, t.accelerations))
                    ref = backend.first_invalid(samples.q, world, reference=True)
                    assert (why is None) == (ref is None), (path, why, ref)
                    verdicts.append(why is None)
    assert True in verdicts and False in verdicts
