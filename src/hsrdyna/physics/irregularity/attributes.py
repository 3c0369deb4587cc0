"""The configuration that made a profile, as flat case-file attributes.

:func:`profile_attributes` describes any rail profile (and the wheel flats) with names
``irregularity_*`` and values that a NetCDF attribute can hold (str, int, float; lists of
defects and flats as JSON text), so that a case file says which track it ran on: the kind,
the spectrum, level or class, seed, band, harmonics, zone and taper of a random profile, the
file and SHA-256 of a measured one, the defects and flats.
"""

from __future__ import annotations

import json

from hsrdyna.physics.irregularity.base import Irregularity, NoIrregularity
from hsrdyna.physics.irregularity.defects import CompositeProfile, Dip, DippedJoint
from hsrdyna.physics.irregularity.measured import MeasuredProfile
from hsrdyna.physics.irregularity.random_profile import RandomProfile
from hsrdyna.physics.irregularity.sinusoidal import SinusoidalRoughZone
from hsrdyna.physics.irregularity.spectra import FRASpectrum
from hsrdyna.physics.irregularity.wheel_flat import WheelProfiles

__all__ = ["profile_attributes"]


def _base(profile: Irregularity) -> dict[str, str | int | float]:
    if isinstance(profile, SinusoidalRoughZone):
        return {
            "irregularity_kind": "sinusoidal",
            "irregularity_amplitude_m": float(profile.amplitude),
            "irregularity_wavelength_m": float(profile.wavelength),
            "irregularity_start_m": float(profile.start),
            "irregularity_length_m": float(profile.length),
        }
    if isinstance(profile, RandomProfile):
        sp = profile.spectrum
        fra = isinstance(sp, FRASpectrum)
        return {
            "irregularity_kind": "random",
            "irregularity_spectrum": "fra" if fra else "german",
            "irregularity_spectrum_label": sp.label,
            "irregularity_level": "" if fra else sp.level,
            "irregularity_track_class": int(sp.track_class) if fra else 0,
            "irregularity_psd_units": "one-sided G(Omega) [m^2/(rad/m)], Omega = 2 pi/lambda",
            "irregularity_seed": int(profile.seed),
            "irregularity_wavelength_min_m": float(profile.wavelength_min),
            "irregularity_wavelength_max_m": float(profile.wavelength_max),
            "irregularity_harmonics": int(profile.harmonics),
            "irregularity_start_m": float(profile.start),
            "irregularity_length_m": float(profile.length),
            "irregularity_taper_m": float(profile.taper),
            "irregularity_sigma_m": float(profile.band_variance**0.5),
        }
    if isinstance(profile, MeasuredProfile):
        return {
            "irregularity_kind": "profile",
            "irregularity_file": profile.file or "",
            "irregularity_file_sha256": profile.sha256 or "",
            "irregularity_start_m": profile.extent[0],
            "irregularity_length_m": profile.extent[1] - profile.extent[0],
        }
    if isinstance(profile, NoIrregularity):
        return {"irregularity_kind": "none"}
    raise TypeError(f"no attributes for a profile of type {type(profile).__name__}")


def _defect(d: object) -> dict[str, str | float]:
    if isinstance(d, DippedJoint):
        return {
            "kind": "dipped_joint",
            "position": float(d.position),
            "half_angle": float(d.half_angle),
            "half_length": float(d.half_length),
        }
    if isinstance(d, Dip):
        return {
            "kind": "dip",
            "position": float(d.position),
            "depth": float(d.depth),
            "length": float(d.length),
        }
    raise TypeError(f"not a local defect: {type(d).__name__}")


def profile_attributes(profile: Irregularity) -> dict[str, str | int | float]:
    """Flat attributes describing ``profile`` (a base, a composite, or :class:`WheelProfiles`).

    Always present: ``irregularity_kind``, ``irregularity_defects`` and
    ``irregularity_wheel_flats`` (JSON lists, ``"[]"`` when empty; lengths in m, angles in
    rad).
    """
    flats: list[dict] = []
    if isinstance(profile, WheelProfiles):
        flats = [
            {
                "wheel": int(f.wheel),
                "length": float(f.length),
                "first_contact": float(f.first_contact),
                "wheel_radius": float(f.wheel_radius),
                "depth": f.depth,
            }
            for f in profile.flats
        ]
        profile = profile.rail
    defects: list[dict] = []
    if isinstance(profile, CompositeProfile):
        base, *rest = profile.parts
        defects = [_defect(d) for d in rest]
        profile = base
    out = _base(profile)
    out["irregularity_defects"] = json.dumps(defects)
    out["irregularity_wheel_flats"] = json.dumps(flats)
    return out
