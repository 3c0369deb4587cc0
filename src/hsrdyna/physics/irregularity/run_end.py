"""Where a run ends: the car-centre position from the excitations' extents and scenario.run_out.

The rule (fixed by the project's model): the run ends when the trailing wheel is
``scenario.run_out`` past the last excitation (the sinusoidal or random zone, the last defect,
the end of the last track section); with no excitation at all, past
``irregularity.rough_start + rough_length``; a wheel flat alone runs until the flatted wheel
has turned 4 times past its first contact. With flats *and* other excitations the run lasts
until both are done (the later of the two ends).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hsrdyna.errors import ConfigError
from hsrdyna.physics.irregularity.wheel_flat import RUN_END_TURNS, WheelFlat, flat_run_end_position

__all__ = ["check_within_run", "run_end_position"]


def run_end_position(
    extents: Sequence[tuple[float, float] | None],
    run_out: float,
    wheel_offsets: Sequence[float],
    rough_start: float,
    rough_length: float,
    flats: Sequence[WheelFlat] = (),
    turns: int = RUN_END_TURNS,
) -> float:
    """Car-centre position [m] at which the run ends.

    Parameters
    ----------
    extents : sequence of (start, end) [m] or None
        Extents of the excitations fixed on the track (base profile, each defect, each track
        section); None entries (a zero profile) are ignored.
    run_out : float
        ``scenario.run_out`` [m]: how far the trailing wheel runs past the last excitation.
    wheel_offsets : sequence of float
        Wheel offsets d_i [m] from the car centre (positive forward); the trailing wheel is the
        smallest.
    rough_start, rough_length : float
        ``irregularity.rough_start``, ``rough_length`` [m]: the end used without excitation.
    flats : sequence of WheelFlat
        Wheel flats; alone, the run ends after ``turns`` turns of each flatted wheel past its
        first contact.
    """
    d = np.asarray(wheel_offsets, dtype=float)
    ends = [e[1] for e in extents if e is not None]
    if flats:
        flat_end = flat_run_end_position(flats, d, turns)
        if not ends:
            return flat_end
        return max(flat_end, max(ends) + run_out - d.min())
    last = max(ends) if ends else rough_start + rough_length
    return last + run_out - d.min()


def check_within_run(key: str, extent: tuple[float, float], first: float, last: float) -> None:
    """Refuse an excitation (a defect, a flat's first contact) outside the run.

    Parameters
    ----------
    key : str
        Dotted config key of the excitation (named in the message).
    extent : (start, end) [m]
        Where it acts on the track (a flat: ``(x_f, x_f)``).
    first : float
        Position [m] of the leading wheel at t = 0: an excitation must start ahead of it.
    last : float
        Position [m] of the leading wheel at the end of the run: it must start before it.
    """
    if not (extent[0] > first and extent[0] < last):
        raise ConfigError(
            f"{key}: acts from x = {extent[0]:g} m, outside the run (the leading wheel runs "
            f"from {first:g} m to {last:g} m); move it into the run or lengthen the run"
        )
