"""The two thumb-finger measures of hand size, each with its own name and definition
(docs/hand-model.md, "Measures of hand size"):

* the **tip span** of the workspace: the largest thumb-to-fingertip distance between tip points;
* the **pad gap** of the synthesis: the largest gap between pad surfaces over its clouds.

Both are checked by brute force over every pair of samples (no hulls), the pad radii are read
from the URDF text, and the names are the ones the outputs use.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from fivehand.kinematics import WorkspaceSampling, compute_workspace
from fivehand.synthesis.hand_model import synthesis_hand

OPPOSED = ("index", "middle", "ring", "little")


def farthest(a: np.ndarray, b: np.ndarray, chunk: int = 500) -> float:
    """max ||a_i - b_j|| over every pair, (N, 3) and (M, 3) [m], in chunks."""
    return max(float(np.sqrt(((a[i : i + chunk, None] - b[None]) ** 2).sum(-1)).max()) for i in range(0, len(a), chunk))


def pad_radii(urdf: str) -> dict[str, float]:
    links = {link.get("name"): link for link in ET.fromstring(urdf).iter("link")}
    return {f: float(links[f"{f}_tip"].find("collision/geometry/sphere").get("radius")) for f in ("thumb", *OPPOSED)}


def test_pad_gap_is_the_largest_gap_between_pad_surfaces(right_hand):
    sh = synthesis_hand(right_hand.params)
    radii = pad_radii(right_hand.urdf)
    thumb = sh.clouds["thumb"].tips
    gaps = {f: farthest(thumb, sh.clouds[f].tips) - radii["thumb"] - radii[f] for f in OPPOSED}
    assert sh.pad_gap == pytest.approx(max(gaps.values()), rel=1e-12)
    assert 0.20 < sh.pad_gap < 0.23  # 21.7 cm for the default hand (docs/hand-model.md)


def test_tip_span_is_the_largest_distance_between_tip_points(right_hand, tmp_path, capsys):
    ws = compute_workspace(right_hand, WorkspaceSampling("grid", 3))
    thumb = ws.clouds["thumb"]
    largest = {f: farthest(thumb, ws.clouds[f]) for f in OPPOSED}
    assert ws.tip_span.largest == pytest.approx(max(largest.values()), rel=1e-12)
    assert ws.tip_span.finger == max(largest, key=largest.get)
    summary = json.loads(json.dumps(ws.summary()))
    assert summary["tip_span_m"] == pytest.approx(max(largest.values()), rel=1e-12)
    assert {f: d["largest"] for f, d in summary["tip_distances_m"].items()} == pytest.approx(largest, rel=1e-12)


def test_the_two_measures_differ_and_outputs_name_them(right_hand, tmp_path, capsys):
    from fivehand.cli import main
    from fivehand.synthesis import SynthesisJob, synthesize

    ws = compute_workspace(right_hand, WorkspaceSampling("grid", 8))
    sh = synthesis_hand(right_hand.params)
    assert ws.tip_span.largest == pytest.approx(0.258, abs=5e-4)  # docs/hand-model.md
    assert sh.pad_gap == pytest.approx(0.217, abs=5e-4)
    res = synthesize(
        SynthesisJob(right_hand.params, {"type": "box", "size": [0.3, 0.3, 0.3], "mass": 0.5}, mu=0.5, n_grasps=1)
    )
    assert res.grasps == () and "pad gap" in res.reason and "21.7 cm" in res.reason
    assert "aperture" not in res.reason
    assert main(["workspace", "--grid", "2", "--out", str(tmp_path)]) == 0
    assert "tip span" in capsys.readouterr().err  # the 'wrote DIR/: ...' line
    assert "aperture" not in (tmp_path / "summary.json").read_text()
