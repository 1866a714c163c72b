"""Hand parameters: the two numbers HL and HB, plus side, proportions, geometry.

:class:`HandParameters` validates itself on construction; every other piece of
fivehand takes one. The segment lengths it reports are the seed paper's
Tables 1-2 (``urdf/hand_data.yaml``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._util.errors import InvalidParameter
from .._util.validation import choice, number_in_range
from .data import hand_data
from .names import FINGERS, PROPORTIONS, SIDES

#: Plausible hand length HL [m]: from a small robot hand to twice a large adult hand.
HL_RANGE: tuple[float, float] = (0.05, 0.50)
#: Plausible hand breadth HB [m].
HB_RANGE: tuple[float, float] = (0.02, 0.25)
#: Allowed breadth-to-length ratio HB/HL. Adult hands lie near 0.42-0.50; the
#: range keeps neighbouring fingers apart and the thumb able to oppose.
RATIO_RANGE: tuple[float, float] = (0.38, 0.58)
#: Allowed scale of the collision radii (1 = the radii in hand_data.yaml).
RADIUS_SCALE_RANGE: tuple[float, float] = (0.25, 1.5)
#: Allowed density [kg/m^3] used for the inertias.
DENSITY_RANGE: tuple[float, float] = (100.0, 20000.0)

DEFAULT_HL = 0.19  # typical adult male hand length [m], approximate
DEFAULT_HB = 0.09  # typical adult male hand breadth [m], approximate


@dataclass(frozen=True)
class HandParameters:
    """Validated parameters of one hand.

    Attributes:
        hl: Hand length HL [m], wrist crease to middle fingertip, in ``HL_RANGE``.
        hb: Hand breadth HB [m], across the metacarpal heads, in ``HB_RANGE``,
            with ``hb / hl`` in ``RATIO_RANGE``.
        side: ``"right"`` or ``"left"`` (the mirror image through the x-z plane).
        proportions: ``"paper"`` (Tables 1-2, default) or ``"buchholz"``
            (Buchholz et al. 1992 proximal phalanges).
        radius_scale: Scale on the collision radii, in ``RADIUS_SCALE_RANGE``.
        density: Density [kg/m^3] of the links, in ``DENSITY_RANGE``.

    Raises:
        InvalidParameter: naming the value and the allowed range.
    """

    hl: float = DEFAULT_HL
    hb: float = DEFAULT_HB
    side: str = "right"
    proportions: str = "paper"
    radius_scale: float = 1.0
    density: float = 1100.0

    def __post_init__(self) -> None:
        hl = number_in_range("hl", self.hl, *HL_RANGE, "m")
        hb = number_in_range("hb", self.hb, *HB_RANGE, "m")
        ratio = hb / hl
        if not RATIO_RANGE[0] <= ratio <= RATIO_RANGE[1]:
            raise InvalidParameter(
                "hb/hl",
                round(ratio, 6),
                f"[{RATIO_RANGE[0]:g}, {RATIO_RANGE[1]:g}]",
                hint=f"hl={hl:g} m, hb={hb:g} m",
            )
        object.__setattr__(self, "hl", hl)
        object.__setattr__(self, "hb", hb)
        object.__setattr__(self, "side", choice("side", self.side, SIDES))
        object.__setattr__(self, "proportions", choice("proportions", self.proportions, PROPORTIONS))
        object.__setattr__(
            self, "radius_scale", number_in_range("radius_scale", self.radius_scale, *RADIUS_SCALE_RANGE)
        )
        object.__setattr__(self, "density", number_in_range("density", self.density, *DENSITY_RANGE, "kg/m^3"))

    @property
    def mirror(self) -> int:
        """+1 for the right hand, -1 for the left (the sign applied to y)."""
        return 1 if self.side == "right" else -1

    def xacro_args(self) -> dict[str, str]:
        """The xacro ``arg`` mappings that render this hand (exact float reprs)."""
        return {
            "HL": repr(self.hl),
            "HB": repr(self.hb),
            "side": self.side,
            "proportions": self.proportions,
            "radius_scale": repr(self.radius_scale),
            "density": repr(self.density),
        }

    def segment_lengths(self) -> dict[str, tuple[float, ...]]:
        """Segment lengths [m] per finger, proximal to distal (Tables 1-2).

        Returns ``{finger: (metacarpal, proximal, [middle,] distal)}``; the
        thumb has no middle phalanx.
        """
        return segment_lengths(self.hl, self.hb, self.proportions)


def segment_lengths(hl: float, hb: float, proportions: str = "paper") -> dict[str, tuple[float, ...]]:
    """Segment lengths [m] of every finger for hand length ``hl`` and breadth ``hb``.

    The metacarpals are Table 1 (``sqrt((a HL)^2 + (b HB)^2)`` for index, ring
    and little, the palm vectors base -> MCP), the phalanges Table 2.
    """
    data = hand_data()
    out: dict[str, tuple[float, ...]] = {}
    for f in FINGERS:
        if f == "thumb":
            meta = data["palm"]["thumb_metacarpal"] * hl
        else:
            (bx, by), (mx, my) = data["palm"]["base"][f], data["palm"]["mcp"][f]
            meta = math.hypot((mx - bx) * hl, (my - by) * hb)
        out[f] = (meta, *(r * hl for r in data["phalanges"][proportions][f]))
    return out
