"""The sweep file of ``fivehand design``: hands x objects x mu x seeds, and what to measure.

The format (YAML or JSON) is documented in :mod:`fivehand.design.sweep`,
which expands it into hands and synthesis jobs; this module is its schema
(``fivehand schema design``). Objects are the one object schema
(:mod:`.object`) with an optional ``name``, as in job files (:mod:`~fivehand.document.job`).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from ..hand.parameters import DENSITY_RANGE, HB_RANGE, HL_RANGE, RATIO_RANGE
from .job import GraspsWanted, Mu, NamedObjectSpec
from .validate import FileModel

HL = Annotated[float, Field(ge=HL_RANGE[0], le=HL_RANGE[1], description="hand length HL [m]")]
Ratio = Annotated[float, Field(ge=RATIO_RANGE[0], le=RATIO_RANGE[1], description="HB/HL")]
#: Most values along one axis of a grid, and most seeds.
MAX_AXIS = 25
MAX_SEEDS = 100


class LinearRange(FileModel):
    """``num`` evenly spaced values from ``start`` to ``stop`` (both included)."""

    start: float
    stop: float
    num: Annotated[int, Field(ge=1, le=MAX_AXIS)]


class GridHands(FileModel):
    """Every HL with every HB/HL: lists of values or linear ranges."""

    hl: Annotated[list[HL], Field(min_length=1, max_length=MAX_AXIS)] | LinearRange
    ratio: Annotated[list[Ratio], Field(min_length=1, max_length=MAX_AXIS)] | LinearRange


class PercentileHands(FileModel):
    """ANSUR II percentile hands (docs/design-study.md): each sex at each percentile."""

    sex: Annotated[list[Literal["female", "male"]], Field(min_length=1)] = ["female", "male"]
    p: Annotated[list[Literal[5, 50, 95]], Field(min_length=1, description="percentiles")] = [5, 50, 95]


class ExplicitHand(FileModel):
    """One hand by its two numbers, with an optional label."""

    name: Annotated[str | None, Field(min_length=1, description="label; default explicit[i]")] = None
    hl: Annotated[float, Field(ge=HL_RANGE[0], le=HL_RANGE[1], description="[m]")]
    hb: Annotated[float, Field(ge=HB_RANGE[0], le=HB_RANGE[1], description="[m]")]


class HandsSpec(FileModel):
    """The hands of the sweep: any of a grid, percentile hands, explicit hands (at least one)."""

    grid: GridHands | None = None
    percentiles: PercentileHands | None = None
    explicit: Annotated[list[ExplicitHand], Field(min_length=1)] | None = None


class KinematicsSpec(FileModel):
    """How each hand's workspace is sampled: the paper's grid with ``grid`` intervals per joint."""

    grid: Annotated[int, Field(ge=2, le=10)] = 6


class OptimizeSpec(FileModel):
    """Bounds and budget of ``fivehand design --optimize METRIC``."""

    hl: Annotated[list[HL], Field(min_length=2, max_length=2, description="[lower, upper] [m]")] = [0.165, 0.210]
    ratio: Annotated[list[Ratio], Field(min_length=2, max_length=2, description="[lower, upper]")] = [0.42, 0.48]
    rounds: Annotated[int, Field(ge=1, le=8, description="grid refinements after the first grid")] = 2
    points: Annotated[int, Field(ge=3, le=9, description="points per axis of each grid (odd)")] = 3
    reference: Annotated[str, Field(min_length=1, description="percentile hand compared with, e.g. male-p50")] = (
        "male-p50"
    )


class SweepFileModel(FileModel):
    """A design sweep file (see :mod:`fivehand.design.sweep`)."""

    hands: HandsSpec
    proportions: Annotated[list[Literal["paper", "buchholz"]], Field(min_length=1)] = ["paper"]
    side: Literal["right", "left"] = "right"
    density: Annotated[float, Field(ge=DENSITY_RANGE[0], le=DENSITY_RANGE[1], description="[kg/m^3]")] = 1100.0
    objects: Annotated[list[NamedObjectSpec], Field(min_length=1)]
    mu: Mu | Annotated[list[Mu], Field(min_length=1)]
    seeds: (
        Annotated[int, Field(ge=1, le=MAX_SEEDS, description="seeds 0 .. n-1")]
        | Annotated[list[Annotated[int, Field(ge=0, le=2**63 - 1)]], Field(min_length=1, max_length=MAX_SEEDS)]
    ) = 3
    grasps: GraspsWanted = GraspsWanted(count=5, max_attempts=100)
    gravity: Annotated[list[float], Field(min_length=3, max_length=3, description="wrist frame [m/s^2]")] = [
        0.0,
        0.0,
        -9.81,
    ]
    worst_axis: bool = False
    tau_max: Annotated[float, Field(gt=0, le=1e3, description="joint torque bound [N m]")] = 1.0
    kinematics: KinematicsSpec = KinematicsSpec()
    grasp_metrics: Annotated[list[str], Field(description="optional per-grasp metrics, by name")] = []
    pareto: Annotated[list[str], Field(min_length=2, max_length=2, description="two metrics")] = [
        "mass_kg",
        "success_rate",
    ]
    optimize: OptimizeSpec = OptimizeSpec()
