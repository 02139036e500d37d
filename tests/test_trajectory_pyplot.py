"""toppra is imported without matplotlib; its ``plt`` still reaches the real pyplot on use."""

from __future__ import annotations

import subprocess
import sys

import pytest


def _run(code: str) -> str:
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()


def test_importing_the_toppra_adapter_imports_no_matplotlib():
    out = _run(
        "import sys\n"
        "import ltlmanip.trajectory._toppra\n"
        "print('matplotlib' in sys.modules, 'matplotlib.pyplot' in sys.modules)\n"
    )
    assert out == ["False", "False"]


def test_toppra_plt_is_the_real_pyplot_once_used_and_later_imports_are_real():
    out = _run(
        "import sys\n"
        "import ltlmanip.trajectory._toppra\n"
        "import toppra.algorithm.algorithm as alg\n"
        "import matplotlib\n"
        "import matplotlib.pyplot as plt\n"
        "print(type(plt).__name__, type(matplotlib).__name__, alg.plt.plot is plt.plot)\n"
    )
    assert out == ["module", "module", "True"]


@pytest.mark.parametrize("first", ["matplotlib", "matplotlib.pyplot"])
def test_with_matplotlib_already_imported_toppra_gets_the_real_module(first):
    out = _run(
        f"import {first}\n"
        "import ltlmanip.trajectory._toppra\n"
        "import toppra.algorithm.algorithm as alg\n"
        "print(type(alg.plt).__name__)\n"
    )
    assert out == ["module"]


def test_a_deferred_block_that_raises_leaves_no_stand_in():
    out = _run(
        "import sys\n"
        "from ltlmanip.trajectory._pyplot import deferred_pyplot\n"
        "try:\n"
        "    with deferred_pyplot():\n"
        "        print('matplotlib.pyplot' in sys.modules)\n"
        "        raise RuntimeError\n"
        "except RuntimeError:\n"
        "    print('matplotlib' in sys.modules, 'matplotlib.pyplot' in sys.modules)\n"
    )
    assert out == ["True", "False", "False"]
