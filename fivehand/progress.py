"""A one-line progress bar on stderr, shared by the long-running commands."""

from __future__ import annotations

import sys
from typing import TextIO


class ProgressBar:
    """A one-line bar, redrawn in place: ``update(new, total)`` after each chunk.

    Draws ``{label} [#####     ]  50% of {total} {unit}`` and redraws only when
    the whole percentage changes; :meth:`close` ends the line (if anything was
    drawn).

    Args:
        label: Word in front of the bar, e.g. ``"sampling"``.
        unit: What ``total`` counts, e.g. ``"configurations"``.
        stream: Where to draw (default ``sys.stderr`` at construction).
        width: Bar width in characters.
    """

    def __init__(self, label: str = "sampling", unit: str = "configurations",
                 stream: TextIO | None = None, width: int = 30) -> None:
        self.label, self.unit = label, unit
        self.stream = sys.stderr if stream is None else stream
        self.width, self.done, self.shown = width, 0, -1

    def update(self, new: int, total: int) -> None:
        self.done += new
        frac = min(1.0, self.done / total) if total > 0 else 1.0
        percent = int(100 * frac)
        if percent != self.shown:
            self.shown = percent
            bar = "#" * int(self.width * frac)
            self.stream.write(f"\r{self.label} [{bar:<{self.width}}] {percent:3d}% of {total:,} {self.unit}")
            self.stream.flush()

    def close(self) -> None:
        if self.shown >= 0:
            self.stream.write("\n")
            self.stream.flush()
