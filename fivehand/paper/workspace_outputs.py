"""The results folder of ``fivehand workspace``: the paper's Figs. 2 and 3 with their numbers.

:func:`write_workspace_outputs` writes, from a :class:`~fivehand.kinematics.workspace.Workspace`:

* ``fig2_workspace.png`` - the fingertip clouds and the neutral hand;
* ``fig3_hull.png`` - the whole-hand hull on the palm plane, tip-span circle;
* ``clouds.npz`` - one (N, 3) array [m] per finger, wrist frame, compressed (with
  ``cloud_points`` a seeded random subset of at most that many points per finger, in
  sample order; the volumes and distances are always those of the full clouds);
* ``summary.json`` - hull volumes [cm^3], thumb-finger tip distances and the
  tip span [m], the envelope ball, sample counts, the points written per finger
  and seconds taken.
"""

from __future__ import annotations

import io
import json
import time
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from .._util.atomic import write_bytes_atomic, write_text_atomic
from ..hand.hand import Hand
from ..kinematics.workspace import Workspace
from .workspace_figures import figure_hull, figure_workspace


def subsample(cloud: np.ndarray, n: int | None, seed: int = 0) -> np.ndarray:
    """At most ``n`` rows of a point cloud, a seeded uniform subset in their original order.

    Args:
        cloud: The points, shape (N, 3).
        n: Rows to keep at most; ``None`` keeps all.
        seed: Seed of ``numpy.random.default_rng``; the subset is drawn without replacement.

    Returns:
        ``cloud`` itself when it has at most ``n`` rows, else the (n, 3) subset.
    """
    if n is None or len(cloud) <= n:
        return cloud
    rows = np.sort(np.random.default_rng(seed).choice(len(cloud), size=n, replace=False))
    return cloud[rows]


def write_workspace_outputs(
    out: Path, workspace: Workspace, hand: Hand, cloud_points: int | None = None, started: float | None = None
) -> dict[str, Any]:
    """Write the figures, ``clouds.npz`` and ``summary.json`` of a workspace into a folder (see the module doc).

    Args:
        out: The folder, existing; files in it are replaced atomically.
        workspace: The sampled workspace of ``hand``.
        hand: The hand it was sampled from.
        cloud_points: At most this many points per finger in ``clouds.npz``, a subset seeded by the
            workspace's sampling seed; ``None`` writes every point.
        started: ``time.perf_counter()`` when the run began, which the summary's ``seconds``
            count from; ``None`` counts from this call.

    Returns:
        The summary written to ``summary.json``.
    """
    t0 = time.perf_counter() if started is None else started
    params = hand.params
    write_bytes_atomic(out / "fig2_workspace.png", _png(figure_workspace(workspace, hand)))
    write_bytes_atomic(out / "fig3_hull.png", _png(figure_hull(workspace, hand)))
    buf = io.BytesIO()
    kept = {f: subsample(c, cloud_points, workspace.sampling.seed) for f, c in workspace.clouds.items()}
    np.savez_compressed(buf, **kept)  # type: ignore[arg-type]  # numpy's stubs type **kwds as allow_pickle
    write_bytes_atomic(out / "clouds.npz", buf.getvalue())
    summary = {
        "hand": {"hl": params.hl, "hb": params.hb, "side": params.side, "proportions": params.proportions},
        **workspace.summary(),
        "seconds_sampling_and_hulls": workspace.seconds,
        "cloud_points_written": {f: len(c) for f, c in kept.items()},
    }
    summary["seconds"] = time.perf_counter() - t0
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary


def _png(fig: Figure) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
