"""The job file of ``fivehand synthesize``: objects x hands x mu x grasps wanted.

The format (YAML or JSON) is documented in :mod:`fivehand.synthesis.batch.jobfile`,
which expands it into jobs; this module is its schema (``fivehand schema job``).
Objects are the one object schema (:mod:`.object`) plus an optional ``name``.
"""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, create_model, model_validator

from .._util.input_limits import MAX_GRAVITY, MAX_JOBS, MAX_NAME_CHARS, MAX_TAU
from .hand import HandRecord
from .object import SPEC_MODELS
from .validate import FileModel, Mu

#: Each object type with an optional ``name`` (a label for the results table, not part of the job).
#: The ``name`` field every named object spec adds.
_NAME = Annotated[str | None, Field(min_length=1, max_length=MAX_NAME_CHARS, description="label; default type + index")]
_NAMED = tuple(
    create_model(
        f"Named{cls.__name__}",
        __base__=cls,
        name=(_NAME, None),
    )
    for cls in SPEC_MODELS
)
NamedObjectSpec = Annotated[Union[_NAMED], Field(discriminator="type")]  # type: ignore[valid-type]  # noqa: UP007 (a Union of a tuple of models)


class GraspsWanted(FileModel):
    """Grasps wanted of each (object, hand, mu)."""

    kind: Literal["any", "precision", "power"] = "any"
    type: Annotated[
        str | None,
        Field(
            min_length=1,
            max_length=64,
            description="a grasp type (`fivehand types`), or `all`: every type that applies to the object",
        ),
    ] = None
    count: Annotated[int, Field(ge=1, le=10_000, description="grasps wanted (of each type with `type: all`)")] = 5
    max_attempts: Annotated[int, Field(ge=1, le=10**7, description="candidates tried")] = 200
    best_of: Annotated[
        int | None,
        Field(
            ge=1,
            le=10**7,
            description=(
                "verified grasps to find before keeping the best `count` (at least `count`; "
                "`best_of: max_attempts` searches the whole budget); default: stop at `count`"
            ),
        ),
    ] = None

    @model_validator(mode="after")
    def _best_of_count(self) -> GraspsWanted:
        if self.best_of is not None and self.best_of < self.count:
            raise ValueError(f"best_of >= count ({self.count}): the best count of best_of verified grasps")
        return self


class JobFileModel(FileModel):
    """A job file (see :mod:`fivehand.synthesis.batch.jobfile`)."""

    objects: Annotated[list[NamedObjectSpec], Field(min_length=1, max_length=MAX_JOBS)]
    hands: Annotated[list[HandRecord], Field(min_length=1, max_length=MAX_JOBS)] = [HandRecord()]
    mu: Mu | Annotated[list[Mu], Field(min_length=1, max_length=MAX_JOBS)]
    grasps: GraspsWanted | Annotated[list[GraspsWanted], Field(min_length=1, max_length=MAX_JOBS)] = GraspsWanted()
    seed: Annotated[int, Field(ge=0, le=2**63 - 1)] = 0
    gravity: Annotated[
        list[Annotated[float, Field(ge=-MAX_GRAVITY, le=MAX_GRAVITY)]],
        Field(min_length=3, max_length=3, description="wrist frame [m/s^2]"),
    ] = [0.0, 0.0, -9.81]
    worst_axis: bool = False
    simulate: Annotated[bool, Field(description="MuJoCo hold test of every grasp (pip install fivehand[sim])")] = False
    plan_check: Annotated[
        bool, Field(description="keep only grasps whose execution plan the compliant check predicts to hold")
    ] = True
    tau_max: Annotated[float, Field(gt=0, le=MAX_TAU, description="joint torque bound [N m]")] = 1.0
