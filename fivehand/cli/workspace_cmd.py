"""``fivehand workspace``: the paper's Fig. 2 and Fig. 3 with their numbers.

Samples every finger (the paper's grid by default, or seeded uniform
samples), and writes into ``--out DIR``:

* ``fig2_workspace.png`` - the fingertip clouds and the neutral hand;
* ``fig3_hull.png`` - the whole-hand hull on the palm plane, tip-span circle;
* ``clouds.npz`` - one (N, 3) array [m] per finger, wrist frame, compressed (with
  ``--cloud-points N`` a seeded random subset of at most N points per finger, in
  sample order; the volumes and distances are always those of the full clouds);
* ``summary.json`` - hull volumes [cm^3], thumb-finger tip distances and the
  tip span [m], the envelope ball, sample counts, the points written per finger
  and seconds taken.

Definitions of the tip span and the envelope: docs/hand-model.md.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import TYPE_CHECKING

from .._util.errors import InvalidParameter
from .._util.progress import ProgressBar
from .common import OutputError, add_hand_arguments, add_quiet_argument, hand_parameters, wrote

if TYPE_CHECKING:
    from ..kinematics import WorkspaceSampling

DEFAULT_GRID = 8
DEFAULT_SAMPLES_SEED = 0
#: Runs with more configurations than this show a progress bar on stderr.
PROGRESS_THRESHOLD = 200_000


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand workspace`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "workspace",
        help="fingertip workspace, hulls, tip span, envelope (paper Fig. 2, 3)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_hand_arguments(p)
    p.add_argument("--grid", default=None, help=f"intervals per joint range, full grid (default {DEFAULT_GRID})")
    p.add_argument("--samples", default=None, help="uniform random samples per finger instead of the grid")
    p.add_argument("--seed", default=str(DEFAULT_SAMPLES_SEED), help="seed of --samples (default 0)")
    p.add_argument("--out", required=True, help="output directory (created if missing)")
    p.add_argument(
        "--cloud-points",
        default=None,
        metavar="N",
        help="keep at most N points per finger in clouds.npz (a seeded subset; default: all)",
    )
    add_quiet_argument(p, progress=True)
    p.set_defaults(func=run)


def _cloud_points(value: str) -> int:
    from .._util.validation import number_in_range

    n = number_in_range("--cloud-points", value, 1, 10**9)
    if n != int(n):
        raise InvalidParameter("--cloud-points", value, "an integer in [1, 1e9]")
    return int(n)


def sampling_from_args(args: argparse.Namespace) -> WorkspaceSampling:
    """The :class:`WorkspaceSampling` named by ``--grid`` / ``--samples`` / ``--seed``."""
    from ..kinematics import WorkspaceSampling

    if args.grid is not None and args.samples is not None:
        raise InvalidParameter("--grid/--samples", f"{args.grid}/{args.samples}", "only one of the two")
    if args.samples is not None:
        return WorkspaceSampling("uniform", args.samples, args.seed)
    return WorkspaceSampling("grid", DEFAULT_GRID if args.grid is None else args.grid, args.seed)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand workspace`` with the parsed ``args``; returns the exit code."""
    t0 = time.perf_counter()
    params = hand_parameters(args)
    sampling = sampling_from_args(args)
    cloud_points = None if args.cloud_points is None else _cloud_points(args.cloud_points)
    out = _output_dir(args.out)

    from ..hand.hand import load_hand
    from ..kinematics import compute_workspace, hand_chains
    from ..paper.workspace_outputs import write_workspace_outputs

    hand = load_hand(params)
    dofs = [c.dof for c in hand_chains(hand).values()]
    sampling.check_size(dofs)
    bar = None
    if not args.quiet and sum(sampling.count(d) for d in dofs) > PROGRESS_THRESHOLD:
        bar = ProgressBar()
    try:
        ws = compute_workspace(hand, sampling, None if bar is None else bar.update)
    finally:
        if bar is not None:
            bar.close()

    summary = write_workspace_outputs(out, ws, hand, cloud_points, started=t0)
    env = ws.envelope
    wrote(
        args,
        f"{out}/: hand hull {ws.hand_volume_cm3:.0f} cm^3, envelope ball {env.diameter * 100:.1f} cm, "
        f"tip span {summary['tip_span_m'] * 100:.1f} cm ({summary['seconds']:.1f} s)",
    )
    return 0


def _output_dir(path: str) -> Path:
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise OutputError(f"--out {path!r} exists and is not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create --out {path!r}: {exc.strerror}") from None
    return out
