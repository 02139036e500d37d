"""Batch manifests: a TOML file of cartesian sweeps, expanded into :class:`RunSpec` s.

See ``docs/batch.md`` for the format. Paths inside a manifest are relative to
the manifest file. Every expanded run gets a stable id (a hash of its inputs),
so re-running a manifest can skip the runs already in the output file.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import tomllib
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from ltlmanip.api import PlanOptions
from ltlmanip.errors import ManifestError, did_you_mean, list_names, not_utf8

SWEEP_KEYS = (
    "name",
    "scenes",
    "specs",
    "abstractions",
    "searches",
    "planners",
    "seeds",
    "runs",
    "time_limit",
    "kill_grace",
    "query_time",
    "task_only",
)
"""Keys of a ``[[sweep]]`` table; all but ``name`` may also be defaults in ``[batch]``."""
BATCH_KEYS = ("output", "plans", *SWEEP_KEYS)
TOP_KEYS = ("batch", "sweep")

DEFAULT_KILL_GRACE = 5.0
"""Seconds a worker may run past ``time_limit`` (start-up, partial plan) before it is killed."""


@dataclass(frozen=True)
class RunSpec:
    """One expanded run: everything a worker needs, as plain JSON-able data."""

    run_id: str
    """Stable hash of the inputs below (not of the sweep name or absolute paths)."""
    sweep: str
    """Name of the sweep that produced this run (for grouping summaries)."""
    scene: str
    """Scene path as written in the manifest, normalised, relative to the manifest."""
    spec: str
    """Spec path, like ``scene``."""
    scene_path: str
    """Absolute scene path the worker opens."""
    spec_path: str
    abstraction: str
    search: str
    planner: str | None
    """OMPL planner name; None means the scene's default."""
    seed: int
    task_only: bool
    time_limit: float | None
    """Per-run limit in seconds, given to the planner and enforced by killing the worker."""
    kill_grace: float
    """Seconds past ``time_limit`` before the worker process is killed."""
    query_time: float | None
    write_plan: bool = False
    """Send the run's plan back (``[batch] plans``); not part of the run id."""

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, doc: dict) -> RunSpec:
        return cls(**doc)

    @property
    def deadline(self) -> float | None:
        """Seconds after which the worker is killed (None: never)."""
        return None if self.time_limit is None else self.time_limit + self.kill_grace


@dataclass(frozen=True)
class Manifest:
    """A loaded manifest."""

    path: Path
    name: str
    output: Path
    """Absolute path of the JSON-lines results file."""
    runs: tuple[RunSpec, ...]
    """Expanded runs in manifest order, duplicates removed."""
    plans: Path | None = None
    """Absolute folder for the runs' plans, ``<run_id>.json`` (``[batch] plans``); None: none."""


def load_manifest(path: str | Path) -> Manifest:
    """Read and expand a manifest; raises ManifestError naming file, key and valid values."""
    path = Path(path)
    try:
        doc = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise ManifestError(path, "", "no such manifest file") from None
    except UnicodeDecodeError as err:
        why = f"{not_utf8(err)}; a manifest is a TOML file in UTF-8"
        raise ManifestError(path, "", why) from None
    except OSError as err:
        raise ManifestError(path, "", f"cannot read manifest: {err}") from None
    except tomllib.TOMLDecodeError as err:
        raise ManifestError(path, "", f"invalid TOML: {err}") from None
    return _build(path, doc, _registries())


