"""Figure helpers: the neutral-hand skeleton follows Tables 1-2; figures draw headless."""

import numpy as np
import pytest
from reference import TABLES

from fivehand import FINGERS
from fivehand.kinematics import WorkspaceSampling, compute_workspace
from fivehand.paper.workspace_figures import figure_hull, figure_workspace, skeleton


@pytest.mark.parametrize("finger", FINGERS)
def test_skeleton_segments_are_the_table_lengths(right_hand, finger):
    line = skeleton(right_hand)[finger]
    np.testing.assert_array_equal(line[0], 0.0)  # starts at the wrist origin
    seg = np.linalg.norm(np.diff(line[1:], axis=0), axis=1)  # carpal base onwards
    expected = TABLES[finger](right_hand.params.hl, right_hand.params.hb)
    np.testing.assert_allclose(seg, expected, rtol=1e-12)


def test_figures_render(right_hand, tmp_path):
    ws = compute_workspace(right_hand, WorkspaceSampling("grid", 2))
    for name, fig in (("f2.png", figure_workspace(ws, right_hand)), ("f3.png", figure_hull(ws, right_hand))):
        fig.savefig(tmp_path / name)
        assert (tmp_path / name).stat().st_size > 10_000
    ax = figure_hull(ws).axes[0]
    radii = sorted(p.radius for p in ax.patches if hasattr(p, "radius"))
    best = max(a.largest for a in ws.tip_distances.values())
    np.testing.assert_allclose(radii, sorted([best * 50, ws.envelope.diameter * 50]), rtol=1e-12)  # cm
