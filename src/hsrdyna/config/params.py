"""The configuration's parameter dataclasses: one small frozen dataclass per section or group
of keys (SI units; docs/config_reference.md lists every key). Built and validated by
:mod:`hsrdyna.config.loader`; the whole configuration is :class:`hsrdyna.config.loader.Config`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

__all__ = [
    "VehicleParams",
    "RailParams",
    "FoundationParams",
    "MeshParams",
    "SleeperParams",
    "SectionParams",
    "TrackParams",
    "ContactParams",
    "RandomIrregularityParams",
    "ProfileIrregularityParams",
    "DippedJointParams",
    "DipParams",
    "WheelFlatParams",
    "IrregularityParams",
    "ScenarioParams",
    "SolverParams",
    "OutputParams",
    "TrainParams",
    "AxesMapping",
    "StudyParams",
    "DEFECT_PARAMS",
]


# --------------------------------------------------------------------------------------------
# Parameter dataclasses. Field names are the config keys; docstrings give units.
@dataclass(frozen=True)
class VehicleParams:
    """Full-vehicle parameters of one car (published values; the half model halves them).

    Attributes
    ----------
    car_body_mass : float
        Car body mass Mc [kg].
    car_body_pitch_inertia : float
        Car body pitch inertia Jc [kg m^2].
    bogie_mass : float
        Mass of one bogie Mt [kg].
    bogie_pitch_inertia : float
        Pitch inertia of one bogie Jt [kg m^2].
    wheelset_mass : float
        Mass of one wheelset Mw [kg].
    primary_stiffness, primary_damping : float
        Primary suspension per wheelset, Ks1 [N/m] and Cs1 [N s/m].
    secondary_stiffness, secondary_damping : float
        Secondary suspension per bogie, Ks2 [N/m] and Cs2 [N s/m].
    bogie_half_distance : float
        Lc, half the bogie centre distance [m].
    wheelbase_half : float
        Lt, half the bogie wheelbase [m].
    wheel_radius : float
        Wheel radius R [m].
    """

    car_body_mass: float
    car_body_pitch_inertia: float
    bogie_mass: float
    bogie_pitch_inertia: float
    wheelset_mass: float
    primary_stiffness: float
    primary_damping: float
    secondary_stiffness: float
    secondary_damping: float
    bogie_half_distance: float
    wheelbase_half: float
    wheel_radius: float


@dataclass(frozen=True)
class RailParams:
    """The rail: E [Pa], I [m^4], m [kg/m]; its beam theory (``euler_bernoulli`` or
    ``timoshenko``) and, for Timoshenko, G [Pa], the shear coefficient kappa [1] and A [m^2]."""

    youngs_modulus: float
    second_moment_of_area: float
    mass_per_length: float
    beam: str = "euler_bernoulli"
    shear_modulus: float = 8.1e10
    shear_coefficient: float = 0.4
    area: float = 7.687e-3

    @property
    def bending_stiffness(self) -> float:
        """EI [N m^2]."""
        return self.youngs_modulus * self.second_moment_of_area


@dataclass(frozen=True)
class FoundationParams:
    """Kelvin foundation per unit length of one rail: k [N/m^2], c [N s/m^2]."""

    stiffness: float
    damping: float


@dataclass(frozen=True)
class MeshParams:
    """Rail mesh: lengths in metres (see schema.yaml for the meaning of each)."""

    window_length: float
    fine_element_size: float
    coarse_element_size: float
    fine_zone_margin: float
    end_margin: float


@dataclass(frozen=True)
class SleeperParams:
    """Discrete supports per rail seat (Zhai, Wang & Lin 2004): sleeper ``spacing`` and
    ``first`` sleeper position [m]; pad, ballast and subgrade stiffness [N/m] and damping
    [N s/m]; sleeper and ballast masses [kg]; shear coupling of neighbouring ballast masses."""

    spacing: float = 0.6
    first: float = 0.3
    pad_stiffness: float = 6.5e7
    pad_damping: float = 7.5e4
    sleeper_mass: float = 125.5
    ballast_stiffness: float = 1.3775e8
    ballast_damping: float = 5.88e4
    ballast_mass: float = 531.4
    subgrade_stiffness: float = 7.75e7
    subgrade_damping: float = 3.115e4
    ballast_shear_stiffness: float = 0.0
    ballast_shear_damping: float = 0.0


@dataclass(frozen=True)
class SectionParams:
    """A stretch ``[start, end)`` [m] of track with its own foundation and sleeper values
    (the track's values with the section's overrides applied); ``overrides`` names the
    groups the section gave (``foundation``, ``sleepers``)."""

    start: float
    end: float
    foundation: FoundationParams
    sleepers: SleeperParams
    overrides: tuple[str, ...] = ()


@dataclass(frozen=True)
class TrackParams:
    """Rail, foundation and mesh; the support kind, sleepers and sections."""

    rail: RailParams
    foundation: FoundationParams
    mesh: MeshParams
    support: str = "continuous"
    sleepers: SleeperParams = SleeperParams()
    sections: tuple[SectionParams, ...] = ()


@dataclass(frozen=True)
class ContactParams:
    """Hertz contact: ``hertz_constant`` K_H [N/m^1.5] or None for Zhai's formula."""

    hertz_constant: float | None


