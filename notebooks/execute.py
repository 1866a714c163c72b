"""Execute the notebooks and store their outputs in them: ``make notebooks``.

    python notebooks/execute.py [NOTEBOOK.ipynb ...]    (default: every notebook here)

Each notebook runs top to bottom in a fresh ``python3`` kernel, in this folder, with
matplotlib's inline backend, so the stored file shows every figure on a code-hosting page.
Then, before it is written back (atomically):

* every 3-D scene (the output of :meth:`fivehand.viewer.Scene.display`, marked
  ``fivehand_scene`` in its metadata) becomes a PNG picture of itself, drawn by headless
  Chromium (:mod:`fivehand.viewer.browser`; Debian's ``chromium`` package) and reduced to a
  palette. The interactive page is about 1 MB per view, the picture a few tens of kB; running
  the notebook in Jupyter brings the interactive view back;
* every other picture (matplotlib's) is reduced to a palette of :data:`IMAGE_COLOURS` colours
  when that makes it smaller, which keeps the stored notebooks light;
* the notebook's metadata records the SHA-256 of each code cell's source
  (``metadata.fivehand.code_sha256``): ``tests/test_notebooks.py`` compares it with the
  sources, so a cell edited without regenerating its outputs fails the tests;
* no timings are recorded and execution counts run 1, 2, 3, ...

The notebooks seed every random choice and print no clock times, so a second run gives the same
outputs (the pictures also depend on the Chromium version).

The helpers here (:func:`output_kinds`, :func:`code_hashes`, :func:`figure_cells`) are also
what the tests use to compare a fresh run with the stored one.
"""

from __future__ import annotations

import base64
import hashlib
import html
import io
import os
import re
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nbformat

HERE = Path(__file__).resolve().parent
#: Metadata key of a scene output (fivehand.viewer.scene.SceneView.METADATA_KEY).
SCENE_KEY = "fivehand_scene"
#: Cell tag of a cell that must show a figure (an image, or a 3-D scene).
FIGURE_TAG = "figure"
#: Width [px] of the scene pictures.
SCENE_WIDTH = 800
#: Colours kept in a scene picture (a palette PNG is a fraction of the full-colour one).
SCENE_COLOURS = 128
#: Colours kept in the other pictures.
IMAGE_COLOURS = 256
#: Largest change [levels of 255] a palette may make to all but 0.1 % of a picture's pixels.
MAX_ERROR = 24
TIMEOUT = 900
INLINE = "module://matplotlib_inline.backend_inline"
SRCDOC = re.compile(r'srcdoc="([^"]*)"', re.S)


def notebooks() -> list[Path]:
    return sorted(HERE.glob("*.ipynb"))


