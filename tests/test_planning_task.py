"""Every bundled scene/spec pair: both abstractions find checked guides with the same actions."""

from __future__ import annotations

from pathlib import Path

import pytest

from ltlmanip.api import load_problem
from ltlmanip.planning import SearchStatus, plan_task

ROOT = Path(__file__).resolve().parent.parent

PAIRS = [
    ("bar_k3_occupied", "bar_phi1"),
    ("bar_k2", "bar_phi3_k2"),
    ("bar_k3", "bar_phi3_k3"),
    ("bar_k4", "bar_phi3_k4"),
    ("serving", "serving_phi4"),
    ("serving_L8_O3", "serving_phi4"),
    ("serving_L10_O3", "serving_phi4"),
    ("serving_L6_O4", "serving_phi4"),
    ("bar_k3_occupied", "bar_phi2"),
    ("bar_k5", "bar_phi3_k5"),
    ("serving_L12_O3", "serving_phi4"),
    ("serving_L6_O5", "serving_phi4"),
]
# bar_k6 / bar_phi3_k6 (811k product nodes) is run by bench/bench_search.py, not here.


@pytest.mark.parametrize(("scene", "spec"), PAIRS)
def test_both_abstractions_agree_on_the_actions(scene, spec):
    problem = load_problem(ROOT / "scenes" / f"{scene}.toml", ROOT / "specs" / f"{spec}.ltl")
    counts = {}
    for name in ("manip", "naive"):
        result = plan_task(problem.scene, problem.formula, abstraction=name, dfa=problem.dfa)
        assert result.status is SearchStatus.FOUND  # plan_task has run the guide checker
        c = result.guide.counts()
        counts[name] = (c["grasp"], c["place"], c["move"] + c["hold"])
        moves = counts[name][2]
        # manip: the first move leaves I (1), every later one goes through I (2)
        assert result.stats.cost == (2 * moves - 1 if name == "manip" else moves)
    assert counts["manip"] == counts["naive"]


def test_figure_5_1_removes_an_object_from_cus1_first():
    problem = load_problem(
        ROOT / "scenes" / "bar_k3_occupied.toml", ROOT / "specs" / "bar_phi1.ltl"
    )
    guide = plan_task(problem.scene, problem.formula, dfa=problem.dfa).guide
    kinds = [a.describe() for a in guide.actions]
    assert kinds[1] in ("grasp drink2 at C1a", "grasp snack at C1b")
    assert kinds[-1].startswith("place drink1 at C1")


def test_unknown_registry_names():
    from ltlmanip.errors import UnknownNameError

    problem = load_problem(ROOT / "scenes" / "serving.toml", ROOT / "specs" / "serving_phi4.ltl")
    with pytest.raises(UnknownNameError, match="did you mean 'naive'"):
        plan_task(problem.scene, problem.formula, abstraction="naiv", dfa=problem.dfa)
    with pytest.raises(UnknownNameError, match="unknown search 'bfs'"):
        plan_task(problem.scene, problem.formula, search="bfs", dfa=problem.dfa)
