"""The one place that imports MuJoCo; a clear error when the ``sim`` extra is missing."""

from __future__ import annotations

import importlib.util
from types import ModuleType

from ltlmanip.errors import SimUnavailableError


def require_mujoco() -> ModuleType:
    """The ``mujoco`` module, or :class:`SimUnavailableError` naming the extra to install."""
    try:
        import mujoco
    except ImportError as err:
        try:
            installed = importlib.util.find_spec("mujoco") is not None
        except ValueError:  # blocked in sys.modules, as an environment without it behaves
            installed = False
        if not installed:
            raise SimUnavailableError() from None
        raise SimUnavailableError(f"which is installed but cannot be imported ({err})") from None
    return mujoco
