"""``ltlmanip check SCENE [SPEC]``: validate and summarise a scene (and a spec over it)."""

from __future__ import annotations

import click


@click.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.argument("spec", type=click.Path(dir_okay=False), required=False)
def check(scene: str, spec: str | None) -> None:
    """Validate SCENE (and SPEC against it) and print a summary.

    Lists objects, locations with labels, the location graph, |Aφ| of the
    spec and the reachable size of each abstraction.
    """
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.scene import load_scene

    loaded = load_scene(scene)
    for line in scene_summary(loaded):
        click.echo(line)
    if spec is not None:
        from ltlmanip.automaton import LazyDfa
        from ltlmanip.problem import load_problem

        problem = load_problem(scene, spec)
        dfa = problem.dfa
        click.echo(f"spec {spec}: {problem.formula}")
        click.echo(f"  propositions: {', '.join(dfa.propositions) or '(none)'}")
        if isinstance(dfa, LazyDfa):
            click.echo("  |Aφ|: not built, past the size budget; plan steps the DFA lazily")
        else:
            click.echo(f"  |Aφ| = {dfa.size} DFA states (minimal, rejecting sink not counted)")
    for name, cls in sorted(ABSTRACTIONS.items()):
        click.echo(f"reachable {name} abstraction: about {cls.reachable_size(loaded):,} nodes")


def scene_summary(scene) -> list[str]:
    """Human-readable lines describing a loaded scene."""
    occupant = {o.initial: o.name for o in scene.objects}
    lines = [f"scene {scene.name}: {scene.description}".rstrip(": ")]
    if scene.robot is None:
        lines.append("robot: none (task-only scene)")
    else:
        r = scene.robot
        lines.append(
            f"robot: {r.urdf.name}, ee {r.ee_link}, {len(r.joints)} joints "
            f"({', '.join(r.joints)}), approach {r.approach:g} m"
        )
    lines.append(
        f"objects ({len(scene.objects)}): "
        + ", ".join(f"{o.name}@{o.initial}" for o in scene.objects)
    )
    lines.append(f"locations ({len(scene.locations)}):")
    for loc in scene.locations:
        labels = ", ".join(sorted(loc.labels)) or "-"
        here = f"  holds {occupant[loc.name]}" if loc.name in occupant else ""
        lines.append(f"  {loc.name:<8} labels: {labels}{here}")
    lines.append(f"labels: {', '.join(sorted(scene.labels)) or '(none)'}")
    g = scene.graph
    lines.append(
        f"location graph: areas {', '.join(g.areas) or '(none)'}, {len(g.edges)} edges, "
        f"robot starts at {scene.start_area}"
    )
    lines.append(f"obstacles: {', '.join(o.name for o in scene.obstacles) or '(none)'}")
    return lines
