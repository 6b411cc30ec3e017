"""A progress bar on stderr for long commands (no dependency; silent with --quiet)."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from typing import TextIO


@dataclass(frozen=True)
class RunCost:
    """What a run will need, estimated before it starts (the commands refuse a run that cannot fit).

    Attributes
    ----------
    memory_bytes : int
        Peak memory of the run's big arrays, those that grow with its duration or its realisations [bytes].
    seconds : float
        Rough wall time on two cores [s].
    """

    memory_bytes: int
    seconds: float


class ProgressBar:
    """Call with the fraction done (0 .. 1); redraws at most ten times a second, and finishes on close().

    On a terminal it redraws one line; elsewhere (CI logs, pipes) it prints a line every 10 %.  Nothing is
    shown during the first ``delay_s`` seconds: short jobs stay quiet.
    """

    def __init__(
        self, label: str, enabled: bool = True, stream: TextIO | None = None, delay_s: float = 2.0
    ) -> None:
        self.delay_s = delay_s
        self._shown = False
        self.label = label
        self.enabled = enabled
        self.stream = sys.stderr if stream is None else stream
        self.start = time.perf_counter()
        self._last_draw = 0.0
        self._last_decile = -1
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def __call__(self, fraction: float) -> None:
        if not self.enabled:
            return
        fraction = min(max(float(fraction), 0.0), 1.0)
        now = time.perf_counter()
        elapsed = now - self.start
        if elapsed < self.delay_s and not self._shown:
            return
        self._shown = True
        eta = elapsed * (1 - fraction) / fraction if fraction > 0 else float("nan")
        text = f"{self.label} {100 * fraction:5.1f} % {elapsed:6.1f} s elapsed"
        if fraction < 1 and eta == eta:
            text += f", about {eta:.0f} s left"
        if self._tty:
            if now - self._last_draw >= 0.1 or fraction >= 1:
                width = 24
                bar = "#" * int(width * fraction) + "." * (width - int(width * fraction))
                self.stream.write(f"\r[{bar}] {text}   ")
                self.stream.flush()
                self._last_draw = now
        else:
            decile = int(10 * fraction)
            if decile > self._last_decile:
                self.stream.write(text + "\n")
                self.stream.flush()
                self._last_decile = decile

    def close(self) -> None:
        if self.enabled and self._tty and self._shown:
            self.stream.write("\n")
            self.stream.flush()
