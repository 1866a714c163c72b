"""The exported page in a real browser: headless Chromium draws the hand.

Skipped where Debian's chromium is not installed (``.ci/run`` installs it).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from PIL import Image

from fivehand.hand.poses import pose_q
from fivehand.viewer import Scene
from fivehand.viewer.browser import chromium_path, screenshot

pytestmark = pytest.mark.skipif(chromium_path() is None, reason="needs /usr/bin/chromium")

SIZE = (800, 600)
#: Rows at the top hidden from the count: meshcat's "Open Controls" bar.
GUI_ROWS = 30
#: A pixel is "drawn" when a channel differs from white by more than this.
TOLERANCE = 30
#: The hand covers about 10 to 20 % of the 800x600 view's pixels; demand at least 3 %.
MIN_DRAWN = 0.03 * SIZE[0] * (SIZE[1] - GUI_ROWS)
#: The drawn pixels' bounding box spans at least this share of the frame's width.
MIN_WIDTH_SHARE = 0.30


def _render(hand, pose: str, tmp_path, grasp: bool = False) -> np.ndarray:
    scene = Scene()
    scene.show_hand(hand, pose_q(hand, pose))
    if grasp:  # a box in the palm, seen through its cones
        pose = np.eye(4)
        pose[:3, 3] = [0.1, 0.0, -0.06]
        scene.show_object({"type": "box", "size": [0.06, 0.05, 0.05], "mass": 0.1}, pose)
        points = np.array([[0.1, 0.0, -0.035], [0.13, 0.0, -0.06]])
        normals = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])
        scene.show_friction_cones(points, normals, 0.5)
    page = tmp_path / f"{pose}{'-grasp' if grasp else ''}.html"
    scene.save_html(page)
    png = screenshot(page, page.with_suffix(".png"), size=SIZE)
    return np.asarray(Image.open(png).convert("RGB"), dtype=int)[GUI_ROWS:]


def test_chromium_draws_the_hand_and_the_fist_differs_from_the_open_hand(right_hand, tmp_path):
    with ThreadPoolExecutor(2) as pool:
        open_, fist = pool.map(lambda p: _render(right_hand, p, tmp_path), ["open", "fist"])
    assert open_.shape == fist.shape == (SIZE[1] - GUI_ROWS, SIZE[0], 3)
    for name, img in (("open", open_), ("fist", fist)):
        background = np.abs(img[0, 0] - 255).max()
        assert background <= TOLERANCE, f"{name}: corner is not the white background"
        drawn = int((np.abs(img - 255).max(axis=2) > TOLERANCE).sum())
        assert drawn > MIN_DRAWN, f"{name}: only {drawn} drawn pixels"
        # Skin colour (r > g > b) dominates what is drawn: it is the hand, not an error page.
        pix = img[np.abs(img - 255).max(axis=2) > TOLERANCE]
        assert np.mean((pix[:, 0] > pix[:, 1]) & (pix[:, 1] > pix[:, 2])) > 0.8, name
        _assert_framed(img, name)
    changed = int((np.abs(open_ - fist).max(axis=2) > TOLERANCE).sum())
    assert changed > MIN_DRAWN, f"open and fist differ in only {changed} pixels"


def _assert_framed(img: np.ndarray, name: str) -> None:
    """The drawn pixels' box spans >= 30 % of the width and sits near the frame's centre."""
    cols = np.flatnonzero((np.abs(img - 255).max(axis=2) > TOLERANCE).any(axis=0))
    rows = np.flatnonzero((np.abs(img - 255).max(axis=2) > TOLERANCE).any(axis=1))
    width = (cols[-1] - cols[0] + 1) / img.shape[1]
    assert width >= MIN_WIDTH_SHARE, f"{name}: the drawing spans only {width:.0%} of the width"
    centre = np.array([(cols[0] + cols[-1]) / 2 / img.shape[1], (rows[0] + rows[-1]) / 2 / img.shape[0]])
    assert np.all(np.abs(centre - 0.5) < 0.15), f"{name}: the drawing is off-centre at {centre.round(2)}"


def test_a_grasp_view_frames_hand_and_object(right_hand, tmp_path):
    img = _render(right_hand, "power", tmp_path, grasp=True)
    _assert_framed(img, "power grasp")
    blue = img[..., 2] > img[..., 0] + 20  # the object and cones are drawn blue, the hand skin-coloured
    assert blue.sum() > MIN_DRAWN / 3
