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


def _split(formula):
    from ltlmanip.pddl import spec_automata

    return spec_automata(formula)


@pytest.mark.parametrize(("scene_name", "spec"), PAIRS)
def test_bundled_as_components(scene_name, spec):
    """The conjuncts' DFAs, read in turn, give FD the optimum of the spec's minimal DFA."""
    scene = load_scene(ROOT / "scenes" / f"{scene_name}.toml")
    formula = parse_file(ROOT / "specs" / f"{spec}.ltl")
    dfa = build_dfa(formula)
    run = run_fast_downward(export_pddl(scene, _split(formula)), search=LMCUT)
    assert (run.cost if run.cost is not None else float("inf")) == _ours(scene, dfa, "manip")


@pytest.mark.parametrize("seed", [3, 6, 7, 11, 26, 32])
def test_random_conjunctions_as_components(seed):
    """A random spec conjoined with ``F`` of a proposition and with a random ``U`` (three
    components, X in some): FD's optimum on the components is ours on the minimal DFA."""
    import random

    from _random_problems import random_formula

    from ltlmanip import ltl

    scene, lazy = random_problem(seed)
    rng = random.Random(seed)
    atoms = sorted(lazy.propositions)
    other = ltl.Until(random_formula(rng, atoms, 1), random_formula(rng, atoms, 2))
    formula = ltl.And(ltl.And(lazy.formula, ltl.Finally(ltl.Atom(*atoms[0].split("@")))), other)
    dfa = build_dfa(formula)
    for abstraction in ("manip", "naive"):
        task = export_pddl(scene, _split(formula), abstraction=abstraction)
        run = run_fast_downward(task, search=BLIND)
        ours = _ours(scene, dfa, abstraction)
        assert (run.cost if run.cost is not None else float("inf")) == ours, abstraction


def test_each_eventually_as_components(tmp_path):
    """k = 4 each-eventually, one two-state component per object: FD's optimum is ours."""
    path = tmp_path / "rearrange.toml"
    path.write_text(rearrangement_scene(4))
    scene = load_scene(path)
    formula = parse(eventually_spec(4))
    dfas = _split(formula)
    assert [d.num_states for d in dfas] == [2, 2, 2, 2]
    run = run_fast_downward(export_pddl(scene, dfas), search=LMCUT)
    assert run.cost == _ours(scene, build_dfa(formula), "manip") == 19
