"""The paper's sinusoidal rough zone (eq. 10) and where it ends.

``eta = a sin(2 pi (x - x_r0) / lambda)`` [m] on ``x_r0 <= x <= x_r0 + L_r``, zero elsewhere
(positive upward). This is the default base profile, ``irregularity.kind: sinusoidal``; its
numbers are bitwise those of Part I.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hsrdyna.config.params import IrregularityParams
from hsrdyna.physics.irregularity.base import Irregularity

__all__ = ["Irregularity", "SinusoidalRoughZone", "from_params", "rough_zone_length"]


@dataclass(frozen=True)
class SinusoidalRoughZone:
    """``eta = a sin(2 pi (x - x_r0) / lambda)`` on ``x_r0 <= x <= x_r0 + L_r``, else 0.

    Attributes
    ----------
    amplitude : float
        a [m].
    wavelength : float
        lambda [m].
    start : float
        x_r0 [m].
    length : float
        L_r [m].
    """

    amplitude: float
    wavelength: float
    start: float
    length: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.amplitude) and self.amplitude >= 0):
            raise ValueError(f"amplitude = {self.amplitude!r} m: must be finite and >= 0")
        if not (np.isfinite(self.wavelength) and self.wavelength > 0):
            raise ValueError(f"wavelength = {self.wavelength!r} m: must be finite and > 0")

    def __call__(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        inside = (x >= self.start) & (x <= self.start + self.length)
        return np.where(
            inside, self.amplitude * np.sin(2 * np.pi * (x - self.start) / self.wavelength), 0.0
        )

    @property
    def extent(self) -> tuple[float, float]:
        return (self.start, self.start + self.length)


def rough_zone_length(p: IrregularityParams, wavelength_m: float) -> float:
    """Length of the rough zone used [m]: ``rough_length``, or with ``end_at_zero_crossing``
    the largest whole number of half wavelengths that fits in it (at least one).

    Raises
    ------
    ValueError
        If the zone is shorter than half a wavelength and must end at a zero crossing.
    """
    if not p.end_at_zero_crossing:
        return p.rough_length
    half = wavelength_m / 2
    count = math.floor(p.rough_length / half + 1e-9)
    if count < 1:
        raise ValueError(
            f"irregularity.rough_length = {p.rough_length} m is shorter than half a wavelength "
            f"({half:g} m); lengthen it or set irregularity.end_at_zero_crossing: false"
        )
    return count * half


def from_params(p: IrregularityParams, wavelength_m: float, amplitude_mm: float) -> Irregularity:
    """The irregularity of one study case (wavelength in m, amplitude in mm)."""
    if p.kind == "sinusoidal":
        return SinusoidalRoughZone(
            amplitude=amplitude_mm * 1e-3,
            wavelength=wavelength_m,
            start=p.rough_start,
            length=rough_zone_length(p, wavelength_m),
        )
    raise ValueError(f"irregularity.kind = {p.kind!r}: only 'sinusoidal' is implemented")
