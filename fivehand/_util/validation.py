"""Small validators used at every public boundary of fivehand.

Each returns the cleaned value or raises :class:`~fivehand.InvalidParameter`
naming the value received and the allowed range.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from .errors import InvalidParameter


def _to_float(name: str, value: Any, allowed: str, hint: str = "") -> float:
    """``value`` as a finite float; booleans, NaN, inf and non-numbers are refused."""
    if isinstance(value, bool):
        raise InvalidParameter(name, value, allowed, hint)
    if isinstance(value, (int, float, np.integer, np.floating)):
        x = float(value)
    elif isinstance(value, str):
        try:
            x = float(value)
        except ValueError:
            raise InvalidParameter(name, value, allowed, hint) from None
    else:
        raise InvalidParameter(name, value, allowed, hint)
    if not math.isfinite(x):
        raise InvalidParameter(name, value, allowed, hint)
    return x


def real_number(name: str, value: Any) -> float:
    """Return ``value`` as a finite float, or raise naming ``name``."""
    return _to_float(name, value, "a finite real number")


def number_in_range(
    name: str,
    value: Any,
    lo: float,
    hi: float,
    unit: str = "",
    *,
    lo_open: bool = False,
    hint: str = "",
) -> float:
    """Return ``value`` as a float in ``[lo, hi]`` (``(lo, hi]`` if ``lo_open``), else raise.

    The message gives the range with ``unit``; a length (``unit="m"``) that is in range once
    divided by 1000 (millimetres given for metres) also gets the hint "did you mean ... m?".
    """
    unit_txt = f" {unit}" if unit else ""
    allowed = f"{'(' if lo_open else '['}{lo:g}, {hi:g}]{unit_txt}"
    x = _to_float(name, value, allowed, hint)
    if (x <= lo if lo_open else x < lo) or x > hi:
        mm = x / 1000
        if unit == "m" and not hint and (mm > lo if lo_open else mm >= lo) and mm <= hi:
            hint = f"did you mean {mm:g} m? lengths are in metres"
        raise InvalidParameter(name, value, allowed, hint)
    return x


def positive_number(name: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a finite float > 0, else raise."""
    return number_in_range(name, value, 0.0, math.inf, unit, lo_open=True)


def choice(name: str, value: Any, options: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``options``, else raise listing them."""
    options = tuple(options)
    if not isinstance(value, str) or value not in options:
        raise InvalidParameter(name, value, "one of " + " | ".join(options))
    return value
