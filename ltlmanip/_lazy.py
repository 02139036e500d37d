"""Lazy package faces: names a package exports but imports only when first asked for.

A package's ``__init__`` stays its face (STYLE.md 8): callers still write
``from ltlmanip.plan import assemble_plan``. The names only the planner needs (the
synergy loop, the product searches, OMPL's planners) are listed in the face as name ->
private module, and the module-level ``__getattr__`` (PEP 562) built here imports that
module the first time one of its names is asked for; the light names (a plan's data
model and validator, the loop's statistics record, the search's memory budget) are
imported as before. So ``ltlmanip validate``, which needs the light half of ``plan``,
``synergy``, ``planning`` and ``motion``, never imports the loop, the searches or OMPL
(``tests/test_cli_validate.py``), while ``plan`` imports them as it always did.

Why a lazy face rather than moving the validator's needs to a package of their own: the
split follows what each command needs, not a concept, and the names stay where a reader
looks for them. Each face also imports its lazy names under ``TYPE_CHECKING``, so type
checkers and readers see every name's origin.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping


def lazy_face(
    package: str, modules: Mapping[str, tuple[str, ...]]
) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package``, which exports ``modules``' names lazily.

    ``modules`` maps a private module of the package (``"_assemble"``) to the names it
    provides. The first access to a name imports its module and stores the name in the
    package, so later accesses are plain attribute reads. An unknown name raises
    :class:`AttributeError`, as for any module.
    """
    where = {name: module for module, names in modules.items() for name in names}

    def __getattr__(name: str) -> object:
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(where))

    return __getattr__, __dir__
