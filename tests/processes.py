"""Helpers for tests that kill runs: waiting until a killed run's worker processes are gone."""

from __future__ import annotations

import os
import time


def group_gone(pgid: int, timeout: float = 10.0) -> bool:
    """True once no process of group ``pgid`` is left, False after ``timeout`` seconds [s]."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False
