"""Nothing is clipped: every text the workspace and paper figures draw lies inside the figure.

The check spies on the renderer: it records each text as matplotlib actually draws it
(titles, labels, drawn tick labels, legends, annotations) and measures its bounding box in
pixels against the canvas, so a title running off the right edge (as Fig. 6a's once did)
fails, while tick labels matplotlib leaves undrawn do not count.
"""

from __future__ import annotations

import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from fivehand.kinematics import WorkspaceSampling, compute_workspace
from fivehand.paper import grasp_examples as paper
from fivehand.paper.workspace_figures import figure_hull, figure_workspace

#: Pixels a text may overhang the canvas (anti-aliasing).
SLACK = 0.5


def drawn_texts(fig: Figure) -> list[tuple[str, tuple[float, float, float, float]]]:
    """``(text, (x0, y0, x1, y1) px)`` of every text drawn when ``fig`` is rendered."""
    canvas = FigureCanvasAgg(fig)
    renderer = canvas.get_renderer()
    seen = []
    draw_text = renderer.draw_text

    def spy(gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if mtext is not None and s.strip():
            seen.append(mtext)
        return draw_text(gc, x, y, s, prop, angle, ismath=ismath, mtext=mtext)

    renderer.draw_text = spy
    fig.draw(renderer)
    return [(t.get_text(), tuple(t.get_window_extent(renderer).extents)) for t in seen]


def outside(fig: Figure) -> list[str]:
    w, h = fig.bbox.width, fig.bbox.height
    texts = drawn_texts(fig)
    assert len(texts) >= 5  # titles, labels and ticks were seen
    return [
        f"{s!r} at {tuple(round(v, 1) for v in box)} in {w:.0f}x{h:.0f}"
        for s, box in texts
        if box[0] < -SLACK or box[1] < -SLACK or box[2] > w + SLACK or box[3] > h + SLACK
    ]


def test_the_spy_sees_a_clipped_title():
    fig = Figure(figsize=(3, 2))
    fig.subplots().set_title("a title far too long for a figure only three inches wide, surely")
    assert any("far too long" in s for s in outside(fig))


@pytest.fixture(scope="module")
def workspace(right_hand):
    return compute_workspace(right_hand, WorkspaceSampling("grid", 3))


def test_workspace_figures_draw_every_text_inside(workspace, right_hand):
    for fig in (figure_workspace(workspace, right_hand), figure_hull(workspace, right_hand)):
        assert outside(fig) == []


@pytest.mark.parametrize("make", [paper.figure_6a, paper.figure_6b], ids=["fig6a", "fig6b"])
def test_paper_figures_draw_every_text_inside(make, tmp_path):
    fig = make(tmp_path / "fig.png")  # also the PNG that `fivehand paper` and the report write
    assert (tmp_path / "fig.png").stat().st_size > 10_000
    assert outside(fig) == []
