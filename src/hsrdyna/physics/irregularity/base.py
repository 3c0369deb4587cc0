"""What every rail profile is: a callable ``eta(x)`` [m] with the interval where it is non-zero.

Vertical rail irregularity ``eta(x)`` [m], positive upward, as a function of the track position
``x`` [m] (along the track in the direction of travel). The time integrator samples it at the
wheel positions of each step, so any base profile (sinusoidal, random, measured, none) and any
local defect plugs in by implementing :class:`Irregularity`.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

__all__ = ["Irregularity", "NoIrregularity"]


class Irregularity(Protocol):
    """A vertical profile ``eta(x)`` [m] of the track position ``x`` [m]."""

    def __call__(self, x: np.ndarray) -> np.ndarray: ...

    @property
    def extent(self) -> tuple[float, float] | None:
        """Track interval [m] outside which eta is zero (None: zero everywhere)."""
        ...


class NoIrregularity:
    """A perfect rail, ``irregularity.kind: none``: ``eta = 0`` [m] everywhere."""

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return np.zeros(np.shape(x))

    @property
    def extent(self) -> None:
        """None: the profile is zero everywhere."""
        return None

    def __eq__(self, other: object) -> bool:
        return isinstance(other, NoIrregularity)

    def __hash__(self) -> int:
        return hash(NoIrregularity)
