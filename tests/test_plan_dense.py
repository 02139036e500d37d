"""Dense tables: every plan ``ltlmanip plan`` writes passes its own validation, over seeds.

On a table whose objects stand 5 cm apart the held object passes neighbours by
millimetres, where the planner's edge checks and the validator's samples of the
timed trajectory are most likely to disagree; the loop must refuse such a
trajectory and plan again rather than write it (exit 5).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from _dense_table import SPEC, write_dense_table

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_a_dense_table_plan_validates(tmp_path, seed):
    scene = write_dense_table(tmp_path)
    out = tmp_path / "plan.json"
    cmd = [sys.executable, "-m", "ltlmanip", "plan", str(scene), str(SPEC)]
    cmd += ["-o", str(out), "--seed", str(seed), "-q"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr  # 5 would be a plan its validation rejected
    plan = json.loads(out.read_text())
    assert plan["status"] == "complete"
    assert [a["kind"] for a in plan["actions"]].count("place") >= 5
