"""Import toppra without paying for matplotlib.pyplot, which it imports for its plots.

``toppra.algorithm.algorithm`` runs ``import matplotlib.pyplot as plt`` at
import time (and ``toppra.parametrizer`` tries to), only for plotting
helpers that ltlmanip never calls; importing matplotlib and pyplot would
add to the start-up of every planning process (and of every run of a batch;
the cost is in ``docs/benchmarks.md``).
While toppra is imported, :func:`deferred_pyplot` puts stand-ins for
``matplotlib`` and ``matplotlib.pyplot`` in ``sys.modules``; toppra keeps
the stand-in as its ``plt``, and the first attribute read from it imports
the real pyplot. The stand-ins leave ``sys.modules`` when the block ends,
so ``ltlmanip plot`` and any other code import matplotlib as usual.
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Iterator
from contextlib import contextmanager


class _Deferred(types.ModuleType):
    """Stands for a module; the first attribute read imports the real one and reads it there."""

    def __getattr__(self, name: str):
        return getattr(importlib.import_module(self.__name__), name)


@contextmanager
def deferred_pyplot() -> Iterator[None]:
    """Within the block, ``import matplotlib.pyplot`` binds a stand-in (see the module doc)."""
    if "matplotlib" in sys.modules or "matplotlib.pyplot" in sys.modules:
        yield  # already paid for
        return
    parent, pyplot = _Deferred("matplotlib"), _Deferred("matplotlib.pyplot")
    vars(parent)["pyplot"] = pyplot  # ``import matplotlib.pyplot as plt`` reads it there
    sys.modules["matplotlib"], sys.modules["matplotlib.pyplot"] = parent, pyplot
    try:
        yield
    finally:
        for name, stand_in in (("matplotlib", parent), ("matplotlib.pyplot", pyplot)):
            if sys.modules.get(name) is stand_in:
                del sys.modules[name]
