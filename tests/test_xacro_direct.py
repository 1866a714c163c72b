"""The xacro template used on its own, as docs/hand-model.md shows: defaults, side check, same hand."""

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import fivehand

TEMPLATE = Path(__file__).resolve().parents[1] / "urdf" / "fivehand.urdf.xacro"


def xacro(*args: str) -> subprocess.CompletedProcess:
    code = "import sys, xacro; sys.argv = ['xacro'] + sys.argv[1:]; xacro.main()"
    return subprocess.run(
        [sys.executable, "-c", code, str(TEMPLATE), *args], capture_output=True, text=True, timeout=120
    )


def canonical(urdf: str) -> str:
    return ET.canonicalize(urdf, strip_text=True, with_comments=False)


def test_readme_command_renders_the_same_right_hand_as_the_python_api():
    run = xacro("HL:=0.18", "HB:=0.085")
    assert run.returncode == 0, run.stderr
    assert ET.fromstring(run.stdout).get("name") == "fivehand_right"
    assert canonical(run.stdout) == canonical(fivehand.urdf_string(hl=0.18, hb=0.085))


def test_side_left_mirrors_and_an_unknown_side_is_an_error():
    left = xacro("HL:=0.18", "HB:=0.085", "side:=left")
    assert left.returncode == 0, left.stderr
    assert canonical(left.stdout) == canonical(fivehand.urdf_string(hl=0.18, hb=0.085, side="left"))
    bad = xacro("side:=lft")
    assert bad.returncode != 0
    assert "side:=lft is invalid: allowed right, left" in bad.stderr
    assert bad.stdout.strip() == ""


@pytest.mark.parametrize("side", ["right", "left"])
def test_robot_name_follows_the_side(side):
    assert ET.fromstring(fivehand.urdf_string(side=side)).get("name") == f"fivehand_{side}"