def _registries() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Valid abstraction and search names, from the registries the planner uses."""
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.planning import SEARCHES

    return tuple(ABSTRACTIONS), tuple(SEARCHES)


def _build(path: Path, doc: dict, registries: tuple[tuple[str, ...], tuple[str, ...]]) -> Manifest:
    _check_keys(path, "", doc, TOP_KEYS)
    defaults = doc.get("batch", {})
    if not isinstance(defaults, dict):
        raise ManifestError(path, "batch", "must be a table ([batch])")
    _check_keys(path, "batch", defaults, BATCH_KEYS)
    if "name" in defaults and not isinstance(defaults["name"], str):
        raise ManifestError(path, "batch.name", "must be a string")
    sweeps = doc.get("sweep")
    if not isinstance(sweeps, list) or not sweeps:
        raise ManifestError(path, "sweep", "the manifest needs at least one [[sweep]] table")
    base = path.parent
    output = defaults.get("output", f"{path.stem}.jsonl")
    if not isinstance(output, str) or not output:
        raise ManifestError(path, "batch.output", "must be a non-empty path string")
    if "seeds" in defaults and "runs" in defaults:
        raise ManifestError(path, "batch", "give either 'seeds' or 'runs', not both")
    plans = defaults.get("plans")
    if plans is not None and (not isinstance(plans, str) or not plans):
        raise ManifestError(path, "batch.plans", "must be a non-empty folder path string")
    shared = {k: v for k, v in defaults.items() if k not in ("output", "name", "plans")}
    runs: dict[str, RunSpec] = {}
    for i, sweep in enumerate(sweeps):
        key = f"sweep[{i}]"
        if not isinstance(sweep, dict):
            raise ManifestError(path, key, "must be a table ([[sweep]])")
        _check_keys(path, key, sweep, SWEEP_KEYS)
        inherited = shared
        if "seeds" in sweep or "runs" in sweep:  # a sweep's own seeds replace the default ones
            inherited = {k: v for k, v in shared.items() if k not in ("seeds", "runs")}
        merged = {**inherited, **sweep}
        for run in _expand(path, key, base, merged, registries, default_name=f"sweep{i}"):
            runs.setdefault(run.run_id, replace(run, write_plan=plans is not None))
    return Manifest(
        path=path,
        name=str(defaults.get("name", path.stem)),
        output=(base / output).resolve(),
        runs=tuple(runs.values()),
        plans=(base / plans).resolve() if plans is not None else None,
    )


def _check_keys(path: Path, where: str, table: dict, allowed: tuple[str, ...]) -> None:
    for k in table:
        if k not in allowed:
            at = f"{where}.{k}" if where else k
            raise ManifestError(
                path,
                at,
                f"unknown key{did_you_mean(k, allowed)}; valid keys: {list_names(allowed)}",
            )


def _expand(path, key, base, sweep, registries, *, default_name):
    abstraction_names, search_names_valid = registries
    name = sweep.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise ManifestError(path, f"{key}.name", "must be a non-empty string")
    scenes = [_file(path, f"{key}.scenes", base, s) for s in _strings(path, key, sweep, "scenes")]
    specs = [_file(path, f"{key}.specs", base, s) for s in _strings(path, key, sweep, "specs")]
    abstractions = _strings(path, key, sweep, "abstractions", default=[PlanOptions.abstraction])
    for j, a in enumerate(abstractions):
        _choice(path, f"{key}.abstractions[{j}]", "abstraction", a, abstraction_names)
    search_names = _strings(path, key, sweep, "searches", default=[PlanOptions.search])
    for j, s in enumerate(search_names):
        _choice(path, f"{key}.searches[{j}]", "search", s, search_names_valid)
    planners = _strings(path, key, sweep, "planners", default=[None])
    seeds = _seeds(path, key, sweep)
    time_limit = _number(path, f"{key}.time_limit", sweep.get("time_limit"), positive=True)
    grace = _number(path, f"{key}.kill_grace", sweep.get("kill_grace", DEFAULT_KILL_GRACE))
    assert grace is not None  # TOML has no null, and the default is a number
    query_time = _number(path, f"{key}.query_time", sweep.get("query_time"), positive=True)
    task_only = sweep.get("task_only", False)
    if not isinstance(task_only, bool):
        raise ManifestError(path, f"{key}.task_only", "must be true or false")
    for (scene, scene_abs), (spec, spec_abs), a, s, p, seed in itertools.product(
        scenes, specs, abstractions, search_names, planners, seeds
    ):
        yield make_run(
            sweep=name,
            scene=scene,
            spec=spec,
            scene_path=scene_abs,
            spec_path=spec_abs,
            abstraction=a,
            search=s,
            planner=p,
            seed=seed,
            task_only=task_only,
            time_limit=time_limit,
            query_time=query_time,
            kill_grace=grace,
        )


def make_run(
    *,
    sweep: str,
    scene: str,
    spec: str,
    scene_path: str,
    spec_path: str,
    abstraction: str,
    search: str,
    planner: str | None,
    seed: int,
    task_only: bool,
    time_limit: float | None,
    query_time: float | None,
    kill_grace: float,
) -> RunSpec:
    """The :class:`RunSpec` of one run, its id the :func:`run_id` of its inputs
    (everything but ``sweep``, the absolute paths and ``kill_grace``)."""
    inputs: dict[str, Any] = {
        "scene": scene,
        "spec": spec,
        "abstraction": abstraction,
        "search": search,
        "planner": planner,
        "seed": seed,
        "task_only": task_only,
        "time_limit": time_limit,
        "query_time": query_time,
    }
    return RunSpec(
        run_id=run_id(inputs),
        sweep=sweep,
        scene_path=scene_path,
        spec_path=spec_path,
        kill_grace=kill_grace,
        **inputs,
    )


def run_id(inputs: dict) -> str:
    """Stable id of a run: 16 hex digits of the SHA-256 of its canonical inputs."""
    text = json.dumps(inputs, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _strings(path, key, sweep, field, default=None) -> list:
    value = sweep.get(field, default)
    if value is None:
        raise ManifestError(path, f"{key}.{field}", "missing (a string or a list of strings)")
    values = [value] if isinstance(value, str) else value
    if (
        not isinstance(values, list)
        or not values
        or not all((isinstance(v, str) and v) or v is None for v in values)
    ):
        raise ManifestError(
            path, f"{key}.{field}", "must be a string or a non-empty list of strings"
        )
    return values


def _file(path: Path, key: str, base: Path, ref: str) -> tuple[str, str]:
    full = (base / ref).resolve()
    if not full.is_file():
        raise ManifestError(path, key, f"no such file {ref!r} (looked for {full})")
    return os.path.normpath(ref), str(full)


def _choice(path, key, what, value, choices) -> None:
    if value not in choices:
        raise ManifestError(
            path,
            key,
            f"unknown {what} {value!r}{did_you_mean(value, choices)}; "
            f"valid {what}s: {list_names(choices)}",
        )


def _seeds(path: Path, key: str, sweep: dict) -> list[int]:
    if "seeds" in sweep and "runs" in sweep:
        raise ManifestError(path, key, "give either 'seeds' (a list) or 'runs' (a count), not both")
    if "seeds" in sweep:
        seeds = sweep["seeds"]
        ok = isinstance(seeds, list) and seeds and all(_is_int(s) and s >= 0 for s in seeds)
        if not ok:
            raise ManifestError(path, f"{key}.seeds", "must be a non-empty list of integers >= 0")
        return list(dict.fromkeys(seeds))
    runs = sweep.get("runs", 1)
    if not _is_int(runs) or runs < 1:
        raise ManifestError(path, f"{key}.runs", f"must be an integer >= 1, got {runs!r}")
    return list(range(runs))


def _number(path: Path, key: str, value, *, positive: bool = False) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
        raise ManifestError(path, key, f"must be a number of seconds >= 0, got {value!r}")
    if positive and value == 0:
        raise ManifestError(path, key, "must be > 0")
    return float(value)


def _is_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)
