"""The notebooks: they run, show their figures, and their stored outputs are not stale.

* Fast checks of the committed files: every code cell was executed (counts 1, 2, 3, ...) from
  the source it holds now (the SHA-256 that ``make notebooks`` records), no errors, every cell
  tagged ``figure`` stores a picture, and each file stays small.
* Slow: each notebook runs from top to bottom in a fresh kernel with matplotlib's inline
  backend; every cell tagged ``figure`` shows an image or a 3-D scene, no untagged cell does,
  the figures are counted, and the fresh outputs have the shape of the stored ones (the same
  kinds of output, cell by cell): a stored notebook missing cells or outputs fails.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
import pytest

NOTEBOOK_DIR = Path(__file__).resolve().parents[1] / "notebooks"
sys.path.insert(0, str(NOTEBOOK_DIR))
import execute as nbx  # noqa: E402  (notebooks/execute.py: what `make notebooks` runs)

NOTEBOOKS = nbx.notebooks()
IDS = [p.name for p in NOTEBOOKS]

#: Figures (matplotlib images and 3-D scenes) each notebook shows.
FIGURES = {
    "01_hand_model.ipynb": 2,
    "02_workspace.ipynb": 3,
    "03_force_closure.ipynb": 2,
    "04_grasp_synthesis.ipynb": 3,
    "05_viewer.ipynb": 4,
    "06_compliance.ipynb": 5,
    "07_design_study.ipynb": 2,
}
#: Largest stored notebook [bytes]: scenes are stored as pictures, not as 1 MB pages.
MAX_BYTES = 600_000

STALE = "stored outputs are stale: run `make notebooks`"


def test_every_notebook_is_listed():
    assert sorted(FIGURES) == IDS


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_stored_outputs_match_the_sources(path):
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    cells = nbx.code_cells(nb)
    assert nb.metadata.get("fivehand", {}).get("code_sha256") == nbx.code_hashes(nb), STALE
    assert [c.execution_count for c in cells] == list(range(1, len(cells) + 1)), STALE
    assert not [o for c in cells for o in c.outputs if o.output_type == "error"]
    figures = nbx.figure_cells(nb)
    assert len(figures) == FIGURES[path.name]
    for i in figures:
        kinds = nbx.output_kinds(cells[i])
        assert "figure" in kinds, f"code cell {i} stores no figure: {STALE}"
        stored = [o for o in cells[i].outputs if nbx.SCENE_KEY in o.get("metadata", {})]
        assert all("image/png" in o.data and "text/html" not in o.data for o in stored), "scenes stored as pages"
    assert path.stat().st_size < MAX_BYTES


def test_the_stale_check_catches_an_edited_cell_and_a_lost_output():
    nb = nbformat.read(NOTEBOOKS[0], as_version=4)
    edited = nbformat.from_dict(nb)
    nbx.code_cells(edited)[0].source += "\n# edited"
    assert edited.metadata["fivehand"]["code_sha256"] != nbx.code_hashes(edited)
    lost = nbformat.from_dict(nb)
    cell = nbx.code_cells(lost)[nbx.figure_cells(lost)[0]]
    cell.outputs = [o for o in cell.outputs if nbx.output_kind(o) != "figure"]
    assert "figure" not in nbx.output_kinds(cell)


def test_output_kinds_merge_streams_and_see_scenes():
    cell = nbformat.v4.new_code_cell("x")
    cell.outputs = [
        nbformat.v4.new_output("stream", name="stdout", text="a"),
        nbformat.v4.new_output("stream", name="stderr", text="warning"),
        nbformat.v4.new_output("stream", name="stdout", text="b"),
        nbformat.v4.new_output(
            "display_data",
            data={"text/html": "<div><iframe srcdoc=''></iframe></div>"},
            metadata={nbx.SCENE_KEY: {"height": 400}},
        ),
        nbformat.v4.new_output(
            "execute_result", data={"text/html": "<table></table>", "text/plain": "t"}, execution_count=1
        ),
    ]
    assert nbx.output_kinds(cell) == ["text", "figure", "html"]


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_notebook_runs_and_shows_its_figures(path, monkeypatch):
    monkeypatch.delenv("MPLBACKEND", raising=False)  # an Agg backend would swallow the figures
    fresh = nbx.execute(path, timeout=600)
    cells = nbx.code_cells(fresh)
    errors = [o for c in cells for o in c.outputs if o.output_type == "error"]
    assert errors == []
    showing = [i for i, c in enumerate(cells) if "figure" in nbx.output_kinds(c)]
    assert showing == nbx.figure_cells(fresh), "cells tagged 'figure' vs cells that show one"
    count = sum(nbx.output_kind(o) == "figure" for c in cells for o in c.outputs)
    assert count == FIGURES[path.name]
    stored = nbx.code_cells(nbformat.read(path, as_version=4))
    assert [nbx.output_kinds(c) for c in cells] == [nbx.output_kinds(c) for c in stored], STALE


def test_a_scene_displays_as_an_interactive_page_marked_for_the_store(right_hand):
    from fivehand.viewer import Scene
    from fivehand.viewer.scene import SceneView

    assert SceneView.METADATA_KEY == nbx.SCENE_KEY
    scene = Scene()
    scene.show_hand(right_hand)
    data, metadata = scene.display(height=321)._repr_mimebundle_()
    assert data["text/html"].startswith("<div><iframe srcdoc=") and metadata == {nbx.SCENE_KEY: {"height": 321}}
    page = nbx.html.unescape(nbx.SRCDOC.search(data["text/html"]).group(1))
    assert page == scene.static_html()  # what the store draws is the scene itself
