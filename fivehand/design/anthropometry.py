"""Anthropometric percentile hands: hand length and breadth of adult women and men.

:data:`PERCENTILES` holds the 5th, 50th and 95th percentiles of hand length
(HL, wrist crease to the tip of the middle finger) and hand breadth (HB,
across the metacarpal heads) of the 2012 U.S. Army Anthropometric Survey
(ANSUR II; Gordon, Blackwell, Bradtmiller et al. 2014, *2012 Anthropometric
Survey of U.S. Army Personnel: Methods and Summary Statistics*, Technical
Report NATICK/TR-15/007, U.S. Army Natick Soldier RD&E Center). The numbers
were computed from the survey's public working databases (1,986 women and
4,082 men; measurements in whole millimetres, so the percentile method does
not change them); ``docs/design-study.md`` gives the table, the files and how
they were read.

A **percentile hand** pairs the p-th percentile of HL with the p-th
percentile of HB. No one person need have that hand (HL and HB correlate with
r = 0.57 in women and 0.58 in men); it is the usual way of bracketing a
population for design, and it is what the sweep file's ``percentiles`` asks
for.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from .._util.errors import InvalidParameter
from .._util.validation import choice
from ..hand.parameters import HandParameters

#: The source of :data:`PERCENTILES`, as cited in docs/design-study.md.
SOURCE = (
    "ANSUR II (2012 U.S. Army Anthropometric Survey), Gordon et al. 2014, NATICK/TR-15/007; "
    "percentiles computed from the public working databases (1,986 women, 4,082 men)"
)
SEXES: tuple[str, ...] = ("female", "male")
#: Percentiles tabulated.
LEVELS: tuple[int, ...] = (5, 50, 95)
#: ``{sex: {percentile: (HL, HB)}}`` [mm], ANSUR II.
PERCENTILES: dict[str, dict[int, tuple[int, int]]] = {
    "female": {5: (165, 72), 50: (180, 78), 95: (199, 85)},
    "male": {5: (177, 81), 50: (193, 88), 95: (210, 96)},
}
#: Subjects measured.
SAMPLE_SIZES: dict[str, int] = {"female": 1986, "male": 4082}


@dataclass(frozen=True)
class PercentileHand:
    """The hand of one sex and percentile.

    Attributes:
        sex: ``"female"`` or ``"male"``.
        percentile: 5, 50 or 95.
        hl, hb: Hand length and breadth [m].
    """

    sex: str
    percentile: int
    hl: float
    hb: float

    @property
    def label(self) -> str:
        """E.g. ``"female-p50"``."""
        return f"{self.sex}-p{self.percentile}"

    def parameters(self, **fields) -> HandParameters:
        """:class:`~fivehand.HandParameters` of this hand (``fields``: side, proportions, ...)."""
        return HandParameters(hl=self.hl, hb=self.hb, **fields)


def percentile_hand(sex: str, percentile: int) -> PercentileHand:
    """The ANSUR II percentile hand of ``sex`` (female | male) at ``percentile`` (5 | 50 | 95).

    Raises:
        InvalidParameter: another sex or percentile.
    """
    choice("sex", sex, SEXES)
    if isinstance(percentile, bool) or percentile not in LEVELS:
        raise InvalidParameter("percentile", percentile, "one of " + " | ".join(map(str, LEVELS)))
    hl, hb = PERCENTILES[sex][int(percentile)]
    return PercentileHand(sex, int(percentile), hl / 1000.0, hb / 1000.0)


def percentile_hands(sexes: Sequence[str] = SEXES, levels: Sequence[int] = LEVELS) -> tuple[PercentileHand, ...]:
    """Every (sex, percentile) hand, sexes outermost."""
    return tuple(percentile_hand(s, p) for s in sexes for p in levels)
