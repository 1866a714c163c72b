"""``fivehand workspace``: writes the figures, clouds and summary; bad arguments exit 2."""

import json

import numpy as np
import pytest
from reference import DOF

from fivehand.cli import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _outputs_ok(out, counts):
    for name in ("fig2_workspace.png", "fig3_hull.png"):
        assert (out / name).read_bytes()[:8] == PNG_MAGIC
    summary = json.loads((out / "summary.json").read_text())
    clouds = np.load(out / "clouds.npz")
    assert summary["sample_counts"] == counts
    assert {f: clouds[f].shape for f in counts} == {f: (n, 3) for f, n in counts.items()}
    for v in summary["finger_hull_volume_cm3"].values():
        assert 0 < v < summary["hand_hull_volume_cm3"]
    for a in summary["tip_distances_m"].values():
        assert 0 <= a["smallest"] < a["largest"]
    assert summary["envelope"]["diameter_m"] > 0 and summary["seconds"] > 0
    return summary, clouds


def test_grid_run_writes_every_output(tmp_path, capsys):
    out = tmp_path / "ws"
    assert main(["workspace", "--grid", "3", "--out", str(out)]) == 0
    summary, clouds = _outputs_ok(out, {f: 4**n for f, n in DOF.items()})
    assert summary["sampling"] == {"scheme": "grid", "n": 3, "seed": 0}
    # Thumb tips lie within reach of the thumb: distance to the TM centre <= chain length.
    assert np.all(np.linalg.norm(clouds["thumb"], axis=1) < 0.19)
    assert "hand hull" in capsys.readouterr().err


def test_uniform_run_is_seeded_and_left_mirrors_right(tmp_path):
    runs = {"a": "left", "b": "left", "r": "right"}
    for name, side in runs.items():
        argv = ["workspace", "--samples", "3000", "--seed", "5", "--side", side, "--out", str(tmp_path / name)]
        assert main(argv) == 0
    _outputs_ok(tmp_path / "a", {f: 3000 for f in DOF})
    a, b, r = (np.load(tmp_path / n / "clouds.npz") for n in runs)
    mirror = np.array([1.0, -1.0, 1.0])
    for f in DOF:
        np.testing.assert_array_equal(a[f], b[f])
        # Same seeded joint angles; the left hand is the right mirrored through x-z.
        np.testing.assert_allclose(a[f], r[f] * mirror, atol=1e-12)


@pytest.mark.slow
def test_default_settings_run(tmp_path, capsys):
    out = tmp_path / "default"
    assert main(["workspace", "--out", str(out), "--quiet"]) == 0
    summary, _ = _outputs_ok(out, {f: 9**n for f, n in DOF.items()})
    assert summary["seconds"] < 60
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--grid", "0"], "grid"),
        (["--grid", "two"], "grid"),
        (["--samples", "5"], "samples"),
        (["--grid", "3", "--samples", "100"], "only one"),
        (["--samples", "100", "--seed", "-3"], "seed"),
        (["--grid", "40"], "at most"),
        (["--hl", "2"], "hl"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(tmp_path, capsys, argv, needle):
    out = tmp_path / "bad"
    assert main(["workspace", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err
    assert not out.exists() or not any(out.glob("*"))


def test_out_that_is_a_file_exits_2(tmp_path, capsys):
    target = tmp_path / "file.txt"
    target.write_text("x")
    assert main(["workspace", "--grid", "2", "--out", str(target)]) == 2
    assert "not a directory" in capsys.readouterr().err
