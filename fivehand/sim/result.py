"""The outcome of a hold test: per pulling direction, then the grasp's counts.

:class:`DirectionHold` is one run (one pulling direction), :class:`HoldResult`
the whole test. Both check themselves on construction: a run is ``held``
exactly when its largest displacement and turn stayed under the protocol's
thresholds, and the result's counts are those of its runs. The grasp-document
metrics they give (:meth:`HoldResult.metrics`) are ``sim_hold_gravity``
(boolean: held along the job's own gravity) and ``sim_hold_6`` (integer: the
axis directions held, out of 6).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._util.errors import InvalidParameter

#: The six pulling directions, in the order they are run (wrist frame).
AXIS_LABELS: tuple[str, ...] = ("+x", "-x", "+y", "-y", "+z", "-z")
AXES: dict[str, tuple[float, float, float]] = {
    "+x": (1.0, 0.0, 0.0),
    "-x": (-1.0, 0.0, 0.0),
    "+y": (0.0, 1.0, 0.0),
    "-y": (0.0, -1.0, 0.0),
    "+z": (0.0, 0.0, 1.0),
    "-z": (0.0, 0.0, -1.0),
}


@dataclass(frozen=True)
class Thresholds:
    """When a run holds: the object moved less than ``translation`` [m] and turned less than ``rotation`` [rad].

    Both measured from its pose in the grasp document, relative to the hand, at every check.
    """

    translation: float = 0.02
    rotation: float = math.radians(15.0)

    def __post_init__(self) -> None:
        for name in ("translation", "rotation"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InvalidParameter(f"thresholds.{name}", v, "a number > 0")

    def holds(self, translation: float, rotation: float) -> bool:
        """True when a run that moved ``translation`` [m] and turned ``rotation`` [rad] holds."""
        return translation < self.translation and rotation < self.rotation


@dataclass(frozen=True)
class DirectionHold:
    """One pulling run.

    Attributes:
        label: ``"+x"`` ... ``"-z"``, or ``"gravity"`` for the job's own gravity when it is not
            along an axis.
        direction: Unit pulling direction (3,), wrist frame.
        force: Magnitude of the pull [N].
        held: The object stayed within the thresholds at every check.
        translation: Largest COM displacement [m] over the checks (from the document's pose).
        rotation: Largest turn [rad] over the checks.
        settle_translation: COM displacement [m] after the squeeze, before the pull.
        settle_rotation: Turn [rad] after the squeeze, before the pull.
        seconds: Simulated pulling time [s] before the run ended: the full pull, or less when it failed
            or the object came to rest (:class:`~.protocol.HoldProtocol`).
        thresholds: The criterion.
    """

    label: str
    direction: tuple[float, float, float]
    force: float
    held: bool
    translation: float
    rotation: float
    settle_translation: float
    settle_rotation: float
    seconds: float
    thresholds: Thresholds = field(default_factory=Thresholds)

    def __post_init__(self) -> None:
        d = np.asarray(self.direction, dtype=float)
        if d.shape != (3,) or abs(np.linalg.norm(d) - 1.0) > 1e-9:
            raise InvalidParameter("direction", self.direction, "a unit 3-vector")
        if self.label in AXES and not np.allclose(d, AXES[self.label]):
            raise InvalidParameter("direction", self.direction, f"{AXES[self.label]} for {self.label}")
        for name in ("force", "translation", "rotation", "settle_translation", "settle_rotation", "seconds"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise InvalidParameter(name, v, "a finite number >= 0")
        if self.held != self.thresholds.holds(self.translation, self.rotation):
            raise InvalidParameter(
                "held",
                self.held,
                f"{not self.held} for a run that moved {self.translation:.4g} m "
                f"and turned {math.degrees(self.rotation):.4g} deg",
            )

    def to_dict(self) -> dict[str, Any]:
        """The run as a JSON-ready dict (rotations in degrees)."""
        return {
            "label": self.label,
            "direction": list(self.direction),
            "force": self.force,
            "held": self.held,
            "translation": self.translation,
            "rotation_deg": math.degrees(self.rotation),
            "settle_translation": self.settle_translation,
            "settle_rotation_deg": math.degrees(self.settle_rotation),
            "seconds": self.seconds,
        }


@dataclass(frozen=True, eq=False)
class Trajectory:
    """The recorded motion of a hold test, for a replay.

    Attributes:
        labels: The run each frame belongs to (``"+x"`` ...), (k,).
        times: Time since the run's reset [s], (k,).
        hand_q: The hand's joint angles (k, 25) [rad], Pinocchio's q order.
        object_pose: The object frame in the wrist frame (k, 4, 4).
    """

    labels: tuple[str, ...]
    times: np.ndarray
    hand_q: np.ndarray
    object_pose: np.ndarray

    @classmethod
    def empty(cls) -> _TrajectoryRecorder:
        """A recorder to fill with ``add`` and turn into a Trajectory with ``frozen()``."""
        return _TrajectoryRecorder()

    def __len__(self) -> int:
        return len(self.labels)


class _TrajectoryRecorder:
    def __init__(self) -> None:
        self.labels: list[str] = []
        self.times: list[float] = []
        self.q: list[np.ndarray] = []
        self.T: list[np.ndarray] = []

    def add(self, label: str, t: float, q: np.ndarray, T: np.ndarray) -> None:
        self.labels.append(label)
        self.times.append(float(t))
        self.q.append(np.asarray(q, dtype=float).copy())
        self.T.append(np.asarray(T, dtype=float).copy())

    def frozen(self) -> Trajectory:
        return Trajectory(
            tuple(self.labels),
            np.array(self.times),
            np.array(self.q).reshape(-1, 25),
            np.array(self.T).reshape(-1, 4, 4),
        )


@dataclass(frozen=True)
class HoldResult:
    """A whole hold test.

    Attributes:
        axes: The six axis runs, in :data:`AXIS_LABELS` order.
        gravity: The run along the job's own gravity: one of ``axes`` when gravity is along an
            axis, else its own run; None when the grasp has no (non-zero) gravity.
        protocol: The protocol's parameters (:meth:`fivehand.sim.HoldProtocol.as_dict`).
        physics: The physics settings (:meth:`fivehand.sim.PhysicsSettings.as_dict`).
        wall_seconds: Wall time of the test [s].
        trajectory: The recorded motion (``hold_test(..., record_fps=...)``), else None.
    """

    axes: tuple[DirectionHold, ...]
    gravity: DirectionHold | None
    protocol: dict = field(default_factory=dict)
    physics: dict = field(default_factory=dict)
    wall_seconds: float = 0.0
    trajectory: Trajectory | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if tuple(r.label for r in self.axes) != AXIS_LABELS:
            raise InvalidParameter("axes", [r.label for r in self.axes], f"the runs {', '.join(AXIS_LABELS)} in order")
        if self.gravity is not None and self.gravity.label not in (*AXIS_LABELS, "gravity"):
            raise InvalidParameter("gravity.label", self.gravity.label, "an axis label or 'gravity'")
        if (
            self.gravity is not None
            and self.gravity.label in AXIS_LABELS
            and self.gravity is not self.axes[AXIS_LABELS.index(self.gravity.label)]
        ):
            raise InvalidParameter("gravity", self.gravity.label, "the axis run itself when gravity is along an axis")

    @property
    def hold_count(self) -> int:
        """Axis directions held, out of 6."""
        return sum(r.held for r in self.axes)

    @property
    def held_gravity(self) -> bool | None:
        """Held along the job's gravity (None without gravity)."""
        return None if self.gravity is None else self.gravity.held

    @property
    def held_all(self) -> bool:
        """Held in all six axis directions."""
        return self.hold_count == len(AXIS_LABELS)

    def metrics(self) -> dict[str, bool | int]:
        """The grasp-document metrics ``sim_hold_gravity`` (omitted without gravity) and ``sim_hold_6``."""
        out: dict[str, bool | int] = {}
        if self.gravity is not None:
            out["sim_hold_gravity"] = bool(self.gravity.held)
        out["sim_hold_6"] = int(self.hold_count)
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-able: the counts, every run, the protocol and the physics."""
        return {
            "hold_count": self.hold_count,
            "held_gravity": self.held_gravity,
            "axes": [r.to_dict() for r in self.axes],
            "gravity": None if self.gravity is None else self.gravity.to_dict(),
            "protocol": dict(self.protocol),
            "physics": dict(self.physics),
            "wall_seconds": self.wall_seconds,
        }
