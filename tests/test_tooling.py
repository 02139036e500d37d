"""The tree stays lint-clean, formatted and type-clean (ruff, mypy; see pyproject.toml)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def ruff(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "ruff", *args, "--no-cache"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_ruff_lint_is_clean():
    proc = ruff("check", ".")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_ruff_format_is_clean():
    proc = ruff("format", "--check", ".")
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.slow
def test_mypy_is_clean(tmp_path):
    """mypy over the package (``[tool.mypy]``: ``packages = ["ltlmanip"]``) reports nothing;
    its cache goes to ``tmp_path``, so the run writes nothing in the repo."""
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--cache-dir", str(tmp_path / "mypy-cache")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, "mypy findings:\n" + proc.stdout + proc.stderr


def test_ci_runs_the_readme_quick_start_verbatim_in_order():
    readme = (ROOT / "README.md").read_text()
    block = readme.split("## Quick start", 1)[1].split("```bash\n", 1)[1].split("```", 1)[0]
    commands = block.strip().splitlines()
    assert len(commands) == 2 and commands[0].startswith("pip install -e . && ltlmanip plan")
    ci = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert ci[-2:] == commands, ".ci/run must end with the README's quick start, verbatim"


def _private_imports(path: Path) -> list[str]:
    """``ltlmanip.X._y`` (or ``from ltlmanip.X import _y``) imports in ``path`` from outside X."""
    rel = path.relative_to(ROOT / "ltlmanip").with_suffix("")
    own = rel.parts[0] if len(rel.parts) > 1 else None  # None: a top-level module
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        else:
            continue
        for target in targets:
            parts = target.split(".")
            if parts[0] != "ltlmanip" or len(parts) < 3 or parts[1] == own:
                continue
            if parts[2].startswith("_"):
                found.append(f"{rel}.py:{node.lineno}: {target}")
    return found


def test_packages_import_each_other_only_through_their_faces():
    """STYLE.md 8: another package's ``__init__`` is its face; its ``_private`` modules are not."""
    found = [
        hit for path in sorted((ROOT / "ltlmanip").rglob("*.py")) for hit in _private_imports(path)
    ]
    assert not found, "imports of another package's private modules:\n" + "\n".join(found)


IMPORT_EACH_FIRST = """
import importlib, pkgutil, sys
import ltlmanip
first = ["ltlmanip." + m.name for m in pkgutil.iter_modules(ltlmanip.__path__)]
for name in [n for n in first if n != "ltlmanip.__main__"]:
    for key in [k for k in sys.modules if k.split(".")[0] == "ltlmanip"]:
        del sys.modules[key]
    importlib.import_module(name)  # an import cycle between faces fails for some entry
print(len(first))
"""


def test_every_package_face_imports_first_in_a_fresh_interpreter():
    """Faces importing each other (plan <-> synergy) work whichever is imported first."""
    proc = subprocess.run(
        [sys.executable, "-c", IMPORT_EACH_FIRST], capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    assert int(proc.stdout) > 15
