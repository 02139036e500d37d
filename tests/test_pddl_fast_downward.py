"""Fast Downward's optimal cost on the PDDL export equals ours (the ``test`` extra has FD)."""

from __future__ import annotations

from pathlib import Path

import pytest
from _random_problems import random_problem
from _rearrangement import eventually_spec, final_spec, ordered_spec, rearrangement_scene

from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.automaton import build_dfa
from ltlmanip.ltl import parse, parse_file
from ltlmanip.pddl import export_pddl
from ltlmanip.pddl._downward import BLIND, LMCUT, find_fast_downward, run_fast_downward
from ltlmanip.planning import astar
from ltlmanip.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.slow
PAIRS = [
    ("bar_k3_occupied", "bar_phi1"),
    ("bar_k3", "bar_phi3_k3"),
    ("serving", "serving_phi4"),
    ("serving", "serving_unsat"),
]


@pytest.fixture(autouse=True)
def _fast_downward_installed():
    """Fail, not skip: a skip would hide the missing ``test`` dependency."""
    if find_fast_downward() is None:
        pytest.fail("up-fast-downward is not installed: pip install -e '.[test]'", pytrace=False)


def _ours(scene, dfa, abstraction):
    return astar(ABSTRACTIONS[abstraction](scene, dfa.propositions), dfa).stats.cost


@pytest.mark.parametrize("abstraction", ["manip", "naive"])
@pytest.mark.parametrize(("scene_name", "spec"), PAIRS)
def test_bundled(scene_name, spec, abstraction):
    scene = load_scene(ROOT / "scenes" / f"{scene_name}.toml")
    dfa = build_dfa(parse_file(ROOT / "specs" / f"{spec}.ltl"))
    run = run_fast_downward(export_pddl(scene, dfa, abstraction=abstraction), search=LMCUT)
    ours = _ours(scene, dfa, abstraction)
    assert (run.cost if run.cost is not None else float("inf")) == ours


@pytest.mark.parametrize("seed", [3, 6, 7, 11, 26, 32])  # 6, 26, 32 use X
def test_random_problems_with_any_operator(seed):
    scene, lazy = random_problem(seed)
    dfa = build_dfa(lazy.formula)  # the export needs the minimal DFA's guards
    for abstraction in ("manip", "naive"):
        run = run_fast_downward(export_pddl(scene, dfa, abstraction=abstraction), search=BLIND)
        ours = _ours(scene, lazy, abstraction)
        assert (run.cost if run.cost is not None else float("inf")) == ours, abstraction


@pytest.mark.parametrize("form", [final_spec, eventually_spec, ordered_spec])
def test_rearrangement_family(tmp_path, form):
    """k = 4 objects each on another's bin: FD's optimum on the cube-read export is ours."""
    path = tmp_path / "rearrange.toml"
    path.write_text(rearrangement_scene(4))
    scene = load_scene(path)
    dfa = build_dfa(parse(form(4)))
    run = run_fast_downward(export_pddl(scene, dfa), search=LMCUT)
    assert run.cost == _ours(scene, dfa, "manip") == 19
