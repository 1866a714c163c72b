"""Every script in examples/ runs, as a user would run it (a subprocess in a fresh folder), with small settings,
and prints what its docstring promises."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def run(script: str, *args: str, cwd: Path, timeout: float = 300) -> str:
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args], cwd=cwd, capture_output=True, text=True, timeout=timeout
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc.stdout


def test_every_example_script_has_a_test():
    scripts = {p.name for p in EXAMPLES.glob("*.py")}
    tested = {
        "hand_to_urdf_mjcf.py",
        "workspace.py",
        "grasp_analyze_stiffness.py",
        "synthesize_and_simulate.py",
        "design_study.py",
    }
    assert scripts == tested


def test_hand_to_urdf_and_mjcf(tmp_path):
    out = run("hand_to_urdf_mjcf.py", "--hl", "0.173", "--hb", "0.079", "--side", "left", "--out", "hand", cwd=tmp_path)
    import fivehand

    urdf = (tmp_path / "hand" / "fivehand_left.urdf").read_text()
    assert urdf == fivehand.urdf_string(hl=0.173, hb=0.079, side="left")
    assert (tmp_path / "hand" / "fivehand_left.xml").is_file()
    assert "MuJoCo loads the scene: 25 joints, 25 actuators" in out, out


def test_workspace(tmp_path):
    out = run("workspace.py", "--grid", "3", "--out", "ws", cwd=tmp_path)
    rows = [line.split() for line in out.splitlines()]
    volumes = {
        r[0]: float(r[2]) for r in rows if len(r) == 3 and r[0] in ("thumb", "index", "middle", "ring", "little")
    }
    assert len(volumes) == 5 and all(v > 0 for v in volumes.values()), out
    assert "envelope: a ball of" in out
    assert (tmp_path / "ws" / "fig2_workspace.png").stat().st_size > 10_000


def test_a_grasp_analyzed_and_its_stiffness(tmp_path):
    out = run("grasp_analyze_stiffness.py", "--out", "g", cwd=tmp_path)
    doc = tmp_path / "g" / "box_grasp.json"
    assert json.loads(doc.read_text())["format"].startswith("fivehand-grasp/")
    assert "force closure True" in out and "force QP solved" in out, out
    assert "residuals small: True" in out, out
    # the same analysis of a document given on the command line
    again = run("grasp_analyze_stiffness.py", str(doc), cwd=tmp_path)
    assert again.splitlines()[1:] == out.splitlines()[2:], (out, again)


@pytest.mark.slow
def test_synthesize_then_simulate(tmp_path):
    pytest.importorskip("mujoco")
    out = run("synthesize_and_simulate.py", "--out", "hold", cwd=tmp_path)
    assert (tmp_path / "hold" / "ball_grasp.json").is_file()
    assert "held along gravity: True" in out, out


@pytest.mark.slow
def test_design_study(tmp_path):
    out = run(
        "design_study.py",
        "--seeds",
        "1",
        "--attempts",
        "20",
        "--grid",
        "3",
        "--workers",
        "1",
        "--no-figures",
        "--out",
        "study",
        cwd=tmp_path,
    )
    assert (tmp_path / "study" / "design.csv").is_file() and (tmp_path / "study" / "seeds.csv").is_file()
    header, *rows = out.splitlines()[-3:]
    assert header.startswith("hand") and [r.split()[0] for r in rows] == ["female-p5", "large"], out
    for r in rows:
        hl, hb, mass, rate, eps, ratio = map(float, r.split()[1:])
        assert 0 < mass < 1 and 0 <= rate <= 1 and eps >= 0, r
    # the larger hand is the heavier one
    assert float(rows[1].split()[3]) > float(rows[0].split()[3])
    # examples/design/read_study.py reads the folder
    stats = run("design/read_study.py", "study", cwd=tmp_path)
    assert "per hand, mean" in stats and "paired comparisons: " in stats, stats
