"""The xacro template is found from an installed wheel, not only from the source tree."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_wheel_installs_and_renders(tmp_path):
    wheels, target, source = tmp_path / "wheels", tmp_path / "site", tmp_path / "source"
    # a copy without build/ (a stale build/lib would ship packages the package list no longer names)
    top = {".git", ".venv", "build", "dist", "out", "report", ".mypy_cache", ".ruff_cache"}

    def ignore(folder: str, names: list[str]) -> list[str]:
        here = top if Path(folder) == ROOT else {"_build", "_autosummary", "__pycache__"}
        return [n for n in names if n in here or n.endswith(".egg-info")]

    shutil.copytree(ROOT, source, ignore=ignore)
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q"]
        + ["-w", str(wheels), str(source)],
        check=True,
        capture_output=True,
        timeout=300,
    )
    (wheel,) = wheels.glob("fivehand-*.whl")
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
        check=True,
        capture_output=True,
        timeout=300,
    )
    assert (target / "fivehand" / "urdf" / "fivehand.urdf.xacro").is_file()
    assert (target / "fivehand" / "urdf" / "hand_data.yaml").is_file()
    assert (target / "fivehand" / "py.typed").is_file()  # PEP 561: type checkers read the annotations
    assert list(target.glob("fivehand-*.dist-info/licenses/LICENSE")), "the licence text ships in the wheel"
    packages = sorted(p.parent.relative_to(ROOT) for p in (ROOT / "fivehand").rglob("__init__.py"))
    assert len(packages) > 10
    missing = [str(rel) for rel in packages if not (target / rel / "__init__.py").is_file()]
    assert missing == [], f"packages of the source tree missing from the wheel (pyproject's package list): {missing}"
    code = (
        "import fivehand, pinocchio, sys\n"
        "assert fivehand.__file__.startswith(sys.argv[1]), fivehand.__file__\n"
        "text = fivehand.urdf_string(hl=0.18, hb=0.085)\n"
        "print(pinocchio.buildModelFromXML(text).nq)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(target), "FIVEHAND_CACHE_DIR": str(tmp_path / "cache")}
    # Run from an empty folder so the source tree cannot be imported by accident.
    out = subprocess.run(
        [sys.executable, "-c", code, str(target)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "25"
