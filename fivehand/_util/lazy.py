"""Lazy re-exports: a package's public names imported from its submodules on first use.

``import fivehand`` (and every CLI call) stays light because scipy, proxsuite,
trimesh, meshcat and MuJoCo load only when a feature needs them. Each package
that re-exports lazily calls :func:`attach` once::

    __getattr__, __dir__ = attach(__name__, {"hold_test": "protocol", ...})
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any


def attach(package: str, table: Mapping[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The module-level ``__getattr__`` and ``__dir__`` of ``package``.

    Args:
        package: The package's ``__name__``.
        table: ``{public name: submodule}``; the submodule is relative to ``package``.
    """

    def __getattr__(name: str) -> Any:
        sub = table.get(name)
        if sub is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{sub}"), name)
        setattr(sys.modules[package], name, value)  # the next lookup is a plain attribute
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(table))

    return __getattr__, __dir__
