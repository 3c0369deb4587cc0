"""Vertical rail irregularity ``eta(x)`` [m] (positive upward) and wheel flats.

Every profile is a callable object mapping track positions x [m] to ``eta`` [m], with an
``extent`` (the interval outside which it is zero). The time integrator samples it at the wheel
positions of each step. Base profiles (``irregularity.kind``): :class:`SinusoidalRoughZone`
(the paper's, the default), :class:`RandomProfile` (from a track spectrum, the contract's
generator), :class:`MeasuredProfile` (a CSV file), :class:`NoIrregularity`. Local defects
(:class:`DippedJoint`, :class:`Dip`) add to the base (:func:`compose`); wheel flats
(:class:`WheelFlat`) are felt by their own wheel only (:class:`WheelProfiles`). Spectra are
one-sided PSDs G(Omega) [m^2/(rad/m)] of Omega = 2 pi / lambda [rad/m]
(:mod:`hsrdyna.physics.irregularity.spectra`); :func:`run_end_position` says where a run ends.
"""

from __future__ import annotations

from hsrdyna.physics.irregularity.attributes import profile_attributes
from hsrdyna.physics.irregularity.base import Irregularity, NoIrregularity
from hsrdyna.physics.irregularity.defects import (
    CompositeProfile,
    Dip,
    DippedJoint,
    compose,
    defect_from_mapping,
    defects_from_list,
)
from hsrdyna.physics.irregularity.measured import (
    MeasuredProfile,
    read_profile_csv,
    sample,
    write_profile_csv,
)
from hsrdyna.physics.irregularity.random_profile import (
    RandomProfile,
    check_wavelength_resolved,
    harmonic_band,
    random_profile_from_mapping,
)
from hsrdyna.physics.irregularity.run_end import check_within_run, run_end_position
from hsrdyna.physics.irregularity.sinusoidal import (
    SinusoidalRoughZone,
    from_params,
    rough_zone_length,
)
from hsrdyna.physics.irregularity.spectra import (
    FRASpectrum,
    GermanSpectrum,
    estimate_psd,
    spectrum_from_key,
)
from hsrdyna.physics.irregularity.wheel_flat import (
    WheelFlat,
    WheelProfiles,
    flat_run_end_position,
    wheel_flats_from_list,
)

__all__ = [
    "CompositeProfile",
    "Dip",
    "DippedJoint",
    "FRASpectrum",
    "GermanSpectrum",
    "Irregularity",
    "MeasuredProfile",
    "NoIrregularity",
    "RandomProfile",
    "SinusoidalRoughZone",
    "WheelFlat",
    "WheelProfiles",
    "check_wavelength_resolved",
    "check_within_run",
    "compose",
    "defect_from_mapping",
    "defects_from_list",
    "estimate_psd",
    "flat_run_end_position",
    "from_params",
    "profile_attributes",
    "harmonic_band",
    "random_profile_from_mapping",
    "read_profile_csv",
    "rough_zone_length",
    "run_end_position",
    "sample",
    "spectrum_from_key",
    "wheel_flats_from_list",
    "write_profile_csv",
]
