"""Kinematic design metrics of one hand: reach, opposition, envelope, size, mass.

:func:`kinematic_metrics` measures, for one :class:`~fivehand.HandParameters`:

* the convex-hull volume of each fingertip cloud and of the whole hand
  [cm^3] (:func:`fivehand.kinematics.compute_workspace`, the paper's grid with
  ``grid`` intervals per joint);
* the opposition workspace of each finger [cm^3]: thumb hull ∩ finger hull
  (:func:`.opposition.opposition_volumes`);
* the Kapandji-style opposition score, its stage and the reached pattern
  (:func:`.opposition.kapandji_score`);
* the envelope [m] (diameter of the largest ball in the whole-hand hull);
* the two thumb-finger measures of hand size, under the names the rest of
  fivehand uses: the **tip span** [m] (largest thumb tip to fingertip distance
  over the workspace clouds) and the **pad gap** [m] (largest gap between the
  thumb's pad and another fingertip pad over the synthesis' clouds, the
  widest object a precision grasp can span);
* the hand's mass [kg].

They depend on the hand only (no seeds). Similar hands (same HB/HL and
proportions) have volumes in the ratio HL^3, lengths in the ratio HL and the
same Kapandji pattern: a check the tests make.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

from ..hand.names import FINGERS
from ..hand.parameters import HandParameters

if TYPE_CHECKING:
    from ..kinematics import Workspace
    from ..synthesis.hand_model import SynthesisHand

OPPOSED: tuple[str, ...] = tuple(f for f in FINGERS if f != "thumb")

#: Every kinematic column with the direction that is better.
KINEMATIC_COLUMNS: dict[str, str] = {
    **{f"hull_{f}_cm3": "max" for f in FINGERS},
    "hull_hand_cm3": "max",
    **{f"opposition_{f}_cm3": "max" for f in OPPOSED},
    "opposition_total_cm3": "max",
    "kapandji_score": "max",
    "kapandji_stage": "max",
    "envelope_m": "max",
    "tip_span_m": "max",
    "pad_gap_m": "max",
    "mass_kg": "min",
}


@dataclass(frozen=True)
class KinematicMetrics:
    """The kinematic metrics of one hand (module doc). Volumes [cm^3], lengths [m], mass [kg].

    Attributes:
        hand: The hand measured.
        grid: Workspace grid intervals per joint.
        hull_cm3: ``{finger: hull volume}``; ``hull_hand_cm3`` the whole hand's.
        opposition_cm3: ``{finger: thumb hull ∩ finger hull}`` for the four fingers.
        kapandji_score, kapandji_stage: Targets reached (0-10); highest stage k with 1..k reached.
        kapandji_pattern: Ten characters, stage 1 first: ``+`` reached, ``-`` not.
        envelope_m, tip_span_m, pad_gap_m, mass_kg: As in the module doc.
        seconds: Wall time [s].
    """

    hand: HandParameters
    grid: int
    hull_cm3: Mapping[str, float]
    hull_hand_cm3: float
    opposition_cm3: Mapping[str, float]
    kapandji_score: int
    kapandji_stage: int
    kapandji_pattern: str
    envelope_m: float
    tip_span_m: float
    pad_gap_m: float
    mass_kg: float
    seconds: float = 0.0

    def __post_init__(self) -> None:
        from .._util.errors import InvalidParameter

        for name, value in self.columns().items():
            if isinstance(value, float) and not (math.isfinite(value) and value >= 0):
                raise InvalidParameter(name, value, "a finite number >= 0")
        pattern = self.kapandji_pattern
        if not (
            0 <= self.kapandji_stage <= self.kapandji_score <= 10
            and len(pattern) == 10
            and set(pattern) <= {"+", "-"}
            and pattern.count("+") == self.kapandji_score
        ):
            raise InvalidParameter(
                "kapandji",
                (self.kapandji_score, self.kapandji_stage, self.kapandji_pattern),
                "stage <= score <= 10 and a 10-character +/- pattern with score +",
            )

    def columns(self) -> dict[str, Any]:
        """The table columns, in :data:`KINEMATIC_COLUMNS` order, then ``kapandji_pattern``."""
        cols: dict[str, Any] = {f"hull_{f}_cm3": float(self.hull_cm3[f]) for f in FINGERS}
        cols["hull_hand_cm3"] = float(self.hull_hand_cm3)
        cols.update({f"opposition_{f}_cm3": float(self.opposition_cm3[f]) for f in OPPOSED})
        cols["opposition_total_cm3"] = float(sum(self.opposition_cm3[f] for f in OPPOSED))
        cols.update(
            kapandji_score=int(self.kapandji_score),
            kapandji_stage=int(self.kapandji_stage),
            envelope_m=float(self.envelope_m),
            tip_span_m=float(self.tip_span_m),
            pad_gap_m=float(self.pad_gap_m),
            mass_kg=float(self.mass_kg),
            kapandji_pattern=self.kapandji_pattern,
        )
        return cols

    def to_dict(self) -> dict[str, Any]:
        """The JSON-able form (the hand as its parameters' dict); :meth:`from_dict` reads it back."""
        d = asdict(self)
        d["hand"] = asdict(self.hand)
        d["hull_cm3"], d["opposition_cm3"] = dict(self.hull_cm3), dict(self.opposition_cm3)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> KinematicMetrics:
        """The metrics of a :meth:`to_dict` dict."""
        d = dict(d)
        d["hand"] = HandParameters(**d["hand"])
        return cls(**d)


def kinematic_metrics(params: HandParameters, grid: int = 6) -> KinematicMetrics:
    """Measure the hand ``params`` (module doc); ``grid`` intervals per joint for the workspace."""
    from ..hand.hand import load_hand
    from ..kinematics.sampling import WorkspaceSampling
    from ..kinematics.workspace import compute_workspace
    from ..synthesis.hand_model import synthesis_hand
    from .opposition import kapandji_score, opposition_volumes

    t0 = time.perf_counter()
    hand = load_hand(params)
    ws = compute_workspace(hand, WorkspaceSampling("grid", grid))
    kap = kapandji_score(hand)
    return KinematicMetrics(
        hand=params,
        grid=int(grid),
        hull_cm3=ws.finger_volumes_cm3,
        hull_hand_cm3=ws.hand_volume_cm3,
        opposition_cm3=opposition_volumes(ws),
        kapandji_score=kap.score,
        kapandji_stage=kap.stage,
        kapandji_pattern=kap.pattern,
        envelope_m=float(ws.envelope.diameter),
        tip_span_m=tip_span(ws),
        pad_gap_m=pad_gap(synthesis_hand(params)),
        mass_kg=hand.total_mass,
        seconds=time.perf_counter() - t0,
    )


def tip_span(workspace: Workspace) -> float:
    """The workspace's tip span [m]: its largest thumb tip to fingertip distance (``Workspace.tip_span``)."""
    return float(workspace.tip_span.largest)


def pad_gap(hand: SynthesisHand) -> float:
    """The synthesis hand's pad gap [m] (``SynthesisHand.pad_gap``)."""
    return float(hand.pad_gap)
