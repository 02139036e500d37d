"""``ltlmanip export-pddl`` through click's CliRunner."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from ltlmanip.cli.main import cli

ROOT = Path(__file__).resolve().parents[1]
SCENE, SPEC = str(ROOT / "scenes" / "serving.toml"), str(ROOT / "specs" / "serving_phi4.ltl")


def test_writes_both_files_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "pddl"
    first = CliRunner().invoke(cli, ["export-pddl", SCENE, SPEC, "-o", str(out)])
    assert first.exit_code == 0, first.output
    assert (out / "domain.pddl").exists() and (out / "problem.pddl").exists()
    assert "manip abstraction" in first.output
    again = CliRunner().invoke(cli, ["export-pddl", SCENE, SPEC, "-o", str(out)])
    assert again.exit_code == 2 and "--force" in again.output
    naive = CliRunner().invoke(
        cli, ["export-pddl", SCENE, SPEC, "-o", str(out), "--force", "--abstraction", "naive"]
    )
    assert naive.exit_code == 0 and "(:action hold" not in (out / "domain.pddl").read_text()


def test_bad_spec_names_the_problem(tmp_path):
    spec = tmp_path / "bad.ltl"
    spec.write_text("F drink1@cus1\n")
    result = CliRunner().invoke(cli, ["export-pddl", SCENE, str(spec), "-o", str(tmp_path)])
    assert result.exit_code == 2 and "drink1" in result.output
    assert not (tmp_path / "domain.pddl").exists()


def test_rearrangement_k30_is_linear_in_what_it_writes(tmp_path):
    """k = 30 named objects: 2^30 letters, but one read per guard cube (issue 20)."""
    import time

    from _rearrangement import eventually_spec, final_spec, ordered_spec, rearrangement_scene

    from ltlmanip.automaton import build_dfa
    from ltlmanip.ltl import parse
    from ltlmanip.pddl import export_pddl
    from ltlmanip.scene import load_scene

    (tmp_path / "k30.toml").write_text(rearrangement_scene(30))
    scene = load_scene(tmp_path / "k30.toml")
    for spec, states in ((final_spec(30), 2), (ordered_spec(30), 31)):
        dfa = build_dfa(parse(spec))
        t0 = time.perf_counter()
        task = export_pddl(scene, dfa)
        assert time.perf_counter() - t0 < 2.0
        assert task.stutter_invariant and f"(aut-s{states - 1})" in task.domain
        reads = task.domain.count("(:action read-")
        assert reads <= sum(len(t.guard) for t in dfa.transitions)
    (tmp_path / "final.ltl").write_text(final_spec(30))
    result = CliRunner().invoke(
        cli,
        [
            "export-pddl",
            str(tmp_path / "k30.toml"),
            str(tmp_path / "final.ltl"),
            "-o",
            str(tmp_path / "out"),
        ],
    )
    assert result.exit_code == 0, result.output
    assert (tmp_path / "out" / "domain.pddl").stat().st_size < 100_000
    # each eventually: 2^30 minimal states, written as 30 two-state components
    (tmp_path / "each.ltl").write_text(eventually_spec(30))
    args = ["export-pddl", str(tmp_path / "k30.toml"), str(tmp_path / "each.ltl")]
    t0 = time.perf_counter()
    result = CliRunner().invoke(cli, [*args, "-o", str(tmp_path / "each")])
    assert time.perf_counter() - t0 < 2.0
    assert result.exit_code == 0, result.output
    assert "DFAs of its 30 conjuncts" in result.output
    domain = (tmp_path / "each" / "domain.pddl").read_text()
    assert "(aut-c29-s1)" in domain and domain.count("(:action read-") <= 30 * 3
