"""The Makefile's targets do what the README says (checked with ``make -n``, nothing is run)."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.skipif(shutil.which("make") is None, reason="needs make")


def _dry(target: str) -> str:
    """The commands ``make TARGET`` would run, the install stamps taken as up to date."""
    out = subprocess.run(
        ["make", "--no-print-directory", "-n", "-o", ".venv/.installed", "-o", ".venv/.notebooks", target],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    return out.stdout


def test_lab_passes_allow_root_exactly_when_run_as_root():
    (line,) = [x for x in _dry("lab").splitlines() if "jupyter lab" in x]
    assert ("--allow-root" in line) == (os.geteuid() == 0), line


def test_test_skips_the_slow_tests_and_ci_runs_them_too():
    assert '-m "not slow"' in _dry("test") or "-m 'not slow'" in _dry("test")
    assert "-m slow" in _dry("test-slow")
    ci = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert ci.index("make test") < ci.index("make test-slow")


def test_the_editable_install_puts_the_repository_on_the_path():
    text = (ROOT / "Makefile").read_text()
    assert "editable_mode=compat" in text and "$(EDITABLE) -e" in text