@dataclass(frozen=True)
class RandomIrregularityParams:
    """``irregularity.random``: a random profile from a one-sided track PSD G(Omega)
    [m^2/(rad/m)], Omega = 2 pi / lambda [rad/m] (docs/irregularity.md).

    Attributes
    ----------
    spectrum : str
        ``german`` (uses ``level``) or ``fra`` (uses ``track_class``).
    level : str
        German high-speed spectrum: ``low`` or ``high`` interference.
    track_class : int or None
        FRA class 1 (worst) ... 6 (best); None for ``german``.
    wavelength_min, wavelength_max : float
        Band lambda_min < lambda_max [m].
    harmonics : int
        N, the number of harmonics.
    seed : int
        Seed of ``numpy.random.default_rng`` (a non-negative integer): names one track.
    start, length : float
        Start x_s and length L of the random zone [m].
    taper : float
        Length T of the raised-cosine taper at each end [m].
    """

    spectrum: str
    level: str
    track_class: int | None
    wavelength_min: float
    wavelength_max: float
    harmonics: int
    seed: int
    start: float
    length: float
    taper: float


@dataclass(frozen=True)
class ProfileIrregularityParams:
    """``irregularity.profile``: ``file``, a CSV of ``x_m, eta_m`` [m, m] (None: not set)."""

    file: str | None


@dataclass(frozen=True)
class DippedJointParams:
    """A dipped joint at ``position`` x0 [m]: half angle alpha [rad], half length b [m]."""

    kind: str
    position: float
    half_angle: float
    half_length: float


@dataclass(frozen=True)
class DipParams:
    """A cosine dip centred at ``position`` x0 [m]: ``depth`` d [m], ``length`` L [m]."""

    kind: str
    position: float
    depth: float
    length: float


@dataclass(frozen=True)
class WheelFlatParams:
    """A wheel flat on ``wheel`` (1 leads), ``length`` L_f [m], first touching the rail when
    the wheel is at ``first_contact`` x_f [m]."""

    wheel: int
    length: float
    first_contact: float


#: ``kind`` of an ``irregularity.defects`` entry -> its parameter dataclass
DEFECT_PARAMS: dict[str, type] = {"dipped_joint": DippedJointParams, "dip": DipParams}


@dataclass(frozen=True)
class IrregularityParams:
    """Rail profile: ``kind`` (sinusoidal | random | profile | none); the sinusoidal rough
    zone's start x_r0 [m], length L_r [m] and whether it ends at a zero of the sine; the
    random and measured profiles' keys; local defects and wheel flats (tuples of dataclasses,
    in the order given)."""

    kind: str
    rough_start: float
    rough_length: float
    end_at_zero_crossing: bool
    random: RandomIrregularityParams
    profile: ProfileIrregularityParams
    defects: tuple[DippedJointParams | DipParams, ...] = ()
    wheel_flats: tuple[WheelFlatParams, ...] = ()


