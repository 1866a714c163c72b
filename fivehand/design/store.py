"""The results folder of a design sweep.

Layout of ``DIR``::

    manifest.json          format "fivehand-design/1", the sweep file, its digest, the hands
    hands/<hand_id>.json   KinematicMetrics.to_dict() of each finished hand
    synthesis/             a `fivehand synthesize` results folder (fivehand.synthesis.batch.store) holding every
                           (hand, object, mu, seed) run: jobs/, grasps/ (grasp documents), results.csv, jobs.csv
    seeds.csv              one row per hand x object x mu x seed: the run's grasp metrics
    design.csv             one row per hand x object x mu: the hand's kinematic metrics and each grasp
                           metric's mean, std, min, max and n over the seeds
    summary.json           per hand and overall: best designs, Pareto front, the sweep's settings
    figures/               heat maps over HL x HB/HL per metric, the Pareto front

Every file is written atomically. A hand's kinematics count as finished once
its file loads, a run once its synthesis job file loads
(:class:`~fivehand.synthesis.batch.store.ResultStore`): a kill at any moment keeps every
finished one, and ``--resume`` runs only the rest. The tables are rebuilt from
those files. A folder belongs to one sweep: it is refused without ``resume``
when it holds results, and with ``resume`` when they are another sweep's
(different hands, jobs, workspace grid or per-grasp metrics).
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict
from pathlib import Path

from .._util.atomic import OutputError, write_text_atomic
from ..document.read import DocumentError, read_value
from .kinematic_metrics import KinematicMetrics
from .sweep import DesignHand, Sweep

FORMAT = "fivehand-design/1"
MANIFEST = "manifest.json"


class DesignStore:
    """The folder ``root`` of the sweep ``sweep`` (module doc). Build with :meth:`open`, then :meth:`prepare`."""

    def __init__(self, root: Path, sweep: Sweep) -> None:
        self.root = Path(root)
        self.sweep = sweep
        self.hands: dict[str, KinematicMetrics] = {}

    @property
    def synthesis_dir(self) -> Path:
        """The folder of the synthesis runs, ``root/synthesis``."""
        return self.root / "synthesis"

    @classmethod
    def open(cls, root: str | os.PathLike, sweep: Sweep, resume: bool = False) -> DesignStore:
        """Check that ``root`` may take this sweep; writes nothing.

        Raises:
            OutputError: ``root`` is a file or a folder of something else; it holds a
                sweep's results but ``resume`` is False; or another sweep's.
        """
        store = cls(Path(root).expanduser(), sweep)
        root = store.root
        if root.exists() and not root.is_dir():
            raise OutputError(f"--out {str(root)!r} exists and is not a directory")
        manifest = root / MANIFEST
        if not manifest.exists():
            if root.is_dir() and any(root.iterdir()):
                raise OutputError(
                    f"--out {str(root)!r} is not empty and holds no design study ({MANIFEST}): choose another --out"
                )
            return store
        try:
            data = read_value(manifest)
            fmt, digest = data["format"], data["digest"]
        except (DocumentError, KeyError, TypeError):
            raise OutputError(f"{str(manifest)!r} is not a fivehand design manifest: choose another --out") from None
        if fmt != FORMAT:
            raise OutputError(f"{str(manifest)!r} has format {fmt!r}, not {FORMAT!r}: choose another --out")
        if not resume:
            raise OutputError(
                f"--out {str(root)!r} already holds a design study: pass --resume to finish it, or choose another --out"
            )
        if digest != sweep.digest():
            raise OutputError(
                f"--out {str(root)!r} holds the results of another sweep (other hands, jobs, grid or "
                f"per-grasp metrics than {sweep.path.name}): choose another --out, or resume with the "
                "sweep file that made it"
            )
        return store

    def prepare(self) -> set[str]:
        """Create the folders and the manifest, load the finished hands; returns their ids."""
        for sub in (self.root, self.root / "hands", self.root / "figures"):
            try:
                sub.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise OutputError(f"cannot create {str(sub)!r}: {exc.strerror}") from None
            for tmp in sub.glob(".*.tmp"):  # left by a kill during an atomic write
                tmp.unlink(missing_ok=True)
        manifest = {
            "format": FORMAT,
            "sweep_file": str(self.sweep.path),
            "digest": self.sweep.digest(),
            "hands": [
                {"hand_id": h.hand_id, "label": h.label, "source": h.source, "hand": asdict(h.params)}
                for h in self.sweep.hands
            ],
        }
        write_text_atomic(self.root / MANIFEST, json.dumps(manifest, indent=2) + "\n")
        for hand in self.sweep.hands:
            metrics = self.load(hand)
            if metrics is not None:
                self.hands[hand.hand_id] = metrics
        return set(self.hands)

    def hand_path(self, hand: DesignHand) -> Path:
        """The file of ``hand``'s kinematics, ``root/hands/<hand_id>.json``."""
        return self.root / "hands" / f"{hand.hand_id}.json"

    def load(self, hand: DesignHand) -> KinematicMetrics | None:
        """The finished kinematics of ``hand``, or None when missing, unreadable or of another grid."""
        try:
            metrics = KinematicMetrics.from_dict(read_value(self.hand_path(hand)))
        except (DocumentError, ValueError, KeyError, TypeError):
            return None
        ok = metrics.hand == hand.params and metrics.grid == self.sweep.grid
        return metrics if ok else None

    def add(self, hand: DesignHand, metrics: KinematicMetrics) -> None:
        """Record a finished hand's kinematics."""
        write_text_atomic(self.hand_path(hand), json.dumps(metrics.to_dict(), indent=2) + "\n")
        self.hands[hand.hand_id] = metrics
