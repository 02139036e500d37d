"""``ltlmanip export-pddl SCENE SPEC -o DIR``: the task-planning problem as PDDL."""

from __future__ import annotations

import click


@click.command("export-pddl")
@click.argument("scene", type=click.Path(dir_okay=False))
@click.argument("spec", type=click.Path(dir_okay=False))
@click.option(
    "--abstraction",
    type=click.Choice(["manip", "naive"]),
    default="manip",
    show_default=True,
    help="Which abstraction's transitions become the PDDL actions.",
)
@click.option(
    "-o",
    "--output",
    "out_dir",
    required=True,
    type=click.Path(file_okay=False),
    help="Directory for domain.pddl and problem.pddl (created if missing).",
)
@click.option("--force", is_flag=True, help="Overwrite existing domain.pddl / problem.pddl.")
def export_pddl_command(scene: str, spec: str, abstraction: str, out_dir: str, force: bool) -> None:
    """Write SCENE x SPEC as a PDDL domain and problem with action costs.

    Moves and holds cost 1, grasps and places 0 (the initial weights), so an
    optimal plan of any classical planner costs what ltlmanip's first guide
    costs. The spec's DFA is compiled into the domain (a conjunction's as the
    DFAs of its conjuncts, stepped together); see docs/search.md.
    Example: fast-downward.py DIR/domain.pddl DIR/problem.pddl --search "astar(lmcut())".
    """
    from ltlmanip.pddl import export_pddl, spec_automata, write_pddl
    from ltlmanip.problem import load_problem

    problem = load_problem(scene, spec)
    if len(problem.scene.robots) > 1:
        from ltlmanip.errors import InputError

        raise InputError(
            f"{scene}: export-pddl writes one robot's domain, and this scene has "
            f"{len(problem.scene.robots)} robots ({', '.join(problem.scene.robot_names)}); "
            "several robots acting at once are not exported"
        )
    # a conjunction as its conjuncts' DFAs: F a1 & ... & F a30 is 30 two-state
    # components, where its minimal DFA would have 2^30 states
    dfas = spec_automata(problem.formula, source=spec, built=problem.dfa)
    task = export_pddl(problem.scene, dfas, abstraction=abstraction)
    domain, prob = write_pddl(task, out_dir, force=force)
    reads = "after grasps and places" if task.stutter_invariant else "after every action"
    what = "the DFA is" if len(dfas) == 1 else f"the DFAs of its {len(dfas)} conjuncts are"
    click.echo(f"wrote {domain} and {prob} ({abstraction} abstraction; {what} read {reads})")
