"""A small progress bar on stderr for long runs (when stderr is a terminal or a Jupyter
notebook's output)."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["ProgressBar"]


class ProgressBar:
    """Callable ``(step, n_steps)`` that draws simulated time, distance, rate and ETA.

    Nothing is drawn when the stream is neither a terminal nor a Jupyter notebook's output
    (which draws the ``\r`` of the bar in place), nor during the first ``delay`` seconds
    (short runs stay silent).
    """

    def __init__(
        self, dt: float, speed: float, stream: TextIO | None = None, delay: float = 2.0
    ) -> None:
        self.dt, self.speed = dt, speed
        self.stream = sys.stderr if stream is None else stream
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)()) or _in_notebook(
            self.stream
        )
        self.delay = delay
        self.start = time.perf_counter()
        self.drawn = False

    def __call__(self, step: int, n_steps: int) -> None:
        if not self.enabled:
            return
        elapsed = time.perf_counter() - self.start
        if elapsed < self.delay and step < n_steps:
            return
        frac = step / max(n_steps, 1)
        rate = step / elapsed if elapsed > 0 else 0.0
        eta = (n_steps - step) / rate if rate > 0 else float("inf")
        bar = "#" * int(30 * frac)
        t = step * self.dt
        self.stream.write(
            f"\r[{bar:<30}] {100 * frac:5.1f}%  t = {t:.3f} s  x = {self.speed * t:.1f} m  "
            f"{rate:,.0f} steps/s  ETA {eta:.0f} s "
        )
        self.drawn = True
        if step >= n_steps:
            self.stream.write("\n")
        self.stream.flush()


def _in_notebook(stream: TextIO) -> bool:
    """Whether ``stream`` is the output of a Jupyter (IPython kernel) cell."""
    return type(stream).__module__.startswith("ipykernel") and "ipykernel" in sys.modules
