"""ltlmanip/_numba.py: numba's CPU target starts without importing scipy.linalg, and gives
its BLAS probe back afterwards."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
from _motion_scene import JOINTS, PANDA, START

from ltlmanip.robot import link_pose, load_robot


def _fresh(code: str) -> dict:
    """Run ``code`` in a new interpreter; it prints one JSON object."""
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=False
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    return json.loads(proc.stdout)


def test_the_kernels_load_without_scipy_linalg_and_give_the_same_pose():
    out = _fresh(
        "import json, sys\n"
        "from ltlmanip.robot import link_pose, load_robot\n"
        f"m = load_robot({str(PANDA)!r}, ee_link='panda_tcp', joints={JOINTS!r})\n"
        f"pose = link_pose(m, {list(START)!r}).tolist()\n"
        "print(json.dumps({'pose': pose, 'linalg': 'scipy.linalg' in sys.modules}))\n"
    )
    assert out["linalg"] is False
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    assert np.array(out["pose"]).tolist() == link_pose(model, START).tolist()


def test_a_later_kernel_that_calls_blas_still_finds_it():
    out = _fresh(
        "import json\n"
        "import numba, numpy as np\n"
        "import ltlmanip._numba\n"
        "@numba.njit\n"
        "def dot(a, b):\n"
        "    return np.dot(a, b)\n"
        "a = np.arange(9.0).reshape(3, 3)\n"
        "print(json.dumps({'dot': dot(a, a).tolist(), 'want': (a @ a).tolist()}))\n"
    )
    assert out["dot"] == out["want"]


def test_a_target_started_before_ltlmanip_is_left_as_it_was():
    out = _fresh(
        "import json, sys\n"
        "import numba\n"
        "numba.njit(lambda x: x + 1)(1)\n"  # the CPU target starts, probing BLAS
        "import ltlmanip._numba\n"
        "from numba.np import arraymath\n"
        "print(json.dumps({'blas': arraymath._HAVE_BLAS}))\n"
    )
    assert out["blas"] is True
