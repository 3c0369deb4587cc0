"""The excitation of one case: the rail profile from the configuration, where the run ends,
and the checks that the wheels meet every part of it.

:func:`case_excitation` turns ``irregularity.*`` into the profile the integrator samples:

* the base profile by ``irregularity.kind``: ``sinusoidal`` (the paper's rough zone, from the
  case's ``wavelength_m`` and ``amplitude_mm``; with no defect and no flat it is exactly the
  object used before, so the paper's results stay bitwise the same), ``random`` (the
  contract's generator, ``irregularity.random``), ``profile`` (a CSV file,
  ``irregularity.profile.file``) or ``none``;
* plus the local defects (``irregularity.defects``), summed with the base;
* plus the wheel flats (``irregularity.wheel_flats``), each felt by its own wheel: the
  profile is then a :class:`~hsrdyna.physics.irregularity.WheelProfiles`, called with the wheel
  positions of every step (last axis = wheel).

The run ends when the trailing wheel is ``scenario.run_out`` past the last excitation fixed
on the track; with no excitation at all, past ``irregularity.rough_start + rough_length``; a
wheel flat alone runs until its wheel has turned 4 times past ``first_contact``; with flats
and other excitations, the later of the two ends
(:func:`hsrdyna.physics.irregularity.run_end_position`).

Checks (each a :class:`~hsrdyna.errors.ConfigError` naming the key): the base profile starts
at or ahead of the leading wheel (every wheel's DAF is reported, so every wheel must cross
it: ``irregularity.rough_start``, ``irregularity.random.start`` or the profile file's first
``x_m``); the random band's shortest wavelength spans at least 4 fine rail elements; the
profile file exists and is a valid CSV; every defect starts ahead of the leading wheel; every
flat is on an existing wheel and first touches the rail ahead of that wheel's start and
before the run ends.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.errors import ConfigError
from hsrdyna.model.limits import check_excitation_crossed
from hsrdyna.physics.irregularity import (
    Irregularity,
    NoIrregularity,
    WheelFlat,
    WheelProfiles,
    check_wavelength_resolved,
    check_within_run,
    compose,
    defects_from_list,
    from_params,
    random_profile_from_mapping,
    read_profile_csv,
    run_end_position,
    wheel_flats_from_list,
)

__all__ = [
    "KINDS",
    "Excitation",
    "base_profile",
    "case_excitation",
    "rail_profile",
    "shortest_excitation_length",
]

#: ``irregularity.kind`` values
KINDS = ("sinusoidal", "random", "profile", "none")


@dataclass(frozen=True, eq=False)
class Excitation:
    """The profile of one case and where its run ends.

    Attributes
    ----------
    irregularity : Irregularity
        What the integrator samples: eta [m] at wheel positions [m] (a
        :class:`~hsrdyna.physics.irregularity.WheelProfiles` when there are flats: called with the
        wheel as last axis).
    base : Irregularity
        The base profile (``irregularity.kind``).
    defects : tuple
        The local defects (:class:`~hsrdyna.physics.irregularity.DippedJoint`,
        :class:`~hsrdyna.physics.irregularity.Dip`), in config order.
    flats : tuple of WheelFlat
        The wheel flats, in config order.
    end_position : float
        Car-centre position at the end of the run [m].
    shortest_length : float or None
        The shortest length [m] the excitation varies over, for the resolution limits
        (sinusoid: its wavelength; random: ``wavelength_min``; dipped joint: ``2 b``; dip:
        ``L``; flat: ``L_f``); None when only the contact's own period limits the time step
        (no excitation, or a measured profile whose content is the user's).
    """

    irregularity: Irregularity
    base: Irregularity
    defects: tuple
    flats: tuple[WheelFlat, ...]
    end_position: float
    shortest_length: float | None


def shortest_excitation_length(
    cfg: Config, wavelength_m: float | None, defects: tuple, flats: tuple[WheelFlat, ...]
) -> float | None:
    """The shortest length [m] over which the case's excitation varies (see
    :attr:`Excitation.shortest_length`)."""
    lengths = []
    kind = cfg.irregularity.kind
    if kind == "sinusoidal" and wavelength_m is not None:
        lengths.append(float(wavelength_m))
    elif kind == "random":
        lengths.append(float(cfg.irregularity.random.wavelength_min))
    for d in defects:
        lo, hi = d.extent
        lengths.append(hi - lo)
    lengths += [float(f.length) for f in flats]
    return min(lengths) if lengths else None


def base_profile(
    cfg: Config, wavelength_m: float | None = None, amplitude_mm: float | None = None
) -> Irregularity:
    """The base profile of ``irregularity.kind`` [m] of x [m] (no run checks).

    Raises
    ------
    hsrdyna.ConfigError
        A bad random profile (``irregularity.random.*``, its shortest wavelength under 4
        fine rail elements included), a missing or bad profile file, a sinusoid without its
        wavelength and amplitude.
    """
    p = cfg.irregularity
    if p.kind == "sinusoidal":
        if wavelength_m is None or amplitude_mm is None:
            raise ConfigError(
                "irregularity.kind = 'sinusoidal' needs the case's wavelength_m [m] and "
                "amplitude_mm [mm]"
            )
        try:
            return from_params(p, wavelength_m, amplitude_mm)
        except ValueError as exc:
            raise ConfigError(str(exc)) from None
    if p.kind == "random":
        check_wavelength_resolved(p.random.wavelength_min, cfg.track.mesh.fine_element_size)
        return random_profile_from_mapping(dataclasses.asdict(p.random))
    if p.kind == "profile":
        if p.profile.file is None:
            raise ConfigError(
                "irregularity.profile.file = None: irregularity.kind 'profile' needs a CSV file "
                "with the columns x_m,eta_m (track position [m], profile [m])"
            )
        return read_profile_csv(p.profile.file)
    if p.kind == "none":
        return NoIrregularity()
    raise ConfigError(f"irregularity.kind = {p.kind!r}: must be one of {', '.join(KINDS)}")


def rail_profile(
    cfg: Config, wavelength_m: float | None = None, amplitude_mm: float | None = None
) -> Irregularity:
    """The rail profile eta(x) [m] of the configuration: the base profile plus the defects
    (the wheel flats are not part of the rail; no run checks). What ``hsrdyna profile``
    writes."""
    base = base_profile(cfg, wavelength_m, amplitude_mm)
    entries = [dataclasses.asdict(e) for e in cfg.irregularity.defects]
    return compose(base, defects_from_list(entries))


_START_KEYS = {
    "sinusoidal": "irregularity.rough_start",
    "random": "irregularity.random.start",
    "profile": "irregularity.profile.file: x_m[0]",
}


def case_excitation(
    cfg: Config,
    wheel_offsets: np.ndarray,
    wavelength_m: float | None = None,
    amplitude_mm: float | None = None,
) -> Excitation:
    """The rail profile of one case, the end of its run, after every check (module doc).

    Parameters
    ----------
    cfg : Config
    wheel_offsets : array
        Wheel offsets d_i [m] from the car centre (positive forward; wheel 1 first); the car
        centre is at x = 0 at t = 0.
    wavelength_m, amplitude_mm : float or None
        The sinusoid's wavelength [m] and amplitude [mm] (``kind: sinusoidal`` only; checked
        by the caller).

    Raises
    ------
    hsrdyna.ConfigError
        Naming the key, the value and what is allowed.
    """
    p = cfg.irregularity
    d = np.asarray(wheel_offsets, dtype=float)
    base = base_profile(cfg, wavelength_m, amplitude_mm)
    if p.kind in _START_KEYS:
        # nothing to cross for a sinusoid of zero amplitude
        amp = amplitude_mm if p.kind == "sinusoidal" else 1.0
        check_excitation_crossed(base.extent, d, amp, key=_START_KEYS[p.kind])
    defects = defects_from_list([dataclasses.asdict(e) for e in p.defects])
    flats = wheel_flats_from_list(
        [dataclasses.asdict(e) for e in p.wheel_flats], cfg.vehicle.wheel_radius, d.size
    )
    rail = compose(base, defects)
    # the run ends past the last excitation fixed on the track: the profile, each defect and
    # each track section (a bridge, a transition)
    sections = [(s.start, s.end) for s in cfg.track.sections]
    extents = [base.extent, *(e.extent for e in defects), *sections]
    end = run_end_position(extents, cfg.scenario.run_out, d, p.rough_start, p.rough_length, flats)
    lead = float(d.max())
    for i, e in enumerate(defects):
        check_within_run(f"irregularity.defects[{i}]", e.extent, lead, end + lead)
    for i, f in enumerate(flats):
        start = float(d[int(f.wheel) - 1])
        x_f = float(f.first_contact)
        if not (start <= x_f <= end + start):
            raise ConfigError(
                f"irregularity.wheel_flats[{i}].first_contact = {f.first_contact!r} m: outside "
                f"the run of wheel {f.wheel}, which runs from x = {start:g} m to "
                f"{end + start:g} m; move it into the run or lengthen the run"
            )
    irr = WheelProfiles(rail, flats, d.size) if flats else rail
    return Excitation(
        irregularity=irr,
        base=base,
        defects=defects,
        flats=flats,
        end_position=float(end),
        shortest_length=shortest_excitation_length(cfg, wavelength_m, defects, flats),
    )
