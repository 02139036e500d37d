"""``ltlmanip batch``: run a manifest of sweeps, or re-summarise a results file.

Exit codes (docs/batch.md): 0 the batch ran (individual runs may have failed;
see ``--fail-on``), 2 bad manifest or option, 6 a ``--fail-on`` condition
held, 8 the Dask scheduler was lost mid-batch, 130 interrupted (finished rows
are kept; rerun to resume).
"""

from __future__ import annotations

from pathlib import Path

import click

from ltlmanip.batch import (
    DEFAULT_RATIO,
    DEFAULT_REGRESSION_METRICS,
    ENGINES,
    FAIL_ON,
    METRICS,
    RENDERERS,
    DaskEngine,
    LocalEngine,
    check,
    load_baseline,
    load_manifest,
    read_rows,
    run_batch,
    summarise,
)
from ltlmanip.errors import BatchFailedError, InputError

_SUFFIX_FORMATS = {".csv": "csv", ".json": "json", ".md": "markdown", ".txt": "table"}


@click.command("batch")
@click.argument("manifest", required=False, type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    help="Results file (JSONL); default: the manifest's [batch] output.",
)
@click.option(
    "-j",
    "--jobs",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    help="Worker processes (local engine, or a new local Dask cluster).",
)
@click.option(
    "--resume/--restart",
    default=True,
    show_default=True,
    help="Skip runs already in the output, or start it afresh.",
)
@click.option("--engine", type=click.Choice(ENGINES), default="local", show_default=True)
@click.option(
    "--address", help="Dask scheduler address (tcp://HOST:PORT); default: start a local cluster."
)
@click.option(
    "--connect-timeout",
    type=click.FloatRange(min=0.1),
    default=10.0,
    show_default=True,
    help="Seconds to wait for the Dask scheduler, at start and when it goes away mid-batch.",
)
@click.option(
    "--summary",
    "summary_of",
    type=click.Path(path_type=Path),
    help="Only summarise this existing results file.",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(sorted(RENDERERS)),
    default="table",
    show_default=True,
    help="Summary format on stdout.",
)
@click.option(
    "--summary-out",
    type=click.Path(path_type=Path),
    multiple=True,
    help="Also write the summary here; format from the suffix (.csv .json .md .txt). Repeatable.",
)
@click.option(
    "--plot",
    type=click.Path(path_type=Path),
    help="Plot task time and |P| against scene size (needs the 'plot' extra).",
)
@click.option(
    "--fail-on",
    type=click.Choice(FAIL_ON),
    multiple=True,
    help="Exit 6 on an error/crash, a timeout/partial run, or a regression. Repeatable.",
)
@click.option(
    "--baseline",
    type=click.Path(path_type=Path),
    help="Summary JSON or results JSONL to compare against for --fail-on regression.",
)
@click.option(
    "--ratio",
    type=click.FloatRange(min=1.0),
    default=DEFAULT_RATIO,
    show_default=True,
    help="Regression: current mean > RATIO x baseline mean.",
)
@click.option(
    "--metric",
    "metrics",
    type=click.Choice(METRICS),
    multiple=True,
    help=f"Metrics checked for regressions (default: {', '.join(DEFAULT_REGRESSION_METRICS)}).",
)
@click.option(
    "--progress/--no-progress",
    default=True,
    help="Progress on stderr (a live bar on a terminal, plain lines otherwise).",
)
@click.option(
    "--dry-run", is_flag=True, help="List the expanded runs and whether each is done; run nothing."
)
def batch(
    manifest,
    output,
    jobs,
    resume,
    engine,
    address,
    connect_timeout,
    summary_of,
    fmt,
    summary_out,
    plot,
    fail_on,
    baseline,
    ratio,
    metrics,
    progress,
    dry_run,
) -> None:
    """Run MANIFEST (a TOML file of sweeps; see docs/batch.md) and summarise the results.

    Each run is its own process, killed past its time limit; rows are appended
    to the results file as runs finish, and rerunning skips finished runs.

    Exit codes: 0 ok, 2 bad manifest or option, 6 a --fail-on condition held,
    8 the Dask scheduler was lost, 130 interrupted (rerun to finish the rest).
    """
    if (manifest is None) == (summary_of is None):
        raise InputError("give either a MANIFEST to run or --summary RESULTS, not both or neither")
    if "regression" in fail_on and baseline is None:
        raise InputError("--fail-on regression needs --baseline FILE")
    if address is not None and engine != "dask":
        raise InputError("--address is for --engine dask")
    base = load_baseline(baseline) if baseline is not None else None
    if summary_of is not None:
        rows = read_rows(summary_of)
    else:
        loaded = load_manifest(manifest)
        if dry_run:
            _list(loaded, output)
            return
        runner = (
            LocalEngine(jobs=jobs)
            if engine == "local"
            else DaskEngine(address, jobs=jobs, connect_timeout=connect_timeout)
        )
        outcome = run_batch(loaded, runner, output=output, resume=resume, progress=progress)
        click.echo(
            f"{outcome.output}: ran {outcome.ran}, skipped {outcome.skipped} already done",
            err=True,
        )
        rows = list(outcome.rows)
    _report(rows, fmt, summary_out, plot)
    chosen = tuple(metrics) or DEFAULT_REGRESSION_METRICS
    failures = check(rows, tuple(fail_on), baseline=base, ratio=ratio, metrics=chosen)
    if failures:
        shown = "\n".join(f"  {f.condition}: {f.message}" for f in failures[:20])
        more = f"\n  ... and {len(failures) - 20} more" if len(failures) > 20 else ""
        raise BatchFailedError(f"batch failed ({len(failures)} findings):\n{shown}{more}")


def _report(rows, fmt, summary_out, plot) -> None:
    groups = summarise(rows)
    click.echo(RENDERERS[fmt](groups), nl=False)
    for path in summary_out:
        kind = _SUFFIX_FORMATS.get(path.suffix)
        if kind is None:
            raise InputError(
                f"--summary-out {path}: unknown suffix {path.suffix!r}; "
                f"valid: {', '.join(_SUFFIX_FORMATS)}"
            )
        path.write_text(RENDERERS[kind](groups))
    if plot is not None:
        from ltlmanip.batch import plot_scaling

        click.echo(f"plot: {plot_scaling(rows, plot)}", err=True)


def _list(loaded, output) -> None:
    path = output or loaded.output
    done = {r["run_id"] for r in read_rows(path)} if Path(path).exists() else set()
    for r in loaded.runs:
        mark = "done" if r.run_id in done else "todo"
        click.echo(
            f"{r.run_id}  {mark}  {r.sweep}  {r.scene}  {r.spec}  {r.abstraction}  "
            f"{r.search}  {r.planner or '-'}  seed={r.seed}"
        )
    click.echo(f"{len(loaded.runs)} runs, {len(done & {r.run_id for r in loaded.runs})} done")
