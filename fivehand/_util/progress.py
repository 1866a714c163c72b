r"""Progress of a long stage on stderr: a bar on a terminal, one plain line in a log.

On a terminal (``stream.isatty()``) :class:`ProgressBar` redraws one line in
place with ``\r``. Anywhere else (a pipe, a file, a CI log) it writes nothing
while the stage runs and one plain line when it ends, so logs never fill with
carriage-return updates.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO


class ProgressBar:
    """Progress of one stage: ``update(new, total)`` after each chunk, :meth:`close` at the end.

    On a terminal it draws ``{label} [#####     ]  50% of {total} {unit}`` and
    redraws only when the whole percentage changes; :meth:`close` ends the
    line. Otherwise :meth:`close` writes ``{label}: {done} of {total} {unit} in
    {seconds} s`` once (if anything was counted).

    Args:
        label: The stage, e.g. ``"sampling"``.
        unit: What ``total`` counts, e.g. ``"configurations"``.
        stream: Where to write (default ``sys.stderr`` at construction).
        width: Bar width in characters.
        tty: Draw the bar (True) or the plain line (False); default
            ``stream.isatty()``.
    """

    def __init__(
        self,
        label: str = "sampling",
        unit: str = "configurations",
        stream: TextIO | None = None,
        width: int = 30,
        tty: bool | None = None,
    ) -> None:
        self.label, self.unit = label, unit
        self.stream = sys.stderr if stream is None else stream
        self.tty = _isatty(self.stream) if tty is None else bool(tty)
        self.width, self.done, self.shown = width, 0, -1
        self.total: int | None = None
        self._t0 = time.perf_counter()

    def update(self, new: int, total: int) -> None:
        self.done += new
        self.total = total
        if not self.tty:
            return
        frac = min(1.0, self.done / total) if total > 0 else 1.0
        percent = int(100 * frac)
        if percent != self.shown:
            self.shown = percent
            bar = "#" * int(self.width * frac)
            self.stream.write(f"\r{self.label} [{bar:<{self.width}}] {percent:3d}% of {total:,} {self.unit}")
            self.stream.flush()

    def close(self) -> None:
        if self.tty:
            if self.shown >= 0:
                self.stream.write("\n")
                self.stream.flush()
        elif self.total is not None:
            seconds = time.perf_counter() - self._t0
            self.stream.write(f"{self.label}: {self.done:,} of {self.total:,} {self.unit} in {seconds:.1f} s\n")
            self.stream.flush()
        self.total, self.shown = None, -1  # a second close writes nothing


def _isatty(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False
