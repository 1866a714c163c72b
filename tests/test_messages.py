"""Error messages give lengths with their range in metres, suggest metres for a length given in
millimetres, and never cut fivehand's advice (only echoed input is abbreviated)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile_check import assert_refusal, run_cli

import fivehand
from fivehand._util.errors import InvalidParameter, one_line
from fivehand.synthesis.batch.jobfile import JobFileError, expand_jobs

ROOT = Path(__file__).resolve().parents[1]
BALL = {"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1}


def _job_error(**fields) -> str:
    with pytest.raises(JobFileError) as info:
        expand_jobs({"objects": [BALL], "mu": 0.5, **fields}, "jobs.yaml")
    return str(info.value)


def test_a_hand_length_in_millimetres_gets_the_range_in_metres_and_a_hint():
    # The parameter table (docs/parameters.md): hl in [0.05, 0.50] m, hb in [0.02, 0.25] m.
    text = _job_error(hands=[{"hl": 190, "hb": 0.09}])
    assert "hands[0].hl=190 is invalid: allowed [0.05, 0.5] m (did you mean 0.19 m?" in text, text
    text = _job_error(hands=[{"hl": 0.19, "hb": 90}])
    assert "hands[0].hb=90 is invalid: allowed [0.02, 0.25] m (did you mean 0.09 m?" in text, text


def test_an_object_size_in_millimetres_gets_the_hint():
    text = _job_error(objects=[{"name": "b", "type": "box", "size": [50, 40, 30], "mass": 0.1}])
    assert "size[0]=50 is invalid: allowed [0.0001, 10] m (did you mean 0.05 m?" in text, text
    text = _job_error(objects=[{"name": "b", "type": "sphere", "radius": 30, "mass": 0.1}])
    assert "radius=30 is invalid: allowed [0.0001, 10] m (did you mean 0.03 m?" in text, text


def test_a_length_wrong_in_any_unit_gets_no_hint():
    text = _job_error(hands=[{"hl": 900, "hb": 0.09}])  # 0.9 m is out of range too
    assert "allowed [0.05, 0.5] m" in text and "did you mean" not in text, text
    text = _job_error(hands=[{"hl": 0.01, "hb": 0.09}])
    assert "allowed [0.05, 0.5] m" in text and "did you mean" not in text, text


def test_python_and_the_command_line_say_the_same():
    with pytest.raises(InvalidParameter) as info:
        fivehand.HandParameters(hl=173)
    assert str(info.value) == "hl=173 is invalid: allowed [0.05, 0.5] m (did you mean 0.173 m? lengths are in metres)"
    rc, out, err, _ = run_cli(["info", "--hl", "190", "--hb", "0.09"])
    line = assert_refusal(rc, out, err, "info")
    assert line.endswith("allowed [0.05, 0.5] m (did you mean 0.19 m? lengths are in metres)"), line


def test_the_advice_of_a_long_message_is_never_cut():
    rc, out, err, _ = run_cli(["stiffness", str(ROOT / "examples" / "grasps" / "box_tripod.json")])
    line = assert_refusal(rc, out, err, "stiffness")
    assert line.endswith("analyse a document that 'fivehand synthesize' wrote, or add hand and q)"), line


def test_the_advice_of_an_error_re_raised_for_a_file_is_never_cut(tmp_path):
    # Grasp.load re-raises a field's error as the file's (DocumentError): its advice still ends the line whole
    old = tmp_path / ("a-long-folder-name-" * 4) / "old.json"
    old.parent.mkdir()
    old.write_text('{"q": [0.1], "contacts_frame": "wrist", "contacts": []}')
    rc, out, err, _ = run_cli(["analyze", str(old)])
    line = assert_refusal(rc, out, err, "analyze")
    assert line.endswith(
        "(this is a grasp file of an older fivehand (results format fivehand-batch/1): re-run "
        "`fivehand synthesize JOBFILE --out NEWDIR` to get grasp documents, or write q by joint "
        "name, the object as in job files and object_pose as {position, quaternion_xyzw})"
    ), line


def test_only_the_echoed_part_is_shortened():
    hint = "do this and then that " * 6
    exc = InvalidParameter("x" * 400, "y" * 1000, "a short value", hint.strip())
    line = one_line(f"fivehand cmd: error: {exc}", exc.hint)
    head, tail = line[: -len(exc.hint) - 3], line[-len(exc.hint) - 3 :]
    assert tail == f" ({hint.strip()})"
    assert len(head) <= 300 and "..." in head
