"""``ltlmanip dfa``: show the minimal DFA of a co-safe spec."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Literal

import click

from ltlmanip.automaton import DEFAULT_MAX_SIZE
from ltlmanip.errors import InputError

FORMATS = ("text", "json", "dot")


@click.command("dfa")
@click.argument("spec", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--formula", "-f", "formula_text", help="The formula inline instead of a SPEC file.")
@click.option(
    "--scene",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Scene whose object names and labels the atoms must use.",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(FORMATS),
    default="text",
    show_default=True,
    help="text: table; json: the documented document (docs/spec-language.md); dot: Graphviz.",
)
@click.option(
    "--max-size",
    type=click.IntRange(min=1),
    default=DEFAULT_MAX_SIZE,
    show_default=True,
    help="Size budget: states plus guard cubes (one per line of the transition listing). "
    "Past it (or past 4x it in exploration work) the command stops with exit 7 instead of "
    "building for minutes; `plan` steps such a DFA lazily.",
)
def dfa(
    spec: Path | None,
    formula_text: str | None,
    scene: Path | None,
    fmt: Literal["text", "json", "dot"],
    max_size: int,
) -> None:
    """Build the minimal DFA of the co-safe LTL formula in SPEC (or --formula)."""
    from ltlmanip.automaton import build_dfa
    from ltlmanip.ltl import check_names, parse, parse_file

    if (spec is None) == (formula_text is None):
        raise InputError("give exactly one of SPEC (a .ltl file) or --formula TEXT")
    if spec is not None:
        source, formula = str(spec), parse_file(spec)
    else:
        assert formula_text is not None  # exactly one of the two, checked above
        source = "--formula"
        formula = parse(formula_text, source=source)
    if scene is not None:
        from ltlmanip.scene import load_scene

        world = load_scene(scene, check_files=False)
        check_names(formula, [o.name for o in world.objects], world.labels, source=source)
    automaton = build_dfa(formula, source=source, max_size=max_size)
    if fmt == "json":
        click.echo(json.dumps(automaton.to_json(), indent=2))
    elif fmt == "dot":
        click.echo(automaton.to_dot(), nl=False)
    else:
        click.echo(text_table(automaton))


def text_table(automaton) -> str:
    """State count, propositions and a readable transition table."""
    from ltlmanip.automaton import guard_text

    a = automaton
    lines = [
        f"states: {a.size} (|Aφ|, without the rejecting sink; {a.num_states} in all)",
        f"propositions: {' '.join(a.propositions) or '(none)'}",
        f"initial: {a.initial}",
        f"accepting: {' '.join(map(str, sorted(a.accepting))) or '(none)'}",
        f"rejecting sink: {a.rejecting if a.rejecting is not None else '(none)'}",
        "states:",
    ]
    width = len(str(a.num_states - 1))
    lines += [f"  {s:>{width}}  {label}" for s, label in enumerate(a.state_labels)]
    lines.append("transitions:")
    lines += [
        f"  {t.src:>{width}} -> {t.dst:<{width}}  {guard_text(t.guard)}" for t in a.transitions
    ]
    return "\n".join(lines)
