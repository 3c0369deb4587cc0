"""One study case put together: vehicle, rail mesh and matrices, contact, irregularity, run.

:func:`build_model` turns a validated :class:`~hsrdyna.config.loader.Config` and the three study
parameters into a :class:`Model` that the equilibrium solver and the integrators consume. It
holds no state that changes during a run.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

from hsrdyna.config.loader import Config
from hsrdyna.errors import ConfigError
from hsrdyna.model.excitation import case_excitation
from hsrdyna.model.ground import check_receiver_size, source_positions, speed_ratio_problem
from hsrdyna.model.limits import (
    UnresolvedInputWarning,
    case_values,
    check_physical_case,
    check_run_size,
    estimate_run_size,
    resolution_problems,
)
from hsrdyna.physics.contact import hertz_constant
from hsrdyna.physics.irregularity import Irregularity
from hsrdyna.physics.supports import (
    TrackLayout,
    assemble_track,
    discrete_fixed_mesh,
    discrete_window_mesh,
    rail_layout,
)
from hsrdyna.physics.track import Mesh, TrackMatrices, assemble, uniform_mesh, window_mesh
from hsrdyna.physics.train import Train, train_layout
from hsrdyna.physics.vehicle import HalfVehicle, half_vehicle
from hsrdyna.units import kmh_to_m_per_s

__all__ = [
    "Model",
    "CheckedCase",
    "build_model",
    "case_parameters",
    "check_model",
    "check_case",
    "run_length",
    "check_observation_points",
]


@dataclass(frozen=True)
class Model:
    """Everything one case needs.

    Attributes
    ----------
    config : Config
    speed : float
        Train speed V [m/s].
    speed_kmh : float
        Train speed [km/h].
    wavelength_m, amplitude_mm : float or None
        The sinusoid's wavelength [m] and amplitude [mm]; None for the other
        ``irregularity.kind`` values.
    vehicle : HalfVehicle
    irregularity : Irregularity
        The profile the integrator samples at the wheels (eta [m] of x [m]; a
        :class:`~hsrdyna.physics.irregularity.WheelProfiles`, wheel as last axis, with wheel flats).
    hertz_constant : float
        K_H [N/m^1.5].
    mesh : Mesh
        Rail mesh at t = 0 (mode window: the window's pattern, shifted during the run).
    track : TrackMatrices
        Banded rail matrices on ``mesh`` (identical for every shift of a window).
    time_step : float
        dt [s].
    n_steps : int
        Number of time steps; the run ends at ``n_steps * time_step`` s.
    end_position : float
        Car-centre position at the end of the run [m].
    warnings : tuple of str
        Resolution limits this case breaks, run anyway because ``solver.allow_unresolved``
        is true (docs/limits.md); empty for a resolved case. Stored in the case file's
        ``warnings`` attribute.
    layout : TrackLayout or None
        Where each track DOF is (rail, sleeper, ballast); None for the rail alone (continuous
        track: node p's DOFs at 2p, 2p + 1). See :mod:`hsrdyna.physics.supports`.
    source_x : tuple of float
        Positions of the ground's sources [m] (empty without receivers): recorded as extra
        observation points after ``output.observation_points`` (:mod:`hsrdyna.model.ground`).
    """

    config: Config
    speed: float
    speed_kmh: float
    wavelength_m: float | None
    amplitude_mm: float | None
    vehicle: HalfVehicle
    irregularity: Irregularity
    hertz_constant: float
    mesh: Mesh
    track: TrackMatrices
    time_step: float
    n_steps: int
    end_position: float
    warnings: tuple[str, ...] = ()
    layout: TrackLayout | None = None
    train: Train | None = None
    source_x: tuple[float, ...] = ()

    @property
    def track_layout(self) -> TrackLayout:
        """The DOF layout of the track (the rail-only layout when ``layout`` is None)."""
        return rail_layout(self.mesh.n_nodes) if self.layout is None else self.layout

    @property
    def window(self) -> bool:
        """True when the mesh travels with the train."""
        return self.config.solver.mode == "window"

    @property
    def duration(self) -> float:
        """Simulated time [s]."""
        return self.n_steps * self.time_step


def check_case(speed_kmh: float, wavelength_m: float, amplitude_mm: float) -> None:
    """Refuse a case parameter that is not a finite real number in range (a bool or a string
    is not a number here), see :func:`hsrdyna.model.limits.case_values`."""
    case_values(speed_kmh, wavelength_m, amplitude_mm)


@dataclass(frozen=True)
class CheckedCase:
    """A case that passed every check of docs/limits.md (what :func:`check_model` returns).

    Attributes
    ----------
    speed_kmh : float
        The speed [km/h], as a float.
    wavelength_m, amplitude_mm : float or None
        The sinusoid [m, mm] as floats; None for the other irregularity kinds.
    vehicle : HalfVehicle
    irregularity : Irregularity
    end_position : float
        Car-centre position at the end of the run [m].
    n_steps : int
        Time steps of the run.
    warnings : tuple of str
        Resolution limits broken and waived by ``solver.allow_unresolved`` (else empty).
    """

    speed_kmh: float
    wavelength_m: float | None
    amplitude_mm: float | None
    vehicle: HalfVehicle
    irregularity: Irregularity
    end_position: float
    n_steps: int
    warnings: tuple[str, ...]
    train: Train | None = None
    source_x: tuple[float, ...] = ()


def case_parameters(
    cfg: Config, speed_kmh: object, wavelength_m: object = None, amplitude_mm: object = None
) -> tuple[float, float | None, float | None]:
    """The case parameters checked for the configured ``irregularity.kind``.

    ``sinusoidal`` needs ``wavelength_m`` [m] and ``amplitude_mm`` [mm] (as before); the other
    kinds take their profile from the configuration and refuse them (a value given there
    would silently do nothing). The speed must be a finite number below the critical speed
    (:func:`hsrdyna.model.limits.check_physical_case`).

    Returns
    -------
    tuple
        ``(speed_kmh, wavelength_m, amplitude_mm)`` as floats (None for the other kinds).
    """
    kind = cfg.irregularity.kind if isinstance(cfg, Config) else None
    if kind == "sinusoidal":
        pairs = (("wavelength_m", wavelength_m), ("amplitude_mm", amplitude_mm))
        missing = [n for n, v in pairs if v is None]
        if missing:
            raise ConfigError(
                f"{' and '.join(missing)} missing: irregularity.kind = 'sinusoidal' needs the "
                "sinusoid's wavelength_m [m] and amplitude_mm [mm] (or set irregularity.kind "
                "to random, profile or none)"
            )
        return check_physical_case(cfg, speed_kmh, wavelength_m, amplitude_mm)
    pairs = (("wavelength_m", wavelength_m), ("amplitude_mm", amplitude_mm))
    given = [f"{n} = {v!r}" for n, v in pairs if v is not None]
    if given and kind is not None:
        raise ConfigError(
            f"{', '.join(given)}: only irregularity.kind = 'sinusoidal' takes a wavelength and "
            f"an amplitude; irregularity.kind = {kind!r} takes its profile from the "
            "configuration (irregularity.random, .profile, .defects, .wheel_flats): leave "
            "them out (None)"
        )
    # only the speed is a case parameter here; 1 m and 0 mm stand in for the absent sinusoid
    return check_physical_case(cfg, speed_kmh, 1.0, 0.0)[0], None, None


def check_model(
    cfg: Config,
    speed_kmh: float,
    wavelength_m: float | None = None,
    amplitude_mm: float | None = None,
    *,
    warn: bool = True,
) -> CheckedCase:
    """Every check :func:`build_model` makes, without building the mesh or the matrices.

    Cheap (well under a millisecond a case for the sinusoid; a random profile computes its
    harmonic grid, a measured one reads its file): a study can check each case of its grid
    before any job runs. The checks, in order: argument types and ranges
    (:func:`case_parameters`), speed below the critical speed, the profile of
    ``irregularity.*`` (built and checked by :func:`hsrdyna.model.excitation.case_excitation`:
    crossed by every wheel, defects and flats inside the run), the end of the run, the
    resolution limits (refused unless ``solver.allow_unresolved``), ``solver.max_steps`` and
    ``output.max_memory_mb`` (see :mod:`hsrdyna.model.limits` and docs/limits.md).

    Parameters
    ----------
    cfg : Config
    speed_kmh : float
        Train speed [km/h].
    wavelength_m, amplitude_mm : float or None
        The sinusoid [m, mm]: required for ``irregularity.kind: sinusoidal``, refused (must
        be None) for the other kinds.
    warn : bool
        Issue an :class:`~hsrdyna.model.limits.UnresolvedInputWarning` per waived limit.

    Raises
    ------
    hsrdyna.ConfigError
        Naming the key, the value and the limit (a ``ConfigTypeError`` for wrong types).
    """
    if not isinstance(cfg, Config):
        from hsrdyna.errors import ConfigTypeError

        raise ConfigTypeError(f"expected a hsrdyna.Config, got {type(cfg).__name__}")
    speed_kmh, wavelength_m, amplitude_mm = case_parameters(
        cfg, speed_kmh, wavelength_m, amplitude_mm
    )
    speed = kmh_to_m_per_s(speed_kmh)
    vehicle = half_vehicle(cfg.vehicle, cfg.scenario.gravity)
    train = train_layout(cfg, vehicle)
    d = train.wheel_offsets
    excitation = case_excitation(cfg, d, wavelength_m, amplitude_mm)
    irr = excitation.irregularity
    # the run ends when the trailing wheel is scenario.run_out past the last excitation
    end_position = excitation.end_position
    for i, sec in enumerate(cfg.track.sections):
        if sec.end <= d.min():
            raise ConfigError(
                f"config key 'track.sections[{i}]' = [{sec.start:g}, {sec.end:g}) m lies "
                f"outside the run: it ends behind the trailing wheel's start at x = "
                f"{d.min():g} m"
            )
    if end_position <= 0 and cfg.irregularity.kind == "sinusoidal":
        raise ConfigError(
            f"irregularity.rough_start = {cfg.irregularity.rough_start:g} m + rough_length = "
            f"{irr.extent[1] - irr.extent[0]:g} m + scenario.run_out = {cfg.scenario.run_out:g}"
            f" m put the end of the run behind its start (the car centre would end at "
            f"{end_position:.3g} m, the trailing wheel starts at x = {d.min():g} m)"
        )
    if end_position <= 0:
        raise ConfigError(
            f"the excitation of irregularity.kind = {cfg.irregularity.kind!r} (with no "
            f"excitation: irregularity.rough_start = {cfg.irregularity.rough_start:g} m + "
            f"rough_length = {cfg.irregularity.rough_length:g} m) + scenario.run_out = "
            f"{cfg.scenario.run_out:g} m put the end of the run behind its start (the car "
            f"centre would end at {end_position:.3g} m, the trailing wheel starts at x = "
            f"{d.min():g} m)"
        )
    n_steps = math.ceil(end_position / speed / cfg.solver.time_step - 1e-9)
    check_observation_points(cfg, d, end_position)
    length_name = (
        "wavelength_m" if cfg.irregularity.kind == "sinusoidal" else "shortest excitation length"
    )
    problems = resolution_problems(cfg, speed_kmh, excitation.shortest_length, length_name)
    ground_problem = speed_ratio_problem(cfg, speed)
    if ground_problem:
        problems = [*problems, ground_problem]
    source_x = source_positions(cfg, d, end_position)
    if problems and not cfg.solver.allow_unresolved:
        raise ConfigError(
            "unresolved case (limits and the studies behind them: docs/limits.md; "
            "solver.allow_unresolved: true runs it anyway):\n  " + "\n  ".join(problems)
        )
    if warn:
        for text in problems:
            warnings.warn(
                f"running an unresolved case (solver.allow_unresolved): {text}",
                UnresolvedInputWarning,
                stacklevel=3,
            )
    size = estimate_run_size(cfg, speed_kmh, d, n_steps)
    check_run_size(cfg, size, speed_kmh, end_position)
    check_receiver_size(cfg, source_x.size, size.n_samples)
    return CheckedCase(
        speed_kmh=speed_kmh,
        wavelength_m=wavelength_m,
        amplitude_mm=amplitude_mm,
        vehicle=vehicle,
        irregularity=irr,
        end_position=float(end_position),
        n_steps=n_steps,
        warnings=tuple(problems),
        train=train,
        source_x=tuple(float(x) for x in source_x),
    )


def build_model(
    cfg: Config,
    speed_kmh: float,
    wavelength_m: float | None = None,
    amplitude_mm: float | None = None,
) -> Model:
    """Assemble the model of one case, after every check of :func:`check_model`.

    Parameters
    ----------
    cfg : Config
        Validated configuration.
    speed_kmh : float
        Train speed [km/h], > 0.
    wavelength_m : float or None
        Irregularity wavelength [m], > 0: ``irregularity.kind: sinusoidal`` only (else None).
    amplitude_mm : float or None
        Irregularity amplitude [mm], >= 0: ``irregularity.kind: sinusoidal`` only (else None).

    Raises
    ------
    hsrdyna.ConfigError
        For a case refused by :func:`check_model`; nothing has been allocated then.
    """
    case = check_model(cfg, speed_kmh, wavelength_m, amplitude_mm)
    speed = kmh_to_m_per_s(case.speed_kmh)
    rail, foundation = cfg.track.rail, cfg.track.foundation
    vehicle, irr, n_steps = case.vehicle, case.irregularity, case.n_steps
    train = case.train
    d = train.wheel_offsets
    dt = cfg.solver.time_step
    m = cfg.track.mesh
    layout = None
    discrete = cfg.track.support == "discrete"
    single = train.n_cars == 1 and cfg.train.window_length is None
    if cfg.solver.mode == "window" and discrete:
        shift = cfg.solver.reinjection_interval
        if single:
            mesh = discrete_window_mesh(m, cfg.track.sleepers, d, shift)
        else:
            mesh = discrete_window_mesh(
                m, cfg.track.sleepers, d, shift, train.window_length, train.window_centre
            )
    elif cfg.solver.mode == "window" and single:
        mesh = window_mesh(m, d, cfg.solver.reinjection_interval)
    elif cfg.solver.mode == "window":
        mesh = window_mesh(
            m, d, cfg.solver.reinjection_interval, train.window_length, train.window_centre
        )
    else:
        x0 = d.min() - m.end_margin
        x1 = n_steps * dt * speed + d.max() + m.end_margin
        if discrete:
            mesh = discrete_fixed_mesh(x0, x1, m.fine_element_size, cfg.track.sleepers)
        else:
            mesh = uniform_mesh(x0, x1, m.fine_element_size)
    if discrete or cfg.track.sections:
        track, layout = assemble_track(mesh, cfg.track)
    else:
        track = assemble(mesh, rail, foundation)
    return Model(
        config=cfg,
        speed=speed,
        speed_kmh=case.speed_kmh,
        wavelength_m=case.wavelength_m,
        amplitude_mm=case.amplitude_mm,
        vehicle=vehicle,
        irregularity=irr,
        hertz_constant=hertz_constant(cfg.contact.hertz_constant, cfg.vehicle.wheel_radius),
        mesh=mesh,
        track=track,
        time_step=dt,
        n_steps=n_steps,
        end_position=case.end_position,
        warnings=case.warnings,
        layout=layout,
        train=train,
        source_x=case.source_x,
    )


def check_observation_points(cfg: Config, wheel_offsets, end_position: float) -> None:
    """Refuse observation points outside the run or given twice (on either kind of track).

    The run covers the track from ``track.mesh.end_margin`` behind the trailing wheel at
    t = 0 to as far ahead of the leading wheel at the end (``end_position`` is the reference
    point's, car 1's centre): the rail the run computes in either mode.
    """
    pts = cfg.output.observation_points
    if not pts:
        return
    margin = cfg.track.mesh.end_margin
    lo = float(min(wheel_offsets)) - margin
    hi = float(end_position + max(wheel_offsets)) + margin
    problems = []
    seen: set[float] = set()
    for i, x in enumerate(pts):
        if not lo <= x <= hi:
            problems.append(
                f"config key 'output.observation_points.{i}' = {x:g}: outside the run; the "
                f"train covers x = {lo:.4g} .. {hi:.4g} m (trailing wheel at t = 0 to leading "
                f"wheel at the end)"
            )
        if x in seen:
            problems.append(
                f"config key 'output.observation_points.{i}' = {x:g}: given twice; each point "
                f"must appear once"
            )
        seen.add(x)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def run_length(
    cfg: Config,
    speed_kmh: float,
    wavelength_m: float | None = None,
    amplitude_mm: float | None = None,
) -> tuple[float, int]:
    """Length of the run of one case, as :func:`build_model` computes it (without the mesh).

    The run ends when the trailing wheel is ``scenario.run_out`` past the last excitation
    (the rough zone used, ``irregularity.end_at_zero_crossing`` included; the random zone, a
    measured profile, the last defect; wheel flats: :mod:`hsrdyna.model.excitation`). Cheap
    (the checks of
    :func:`check_model`, no matrices), so the workflow can call it for every case when it
    plans the jobs.

    Returns
    -------
    end_position : float
        Car-centre position at the end of the run [m].
    n_steps : int
        Number of time steps of ``solver.time_step`` [s].
    """
    case = check_model(cfg, speed_kmh, wavelength_m, amplitude_mm, warn=False)
    return case.end_position, case.n_steps
