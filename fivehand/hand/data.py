"""Read ``urdf/hand_data.yaml``, the one source of the hand's numbers.

The xacro template and the Python code (DH tables, ``fivehand info``) read the
same file, shipped inside the package as ``fivehand.urdf``.
"""

from __future__ import annotations

import functools
import importlib.resources
from importlib.abc import Traversable
from pathlib import Path
from typing import Any

import yaml

TEMPLATE_PACKAGE = "fivehand.urdf"
TEMPLATE_NAME = "fivehand.urdf.xacro"
DATA_NAME = "hand_data.yaml"


def template_files() -> Traversable:
    """The package-data folder holding the xacro template (a Traversable).

    An installed wheel has it as the package ``fivehand.urdf``; an editable install in
    setuptools' compat mode (the Makefile's) puts only the repository root on ``sys.path``,
    where the folder is the checkout's top-level ``urdf/``.
    """
    try:
        return importlib.resources.files(TEMPLATE_PACKAGE)
    except ModuleNotFoundError:
        source = Path(__file__).resolve().parents[2] / "urdf"
        if (source / TEMPLATE_NAME).is_file():
            return source
        raise


@functools.lru_cache(maxsize=1)
def hand_data() -> dict[str, Any]:
    """The parsed ``hand_data.yaml`` (treat as read-only)."""
    text = (template_files() / DATA_NAME).read_text(encoding="utf-8")
    return yaml.safe_load(text)
