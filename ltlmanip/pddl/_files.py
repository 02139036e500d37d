"""Writing an export to disk and reading back the cost of a plan file."""

from __future__ import annotations

import re
from pathlib import Path

from ltlmanip.errors import OutputExistsError, PlanFileError
from ltlmanip.pddl._export import PddlTask

DOMAIN, PROBLEM = "domain.pddl", "problem.pddl"


def write_pddl(task: PddlTask, directory: Path | str, *, force: bool = False) -> tuple[Path, Path]:
    """Write ``domain.pddl`` and ``problem.pddl`` into ``directory`` (created if missing).

    Raises :class:`OutputExistsError` if either exists and ``force`` is false;
    nothing is written then.
    """
    out = Path(directory)
    paths = (out / DOMAIN, out / PROBLEM)
    if not force:
        for path in paths:
            if path.exists():
                raise OutputExistsError(path)
    out.mkdir(parents=True, exist_ok=True)
    paths[0].write_text(task.domain, encoding="utf-8")
    paths[1].write_text(task.problem, encoding="utf-8")
    return paths


def parse_plan_cost(path: Path | str) -> float:
    """The cost in a plan file's ``; cost = N (...)`` line (Fast Downward's ``sas_plan``)."""
    text = Path(path).read_text(encoding="utf-8")
    found = re.search(r";\s*cost\s*=\s*([0-9.]+)", text)
    if found is None:
        raise PlanFileError(f"{path}: no '; cost = N' line in the plan file")
    return float(found.group(1))
