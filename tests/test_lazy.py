"""Lazy package faces (``ltlmanip/_lazy.py``): every exported name resolves, at its first use."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

LAZY_FACES = (
    "ltlmanip.plan",
    "ltlmanip.planning",
    "ltlmanip.synergy",
    "ltlmanip.motion",
    "ltlmanip.abstraction",
    "ltlmanip.scene",
)


@pytest.mark.parametrize("name", LAZY_FACES)
def test_every_exported_name_resolves_and_is_listed(name):
    package = importlib.import_module(name)
    for export in package.__all__:
        assert getattr(package, export) is not None
        assert export in dir(package)
    with pytest.raises(AttributeError, match="has no attribute 'no_such_name'"):
        package.no_such_name  # noqa: B018


def test_a_lazy_name_imports_its_module_at_its_first_use():
    code = (
        "import json, sys\n"
        "import ltlmanip.plan as plan\n"
        "before = 'ltlmanip.plan._assemble' in sys.modules\n"
        "f = plan.assemble_plan\n"
        "from ltlmanip.plan._assemble import assemble_plan\n"
        "print(json.dumps([before, 'ltlmanip.plan._assemble' in sys.modules,"
        " f is assemble_plan, 'assemble_plan' in vars(plan)]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout) == [False, True, True, True]


def test_a_one_robot_task_only_plan_imports_no_joint_abstraction_and_no_scene_generator():
    root = Path(__file__).resolve().parents[1]
    scene, spec = root / "scenes" / "bar_k3.toml", root / "specs" / "bar_phi1.ltl"
    code = (
        "import json, sys\n"
        "from ltlmanip.cli.main import _run\n"
        f"sys.argv = ['ltlmanip', 'plan', {str(scene)!r}, {str(spec)!r}, '--task-only']\n"
        "code = _run()\n"
        "names = [m for m in sys.modules if m.startswith('ltlmanip.')]\n"
        "print(json.dumps([code, sorted(m for m in names if 'joint' in m or 'generate' in m"
        " or 'starter' in m)]), file=sys.stderr)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stderr.strip().splitlines()[-1]) == [0, []]