def execute(path: Path, timeout: int = TIMEOUT) -> nbformat.NotebookNode:
    """Run the notebook at ``path`` in a fresh kernel; returns it with its outputs.

    Raises:
        nbclient.exceptions.CellExecutionError: a cell failed (the message names it).
    """
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    env = {**os.environ, "MPLBACKEND": INLINE, "PYTHONHASHSEED": "0"}
    client = NotebookClient(nb, timeout=timeout, kernel_name="python3", record_timing=False,
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute(env=env)
    return nb


def code_cells(nb) -> list:
    return [c for c in nb.cells if c.cell_type == "code"]


def code_hashes(nb) -> list[str]:
    """SHA-256 (hex) of each code cell's source, in order."""
    return [hashlib.sha256(c.source.encode("utf-8")).hexdigest() for c in code_cells(nb)]


def figure_cells(nb) -> list[int]:
    """Indices (among the code cells) of the cells tagged ``figure``."""
    return [i for i, c in enumerate(code_cells(nb)) if FIGURE_TAG in c.get("metadata", {}).get("tags", [])]


def output_kind(output) -> str | None:
    """``figure`` (an image or a 3-D scene), ``html`` (e.g. a table), ``text``, ``error``, or None (stderr)."""
    kind = output.get("output_type")
    if kind == "error":
        return "error"
    if kind == "stream":
        return "text" if output.get("name") == "stdout" else None
    data = output.get("data", {})
    if SCENE_KEY in output.get("metadata", {}) or any(k.startswith("image/") for k in data):
        return "figure"
    return "html" if "text/html" in data else "text"


def output_kinds(cell) -> list[str]:
    """The kinds of a code cell's outputs in order, repeats of one kind merged (streams split freely)."""
    kinds: list[str] = []
    for output in cell.get("outputs", []):
        k = output_kind(output)
        if k is not None and (not kinds or kinds[-1] != k):
            kinds.append(k)
    return kinds


def _scene_outputs(nb) -> list:
    return [o for c in code_cells(nb) for o in c.get("outputs", [])
            if SCENE_KEY in o.get("metadata", {}) and "text/html" in o.get("data", {})]


def freeze_scenes(nb, width: int = SCENE_WIDTH) -> int:
    """Replace each 3-D scene output by a palette PNG of it (see module doc); returns how many."""
    from fivehand.viewer.browser import screenshot

    outputs = _scene_outputs(nb)
    with tempfile.TemporaryDirectory(prefix="fivehand-notebook-") as tmp:
        def picture(k: int) -> bytes:
            out = outputs[k]
            page = Path(tmp) / f"scene{k}.html"
            srcdoc = SRCDOC.search(out.data["text/html"])
            if srcdoc is None:
                raise ValueError("a fivehand_scene output without an <iframe srcdoc>")
            page.write_text(html.unescape(srcdoc.group(1)), encoding="utf-8")
            height = int(out.metadata[SCENE_KEY].get("height", 480))
            png = screenshot(page, Path(tmp) / f"scene{k}.png", size=(width, height))
            data = png.read_bytes()
            return _palette_png(data, SCENE_COLOURS) or data

        with ThreadPoolExecutor(2) as pool:
            pictures = list(pool.map(picture, range(len(outputs))))
    for out, png in zip(outputs, pictures):
        out.data = nbformat.from_dict({
            "image/png": base64.b64encode(png).decode("ascii"),
            "text/plain": "<fivehand 3-D scene: a picture; run the notebook for the interactive view>",
        })
        out.metadata[SCENE_KEY]["picture"] = True
    return len(outputs)


def _palette_png(png: bytes, colours: int) -> bytes | None:
    """``png`` reduced to an octree palette of ``colours`` (near-white snapped to white), or None
    when that changes more than one pixel in a thousand by more than :data:`MAX_ERROR` levels."""
    import numpy as np
    from PIL import Image

    rgb = Image.open(io.BytesIO(png)).convert("RGB")
    img = rgb.quantize(colours, method=Image.Quantize.FASTOCTREE)
    palette = np.array(img.getpalette()[: 3 * colours]).reshape(-1, 3)
    palette[(palette >= 247).all(axis=1)] = 255  # octree averages the white background to off-white
    img.putpalette(palette.flatten().tolist())
    error = np.abs(np.asarray(rgb, dtype=int) - np.asarray(img.convert("RGB"), dtype=int)).max(axis=2)
    if np.percentile(error, 99.9) > MAX_ERROR:
        return None
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def shrink_images(nb, colours: int = IMAGE_COLOURS) -> int:
    """Reduce every stored PNG but the scenes' to a palette where that is smaller; returns bytes saved."""
    saved = 0
    for out in (o for c in code_cells(nb) for o in c.get("outputs", [])):
        if SCENE_KEY in out.get("metadata", {}) or "image/png" not in out.get("data", {}):
            continue
        png = base64.b64decode(out.data["image/png"])
        small = _palette_png(png, colours)
        if small is not None and len(small) < len(png):
            out.data["image/png"] = base64.b64encode(small).decode("ascii")
            saved += len(png) - len(small)
    return saved


def stamp(nb) -> None:
    """Record the code cells' hashes in the notebook's metadata."""
    nb.metadata["fivehand"] = {"code_sha256": code_hashes(nb), "outputs_made_by": "make notebooks"}


def build(path: Path) -> nbformat.NotebookNode:
    """Execute ``path``, turn its scenes into pictures, stamp it and write it back atomically."""
    from fivehand._util.atomic import write_text_atomic

    nb = execute(path)
    errors = [o for c in code_cells(nb) for o in c.get("outputs", []) if o.get("output_type") == "error"]
    if errors:
        raise RuntimeError(f"{path.name}: {errors[0].get('ename')}: {errors[0].get('evalue')}")
    missing = [i for i in figure_cells(nb) if "figure" not in output_kinds(code_cells(nb)[i])]
    if missing:
        raise RuntimeError(f"{path.name}: code cells {missing} are tagged 'figure' but showed none")
    freeze_scenes(nb)
    shrink_images(nb)
    stamp(nb)
    write_text_atomic(path, nbformat.writes(nb) + "\n")
    return nb


def main(argv: list[str] | None = None) -> int:
    from fivehand.viewer.browser import chromium_path

    paths = [Path(p).resolve() for p in (argv if argv else notebooks())]
    if chromium_path() is None:
        print("notebooks/execute.py: needs Debian's chromium to draw the 3-D views "
              "(apt-get install chromium)", file=sys.stderr)
        return 2
    for path in paths:
        nb = build(path)
        figures = sum(output_kind(o) == "figure" for c in code_cells(nb) for o in c.outputs)
        print(f"{path.name}: {len(code_cells(nb))} code cells, {figures} figures, "
              f"{path.stat().st_size / 1e3:.0f} kB")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
