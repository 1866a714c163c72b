"""``fivehand urdf`` and ``fivehand info``: outputs that load, exit 2 on bad input."""

import io
import json
import subprocess
import sys

import pinocchio as pin
import pytest
import yourdfpy
from reference import TABLES

from fivehand.cli import main


def run_cli(*argv):
    """The CLI in a subprocess, as a user runs it: (returncode, stdout, stderr)."""
    proc = subprocess.run([sys.executable, "-m", "fivehand", *argv], capture_output=True, text=True, timeout=120)
    return proc.returncode, proc.stdout, proc.stderr


def test_urdf_to_stdout_loads_in_pinocchio_and_yourdfpy():
    code, out, err = run_cli("urdf", "--hl", "0.2", "--hb", "0.095", "--side", "left")
    assert code == 0, err
    model = pin.buildModelFromXML(out)
    assert model.nq == 25
    robot = yourdfpy.URDF.load(io.StringIO(out), load_meshes=False)
    assert robot.validate() and robot.robot.name == "fivehand_left"


def test_urdf_to_file(tmp_path, capsys):
    path = tmp_path / "hand.urdf"
    assert main(["urdf", "--hl", "0.19", "--hb", "0.09", "-o", str(path)]) == 0
    assert capsys.readouterr().out == ""
    assert pin.buildModelFromUrdf(str(path)).nq == 25


def test_info_json_reports_tables_dof_mass_and_tips(capsys):
    assert main(["info", "--hl", "0.2", "--hb", "0.1", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    for finger, table in TABLES.items():
        assert list(info["segments"][finger].values()) == pytest.approx(table(0.2, 0.1), abs=1e-12)
    assert info["dof_total"] == 25
    assert info["dof"] == {"thumb": 5, "index": 4, "middle": 4, "ring": 6, "little": 6}
    assert len(info["joints"]) == 25
    joint = next(j for j in info["joints"] if j["name"] == "index_pip_flex")
    assert (joint["lower_deg"], joint["upper_deg"]) == pytest.approx((0.0, 110.0))
    assert 0.2 < info["total_mass_kg"] < 1.0
    # Neutral pose: the middle fingertip lies on the x axis at 1.001 HL.
    assert info["tips_neutral"]["middle"] == pytest.approx([1.001 * 0.2, 0.0, 0.0], abs=1e-12)


def test_info_table_lists_every_joint(capsys):
    assert main(["info"]) == 0
    text = capsys.readouterr().out
    assert "DoF: 25" in text and "Total mass" in text
    assert all(f"{f}_tip" not in text for f in TABLES)  # tips are listed by finger
    assert text.count("_flex") == 17 and text.count("_abd") == 8


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["urdf", "--hl", "-0.19"], "hl='-0.19'"),
        (["urdf", "--hl", "0"], "hl='0'"),
        (["urdf", "--hl", "nan"], "hl='nan'"),
        (["urdf", "--hl", "inf"], "hl='inf'"),
        (["urdf", "--hl", "big"], "hl='big'"),
        (["urdf", "--hl", "0.9"], "[0.05, 0.5] m"),
        (["urdf", "--hb", "0.3"], "[0.02, 0.25] m"),
        (["urdf", "--hl", "0.19", "--hb", "0.03"], "hb/hl"),
        (["urdf", "--side", "both"], "right | left"),
        (["urdf", "--proportions", "golden"], "paper | buchholz"),
        (["info", "--hb", "-1"], "hb='-1'"),
    ],
)
def test_bad_input_exits_2_with_one_line_and_no_file(tmp_path, argv, needle):
    out = tmp_path / "hand.urdf"
    code, stdout, stderr = run_cli(*argv, *(["-o", str(out)] if argv[0] == "urdf" else []))
    assert code == 2
    assert stdout == ""
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in stderr
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_output_into_missing_directory_exits_2(tmp_path):
    code, _, stderr = run_cli("urdf", "-o", str(tmp_path / "no" / "such" / "hand.urdf"))
    assert code == 2 and "does not exist" in stderr


def test_output_file_gets_the_usual_permissions(tmp_path):
    import os
    import stat

    path = tmp_path / "hand.urdf"
    assert main(["urdf", "-o", str(path)]) == 0
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
