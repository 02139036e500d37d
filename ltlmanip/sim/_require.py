"""The one place that imports MuJoCo; a clear error when the ``sim`` extra is missing."""

from __future__ import annotations

from types import ModuleType

from ltlmanip.errors import SimUnavailableError


def require_mujoco() -> ModuleType:
    """The ``mujoco`` module, or :class:`SimUnavailableError` naming the extra to install."""
    try:
        import mujoco
    except ImportError:
        raise SimUnavailableError() from None
    return mujoco
