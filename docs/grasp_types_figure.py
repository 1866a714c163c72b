"""Draw docs/grasp-types.png: one synthesised grasp of every grasp type fivehand makes, on the default hand.

Each type is synthesised (seed 0, mu 0.8) on the first object of OBJECTS it applies to, drawn with
the meshcat viewer (hand, object, contacts) and rendered by headless Chromium; the tiles are laid
out in Feix order with matplotlib. A type with no grasp gets an empty tile saying so.

Run: .venv/bin/python docs/grasp_types_figure.py   (needs Debian's chromium; about a minute)
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

from fivehand import HandParameters, load_hand  # noqa: E402
from fivehand.grasp_types import grasp_types, shape_class  # noqa: E402
from fivehand.synthesis import SynthesisJob, synthesize  # noqa: E402
from fivehand.synthesis.candidates import own_extents  # noqa: E402
from fivehand.synthesis.object_model import object_model  # noqa: E402
from fivehand.viewer import Scene  # noqa: E402
from fivehand.viewer.browser import screenshot  # noqa: E402

OUT = Path(__file__).resolve().parent / "grasp-types.png"
#: CSS that hides meshcat's control panel (dat.GUI) in the pictures.
HIDE_CONTROLS = ".dg.ac, .dg.main { display: none !important; }"
OBJECTS = [  # bench/jobs/types.yaml's primitives
    {"type": "cylinder", "radius": 0.03, "height": 0.14, "mass": 0.2},
    {"type": "cylinder", "radius": 0.01, "height": 0.12, "mass": 0.05},
    {"type": "sphere", "radius": 0.03, "mass": 0.1},
    {"type": "cylinder", "radius": 0.035, "height": 0.015, "mass": 0.05},
    {"type": "box", "size": [0.05, 0.05, 0.05], "mass": 0.12},
    {"type": "cylinder", "radius": 0.005, "height": 0.14, "mass": 0.02},
]


def main() -> None:
    params = HandParameters()
    hand = load_hand(params)
    types = list(grasp_types().values())
    cols = 5
    rows = -(-len(types) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.7 * rows), layout="constrained")
    tmp = Path(tempfile.mkdtemp(prefix="fivehand-types-"))
    for ax, t in zip(axes.ravel(), types, strict=False):
        ax.axis("off")
        grasp = None
        for spec in OBJECTS:
            shape, width = shape_class(own_extents(object_model(spec)))
            if not t.applies_to(shape, width, params.hl):
                continue
            found = synthesize(SynthesisJob(params, spec, 0.8, count=1, grasp_type=t.name, max_attempts=150)).grasps
            if found:
                grasp = found[0]
                break
        title = f"{t.feix} {t.title}"
        if grasp is None:
            ax.text(0.5, 0.5, "not achieved", ha="center", va="center", color="0.4")
            ax.set_title(title, fontsize=10)
            continue
        scene = Scene(camera="iso")
        scene.show_hand(hand, grasp.q)
        scene.show_grasp(grasp, forces=False, cones=False)
        page = tmp / f"{t.name}.html"
        html = scene.static_html().replace("</head>", f"<style>{HIDE_CONTROLS}</style></head>", 1)
        page.write_text(html, encoding="utf-8")
        png = screenshot(page, tmp / f"{t.name}.png", size=(480, 400), budget_ms=4000)
        ax.imshow(mpimg.imread(png))
        ax.set_title(title, fontsize=10)
    for ax in axes.ravel()[len(types) :]:
        ax.axis("off")
    fig.suptitle("fivehand grasp types (Feix taxonomy), default hand HL 0.19 m, HB 0.09 m", fontsize=12)
    fig.savefig(OUT, dpi=80)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
