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


LAYERS: dict[str, int] = {
    # 0: shared by all
    "errors": 0,
    "geometry": 0,
    "_lazy": 0,  # lazy package faces (imports no ltlmanip package)
    "_numba": 0,  # the kernels' numba options (imports no ltlmanip package)
    "_compiled": 0,  # imports a module of cached kernels (imports no ltlmanip package)
    "_output": 1,
    # 1: plain data, formulas, output files
    "ltl": 1,
    "scene": 1,
    "trajectory": 1,
    # 2-4: the pure core and the adapters it defines protocols for
    "automaton": 2,
    "abstraction": 2,
    "robot": 2,
    "world": 2,
    "planning": 3,
    "collision": 3,
    "synergy": 4,
    "motion": 4,
    "problem": 4,
    "pddl": 4,
    "plan": 5,
    # 6-10: faces users meet
    "_joint_api": 6,  # several robots acting: what api wires for them
    "sim": 6,
    "view": 6,
    "api": 7,
    "batch": 8,
    "cli": 9,
    "__main__": 10,
}
"""Each top-level package or module of ltlmanip and its layer: imports only go down."""


def _package_imports(path: Path) -> set[tuple[str, int]]:
    """(package, line) of every ltlmanip package ``path`` imports, wherever the import is
    (module level, inside a function, or under ``TYPE_CHECKING``)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = (
                [node.module]
                if node.module != "ltlmanip"
                else [f"ltlmanip.{a.name}" for a in node.names]
            )
        else:
            continue
        for name in names:
            parts = name.split(".")
            if parts[0] == "ltlmanip" and len(parts) > 1 and parts[1] in LAYERS:
                found.add((parts[1], node.lineno))
    return found


def test_packages_form_layers_without_import_cycles():
    """STYLE.md 9: a package imports only packages of lower layers (so no cycle is possible);
    every package has a layer."""
    root = ROOT / "ltlmanip"
    tops = {p.stem if p.is_file() else p.name for p in root.iterdir()}
    tops -= {"__init__", "__pycache__", "robots"}  # the root face; byte code; URDF data
    assert tops <= set(LAYERS), f"packages without a layer: {sorted(tops - set(LAYERS))}"
    upward = []
    for path in sorted(root.rglob("*.py")):
        own = path.relative_to(root).parts[0].removesuffix(".py")
        if own == "__init__":  # the root face: only ``__version__``
            continue
        for target, line in sorted(_package_imports(path)):
            if target != own and LAYERS.get(target, 99) >= LAYERS[own]:
                rel = path.relative_to(ROOT)
                upward.append(
                    f"{rel}:{line}: {own} (layer {LAYERS[own]}) imports {target} "
                    f"(layer {LAYERS.get(target)})"
                )
    assert not upward, "imports that do not go down a layer:\n" + "\n".join(upward)


def _records(tree: ast.AST) -> dict[str, int]:
    """Dataclasses and NamedTuples defined in ``tree`` -> their number of fields."""
    out = {}
    for node in ast.walk(tree):
        if not isinstance(node, ast.ClassDef):
            continue
        decorated = any("dataclass" in ast.unparse(d) for d in node.decorator_list) or any(
            ast.unparse(b).endswith("NamedTuple") for b in node.bases
        )
        if decorated:
            fields = [s for s in node.body if isinstance(s, ast.AnnAssign)]
            fields = [s for s in fields if "ClassVar" not in ast.unparse(s.annotation)]
            out[node.name] = len(fields)
    return out


def test_records_with_more_than_four_fields_are_built_by_keyword():
    """STYLE.md 11: ``Plan(status=..., ...)``, not ``Plan(status, inputs, ...)``."""
    paths = sorted((ROOT / "ltlmanip").rglob("*.py"))
    trees = {path: ast.parse(path.read_text(), filename=str(path)) for path in paths}
    wide = {name for tree in trees.values() for name, n in _records(tree).items() if n > 4}
    found = []
    for path, tree in trees.items():
        foreign = {  # names this module takes from other libraries (rich's Progress, ...)
            a.asname or a.name
            for n in ast.walk(tree)
            if isinstance(n, ast.ImportFrom) and not (n.module or "").startswith("ltlmanip")
            for a in n.names
        }
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call) or not node.args:
                continue
            func = node.func
            name = func.id if isinstance(func, ast.Name) else getattr(func, "attr", None)
            if name in wide and name not in foreign and len(node.args) > 1:
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {name}(...)")
    assert not found, "records built from positional arguments:\n" + "\n".join(found)
