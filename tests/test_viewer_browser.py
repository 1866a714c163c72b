"""The exported page in a real browser: headless Chromium draws the hand.

Skipped where Debian's chromium is not installed (``.ci/run`` installs it).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from PIL import Image

from fivehand.poses import pose_q
from fivehand.viewer import Scene
from fivehand.viewer.browser import chromium_path, screenshot

pytestmark = pytest.mark.skipif(chromium_path() is None, reason="needs /usr/bin/chromium")

SIZE = (800, 600)
#: Rows at the top hidden from the count: meshcat's "Open Controls" bar.
GUI_ROWS = 30
#: A pixel is "drawn" when a channel differs from white by more than this.
TOLERANCE = 30
#: The hand covers about 3 to 5 % of the 800x600 view; demand at least 1 %.
MIN_DRAWN = 0.01 * SIZE[0] * (SIZE[1] - GUI_ROWS)


def _render(hand, pose: str, tmp_path) -> np.ndarray:
    scene = Scene()
    scene.show_hand(hand, pose_q(hand, pose))
    page = tmp_path / f"{pose}.html"
    scene.save_html(page)
    png = screenshot(page, tmp_path / f"{pose}.png", size=SIZE)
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
    changed = int((np.abs(open_ - fist).max(axis=2) > TOLERANCE).sum())
    assert changed > MIN_DRAWN, f"open and fist differ in only {changed} pixels"
