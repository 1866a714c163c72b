"""MuJoCo, imported on first use: it is the optional extra ``fivehand[sim]``.

Everything in :mod:`fivehand.sim` reaches MuJoCo through :func:`mujoco_module`,
so that ``import fivehand.sim`` (and every CLI call) works without it, and a
missing install says how to get it instead of an ``ImportError`` from deep
inside a call.
"""

from __future__ import annotations

from types import ModuleType

from .._util.errors import MissingDependency

#: The extra that installs MuJoCo.
EXTRA = "sim"


def mujoco_module(purpose: str = "the MuJoCo hold test") -> ModuleType:
    """The ``mujoco`` module.

    Raises:
        MissingDependency: MuJoCo is not installed (the message names
            ``pip install fivehand[sim]``).
    """
    try:
        import mujoco
    except ImportError:
        raise MissingDependency("mujoco", EXTRA, purpose) from None
    return mujoco
