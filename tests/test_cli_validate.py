"""``ltlmanip validate`` as a real process: it imports only what validation needs."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from ltlmanip.errors import EXIT_OK

ROOT = Path(__file__).resolve().parent.parent
SERVING = str(ROOT / "scenes" / "serving.toml")

PLANNER_ONLY = (
    "ompl",
    "numba",
    "scipy.optimize",
    "ltlmanip.synergy._loop",
    "ltlmanip.synergy._joint",
    "ltlmanip.planning._astar",
    "ltlmanip.planning._product",
    "ltlmanip.abstraction",
    "ltlmanip.motion._planner",
    "ltlmanip.plan._assemble",
)
"""Modules of the planner (OMPL, the compiled kinematics, the loop, the searches and the
abstractions they search, plan assembly) that validating a plan has no use for."""

PROBE = (
    "import atexit, json, sys\n"
    f"planner_only = {PLANNER_ONLY!r}\n"
    # registered first, so it runs after every other exit handler, just before the
    # console program ends the process
    "atexit.register(lambda: print(json.dumps([m for m in planner_only if m in sys.modules])))\n"
    "sys.argv = ['ltlmanip', *sys.argv[1:]]\n"
    "from ltlmanip.cli.main import main\n"
    "main()\n"
)
"""Runs the console program on its arguments; its last line of output lists the modules
of :data:`PLANNER_ONLY` the process imported."""


def loaded(*args: str) -> list[str]:
    """The :data:`PLANNER_ONLY` modules an ``ltlmanip ARGS`` process had imported at its end."""
    proc = subprocess.run(
        [sys.executable, "-c", PROBE, *args], capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == EXIT_OK, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_validate_imports_none_of_the_planner(tmp_path):
    spec = tmp_path / "trash.ltl"
    spec.write_text("F can@trash\n")
    out = tmp_path / "plan.json"
    # the probe sees what a process imports: planning imports the loop, the searches and
    # numba (OMPL only for a query its straight shortcuts cannot answer)
    planned = loaded("plan", SERVING, str(spec), "-o", str(out), "-q")
    assert {"numba", "ltlmanip.synergy._loop", "ltlmanip.planning._astar"} <= set(planned)
    assert loaded("validate", SERVING, str(spec), str(out)) == []
