"""``ltlmanip view SCENE [PLAN]``: the web view of a scene and, optionally, a plan."""

from __future__ import annotations

import click

from ltlmanip.cli._interrupt import bounded_interrupt


@click.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.argument("plan_file", metavar="[PLAN]", required=False, type=click.Path(dir_okay=False))
@click.option("--host", default="127.0.0.1", show_default=True, help="Address to serve on.")
@click.option(
    "--port", type=click.IntRange(1, 65535), help="Port to serve on [default: a free one]."
)
@click.option(
    "--html",
    "html_out",
    type=click.Path(dir_okay=False),
    help="Write a self-contained page that plays the plan with no server, and exit.",
)
@click.option("--force", is_flag=True, help="Overwrite an existing --html file.")
def view(
    scene: str,
    plan_file: str | None,
    host: str,
    port: int | None,
    html_out: str | None,
    force: bool,
) -> None:
    """Show SCENE (and PLAN, a plan.json) in the browser.

    Serves the view, prints its URL and runs until Ctrl-C. With --html, writes
    the page to a file instead (open it in any browser, no server needed).
    """
    from ltlmanip.plan import load_plan
    from ltlmanip.scene import load_scene
    from ltlmanip.view import show_plan

    the_scene = load_scene(scene)
    plan = load_plan(plan_file) if plan_file is not None else None
    with bounded_interrupt():
        show_plan(
            the_scene, plan, html=html_out, force=force, host=host, port=port, announce=click.echo
        )
