"""fivehand imports from any working directory, also one holding a folder named ``fivehand``
(a clone of the repository seen from its parent), not only from the repository root."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

CODE = (
    "import sys, fivehand\n"
    "hand = fivehand.load_hand(hl=0.18, hb=0.085)\n"
    "print(fivehand.__file__)\n"
    "print(hand.model.nq)\n"
)


def _run(cwd: Path, tmp_path: Path) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["FIVEHAND_CACHE_DIR"] = str(tmp_path / "cache")
    return subprocess.run([sys.executable, "-c", CODE], cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("contents", ["empty", "clone"])
def test_import_beside_a_folder_named_fivehand(tmp_path, contents):
    # A folder named fivehand without __init__.py is a namespace-package candidate: an editable
    # install whose finder comes after the path finder would import it instead of the package.
    shadow = tmp_path / "fivehand"
    shadow.mkdir()
    if contents == "clone":  # what a clone looks like from its parent: the package one level down
        (shadow / "README.md").write_text("# fivehand\n")
        (shadow / "fivehand").mkdir()
        (shadow / "urdf").mkdir()
    out = _run(tmp_path, tmp_path)
    assert out.returncode == 0, out.stderr
    path, nq = out.stdout.split()
    assert Path(path) == ROOT / "fivehand" / "__init__.py"
    assert int(nq) == 25


def test_import_from_the_repository_parent(tmp_path):
    out = _run(ROOT.parent, tmp_path)
    assert out.returncode == 0, out.stderr
    assert Path(out.stdout.split()[0]) == ROOT / "fivehand" / "__init__.py"
