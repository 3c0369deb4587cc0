"""Wheel flats: a profile felt only by its own wheel, and the profiles seen by every wheel.

A flat of length ``L_f`` [m] on wheel ``i`` (1 = leading) of rolling radius ``R`` [m], first
touching the rail when the wheel is at ``x_f`` [m], acts as the profile
``eta_f = -(D/2)(1 - cos(2 pi s / L_f))`` [m] of that wheel's position ``x_i`` [m], for
``s = (x_i - x_f) mod (2 pi R)`` in ``[0, L_f)`` and ``x_i >= x_f``, else 0, with the
rounded-flat depth ``D = L_f^2 / (16 R)``. It repeats every turn of the wheel, ``2 pi R``.

The configuration lists flats in ``irregularity.wheel_flats`` as
``{wheel, length, first_contact}``; ``R`` is ``vehicle.wheel_radius``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from hsrdyna.errors import ConfigError
from hsrdyna.physics.irregularity.base import Irregularity
from hsrdyna.physics.irregularity.checks import finite_number, integer_at_least, positive_number

__all__ = [
    "RUN_END_TURNS",
    "WheelFlat",
    "WheelProfiles",
    "flat_run_end_position",
    "wheel_flats_from_list",
]

KEY = "irregularity.wheel_flats"
RUN_END_TURNS = 4
"""A flat alone: the run lasts until the flatted wheel has turned this often past x_f."""


@dataclass(frozen=True)
class WheelFlat:
    """A rounded wheel flat on one wheel (see the module for the profile).

    Attributes
    ----------
    wheel : int
        Wheel number i, 1 (leading) ... n_wheels.
    length : float
        L_f [m] (> 0, shorter than the circumference 2 pi R).
    first_contact : float
        x_f [m], the wheel position where the flat first touches the rail.
    wheel_radius : float
        R [m] (> 0).
    key : str
        Dotted config key used in error messages.
    """

    wheel: int
    length: float
    first_contact: float
    wheel_radius: float
    key: str = field(default=f"{KEY}[]", compare=False, repr=False)

    def __post_init__(self) -> None:
        integer_at_least(f"{self.key}.wheel", self.wheel, 1)
        length = positive_number(f"{self.key}.length", self.length, "m")
        finite_number(f"{self.key}.first_contact", self.first_contact, "m")
        radius = positive_number("vehicle.wheel_radius", self.wheel_radius, "m")
        if not length < 2 * math.pi * radius:
            raise ConfigError(
                f"{self.key}.length = {self.length!r} m: must be shorter than the wheel's "
                f"circumference 2 pi R = {2 * math.pi * radius:.4g} m"
            )

    @property
    def depth(self) -> float:
        """D = L_f^2 / (16 R) [m]."""
        return float(self.length) ** 2 / (16 * float(self.wheel_radius))

    @property
    def period(self) -> float:
        """2 pi R [m]: the rolled distance between two impacts."""
        return 2 * math.pi * float(self.wheel_radius)

    def check_wheel(self, n_wheels: int) -> None:
        """Refuse a flat on a wheel that does not exist (wheels 1..n_wheels)."""
        if int(self.wheel) > n_wheels:
            raise ConfigError(
                f"{self.key}.wheel = {self.wheel!r}: the train has wheels 1 ... {n_wheels}"
            )

    def end_position(self, turns: int = RUN_END_TURNS) -> float:
        """Wheel position [m] after ``turns`` turns past first contact: x_f + turns 2 pi R."""
        return float(self.first_contact) + turns * self.period

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """eta_f [m] at positions x [m] of this flat's own wheel."""
        u = np.asarray(x, dtype=float) - float(self.first_contact)
        s = np.mod(u, self.period)
        length = float(self.length)
        on = (u >= 0) & (s < length)
        return np.where(on, -(self.depth / 2) * (1 - np.cos(2 * np.pi * s / length)), 0.0)


def wheel_flats_from_list(
    entries: Sequence[Mapping], wheel_radius: float, n_wheels: int, key: str = KEY
) -> tuple[WheelFlat, ...]:
    """All ``irregularity.wheel_flats`` entries ``{wheel, length, first_contact}``.

    Entry ``i`` is named ``key[i]`` in errors; a wheel beyond ``n_wheels`` is refused.
    """
    names = ("wheel", "length", "first_contact")
    flats = []
    for i, e in enumerate(entries):
        k = f"{key}[{i}]"
        if not isinstance(e, Mapping):
            raise ConfigError(f"{k} = {e!r}: must be a mapping {{wheel, length, first_contact}}")
        missing = [n for n in names if n not in e]
        unknown = sorted(set(e) - set(names))
        if missing or unknown:
            raise ConfigError(
                f"{k}: a wheel flat has exactly wheel, length, first_contact"
                + (f"; missing {', '.join(missing)}" if missing else "")
                + (f"; unknown {', '.join(unknown)}" if unknown else "")
            )
        flat = WheelFlat(
            wheel=e["wheel"],
            length=e["length"],
            first_contact=e["first_contact"],
            wheel_radius=wheel_radius,
            key=k,
        )
        flat.check_wheel(n_wheels)
        flats.append(flat)
    return tuple(flats)


@dataclass(frozen=True)
class WheelProfiles:
    """The profile each wheel feels: the rail profile plus the flats of that wheel.

    Call it with wheel positions whose last axis is the wheel (wheel ``i`` in column
    ``i - 1``), e.g. ``(n_steps, n_wheels)``; it returns eta [m] of the same shape.

    Attributes
    ----------
    rail : Irregularity
        The rail profile (base plus defects) [m] of x [m], felt by every wheel.
    flats : tuple of WheelFlat
        The wheel flats.
    n_wheels : int
        Number of wheels.
    """

    rail: Irregularity
    flats: tuple[WheelFlat, ...]
    n_wheels: int

    def __post_init__(self) -> None:
        for f in self.flats:
            f.check_wheel(self.n_wheels)

    def __call__(self, positions: np.ndarray) -> np.ndarray:
        """eta [m] per wheel at wheel positions [m] (last axis = wheel)."""
        positions = np.asarray(positions, dtype=float)
        if positions.shape[-1:] != (self.n_wheels,):
            raise ValueError(
                f"positions must have the wheel as last axis of length {self.n_wheels} "
                f"(got shape {positions.shape})"
            )
        eta = self.rail(positions)
        if not self.flats:
            return eta
        eta = np.array(eta, dtype=float, copy=True)
        for f in self.flats:
            col = int(f.wheel) - 1
            eta[..., col] = eta[..., col] + f(positions[..., col])
        return eta

    @property
    def extent(self) -> tuple[float, float] | None:
        """The rail profile's extent [m] (the flats travel with their wheels)."""
        return self.rail.extent


def flat_run_end_position(
    flats: Sequence[WheelFlat], wheel_offsets: Sequence[float], turns: int = RUN_END_TURNS
) -> float:
    """Car-centre position [m] when every flatted wheel has turned ``turns`` times past x_f.

    Parameters
    ----------
    flats : sequence of WheelFlat
        At least one flat.
    wheel_offsets : sequence of float
        Offset d_i [m] of wheel i (index i - 1) from the car centre (positive forward), so that
        wheel i is at ``x_c + d_i``.
    """
    if not flats:
        raise ValueError("flat_run_end_position needs at least one wheel flat")
    d = np.asarray(wheel_offsets, dtype=float)
    return max(f.end_position(turns) - float(d[int(f.wheel) - 1]) for f in flats)