@dataclass(frozen=True)
class ScenarioParams:
    """Run definition: ``run_out`` [m] past the rough zone, ``gravity`` [m/s^2]."""

    run_out: float
    gravity: float


@dataclass(frozen=True)
class SolverParams:
    """Newmark / Newton-Raphson settings (time_step [s]; tolerance relative to P0), whether
    inputs beyond the resolution limits run anyway, and the largest number of steps and of
    rail-DOF steps a run may take (docs/limits.md)."""

    time_step: float
    newmark_alpha: float
    newmark_delta: float
    tolerance: float
    max_iterations: int
    mode: str
    reinjection_interval: float
    allow_unresolved: bool
    max_steps: int
    max_dof_steps: float


@dataclass(frozen=True)
class OutputParams:
    """Stored output: sample interval [s] (None = every step), snapshot times [s], spacing [m],
    and the largest estimated memory of a run's stored output [MiB] (docs/limits.md)."""

    sample_interval: float | None
    snapshot_times: tuple[float, ...]
    snapshot_spacing: float
    max_memory_mb: float
    observation_points: tuple[float, ...] = ()
    #: the time histories stored (None: all; the DAF and extremes are always kept)
    variables: tuple[str, ...] | None = None


@dataclass(frozen=True)
class TrainParams:
    """The train: ``cars`` [1], ``car_length`` between car centres [m], per-car vehicle data
    ``vehicles`` (empty: every car is the ``vehicle`` section; else one full
    :class:`VehicleParams` per car, the section's values overridden by the car's entry) and the
    whole train's window length [m] (None: automatic)."""

    cars: int = 1
    car_length: float = 25.0
    vehicles: tuple[VehicleParams, ...] = ()
    window_length: float | None = None


@dataclass(frozen=True)
class SoilLayerParams:
    """One soil layer (``thickness`` [m], None for the half-space), its wave speeds C_s, C_p
    [m/s], density [kg/m^3] and hysteretic damping ratio [1] (docs/soil.md)."""

    thickness: float | None
    shear_wave_speed: float
    compression_wave_speed: float
    density: float
    damping_ratio: float


@dataclass(frozen=True)
class SoilParams:
    """The layered soil (top first, the half-space last), the width of the strip the track
    loads [m] and the track's mass per length above the soil, both rails [kg/m]."""

    layers: tuple[SoilLayerParams, ...] = (SoilLayerParams(None, 250.0, 500.0, 1900.0, 0.03),)
    track_width: float = 3.0
    track_mass_per_length: float = 2190.3


@dataclass(frozen=True)
class ReceiverParams:
    """A receiver on the ground surface: ``x`` along the track, ``y`` >= 0 from the
    centreline [m]."""

    x: float
    y: float


@dataclass(frozen=True)
class SourceZoneParams:
    """The stretch ``[start, end]`` [m] whose sleepers or bays are the ground's sources."""

    start: float
    end: float


@dataclass(frozen=True)
class GroundParams:
    """Receivers, the source zone (None: automatic), the largest speed as a fraction of the
    soil's lowest wave speed, and the vibration criterion [VdB] (docs/ground_vibration.md)."""

    receivers: tuple[ReceiverParams, ...] = ()
    source_zone: SourceZoneParams | None = None
    max_speed_ratio: float = 0.4
    criterion_vdb: float = 72.0


class AxesMapping(dict):
    """The ``study.axes`` mapping (dotted key -> tuple of values), hashable like the dataclasses."""

    def __hash__(self) -> int:  # type: ignore[override]
        return hash(tuple(self.items()))


@dataclass(frozen=True)
class StudyParams:
    """Study grid (km/h, m, mm), its name and extra axes (dotted config keys), and how it is run."""

    speeds_kmh: tuple[float, ...]
    wavelengths_m: tuple[float, ...]
    amplitudes_mm: tuple[float, ...]
    batch_size: int
    repro_sample: int
    name: str | None = None
    axes: AxesMapping = dataclasses.field(default_factory=AxesMapping)

    def __post_init__(self) -> None:
        axes = AxesMapping({str(k): tuple(v) for k, v in dict(self.axes or {}).items()})
        object.__setattr__(self, "axes", axes)
