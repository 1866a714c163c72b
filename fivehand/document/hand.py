"""The hand in files: every field of :class:`fivehand.HandParameters`."""

from __future__ import annotations

from dataclasses import asdict
from typing import Annotated, Any, Literal

from pydantic import Field

from .._util.errors import FivehandError, InvalidParameter
from ..hand.parameters import DENSITY_RANGE, HB_RANGE, HL_RANGE, RADIUS_SCALE_RANGE, HandParameters
from .validate import FileModel, validate


class HandRecord(FileModel):
    """A hand's parameters (ranges as :class:`fivehand.HandParameters` checks them; hb/hl in [0.38, 0.58])."""

    hl: Annotated[float, Field(ge=HL_RANGE[0], le=HL_RANGE[1], description="hand length HL [m]")] = 0.19
    hb: Annotated[float, Field(ge=HB_RANGE[0], le=HB_RANGE[1], description="hand breadth HB [m]")] = 0.09
    side: Literal["right", "left"] = "right"
    proportions: Literal["paper", "buchholz"] = "paper"
    radius_scale: Annotated[float, Field(ge=RADIUS_SCALE_RANGE[0], le=RADIUS_SCALE_RANGE[1])] = 1.0
    density: Annotated[float, Field(ge=DENSITY_RANGE[0], le=DENSITY_RANGE[1], description="[kg/m^3]")] = 1100.0


def hand_parameters(data: Any, prefix: str = "hand") -> HandParameters:
    """Validate a hand dict into :class:`~fivehand.HandParameters`, errors named ``prefix.field``."""
    model = validate(HandRecord, data, prefix)
    try:
        return HandParameters(**model.model_dump())
    except InvalidParameter as exc:
        raise exc.renamed(f"{prefix}.{exc.name}" if prefix else exc.name) from None
    except FivehandError:  # pragma: no cover - HandParameters raises InvalidParameter only
        raise


def hand_dict(params: HandParameters) -> dict[str, Any]:
    """Every field of ``params``, JSON-able."""
    return asdict(params)
