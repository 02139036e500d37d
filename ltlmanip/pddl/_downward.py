"""Run Fast Downward (from the ``up-fast-downward`` wheel, in the ``bench`` and ``test`` extras).

Only benchmarks and tests use this; the planner itself never needs it.
"""

from __future__ import annotations

import importlib.util
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from ltlmanip.pddl._export import PddlTask
from ltlmanip.pddl._files import parse_plan_cost, write_pddl

LMCUT = "astar(lmcut())"
_UNSOLVED = (10, 11, 12)
"""Driver exit codes: unsolvable in translation, proved unsolvable, search found nothing."""
BLIND = "astar(blind())"


@dataclass(frozen=True)
class DownwardRun:
    """One Fast Downward run."""

    cost: float | None
    """Plan cost, None when no plan was found."""
    seconds: float
    """Wall time of the whole driver (translator + search, start-up included)."""
    plan: tuple[str, ...]
    """The plan's actions, as written in ``sas_plan``."""


def find_fast_downward() -> Path | None:
    """Path of ``fast-downward.py`` shipped by ``up-fast-downward``, or None if not installed."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    for root in spec.submodule_search_locations:
        driver = Path(root) / "downward" / "fast-downward.py"
        if driver.exists():
            return driver
    return None


def run_fast_downward(
    task: PddlTask, *, search: str = LMCUT, timeout: float = 600.0
) -> DownwardRun:
    """Solve ``task`` with Fast Downward's ``search`` in a scratch directory."""
    driver = find_fast_downward()
    if driver is None:
        raise FileNotFoundError("Fast Downward not found: pip install 'ltlmanip[bench]'")
    with tempfile.TemporaryDirectory() as tmp:
        domain, problem = write_pddl(task, tmp)
        t0 = time.perf_counter()
        proc = subprocess.Popen(
            [sys.executable, str(driver), str(domain), str(problem), "--search", search],
            cwd=tmp,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,  # the driver starts the search binary: kill both
        )
        try:
            stdout, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            raise
        seconds = time.perf_counter() - t0
        plan_file = Path(tmp) / "sas_plan"
        if not plan_file.exists():
            if proc.returncode in _UNSOLVED:
                return DownwardRun(None, seconds, ())
            raise RuntimeError(f"Fast Downward failed ({proc.returncode}):\n{stdout[-2000:]}")
        lines = plan_file.read_text(encoding="utf-8").splitlines()
        plan = tuple(x.strip("() ") for x in lines if x.startswith("("))
        return DownwardRun(parse_plan_cost(plan_file), seconds, plan)
