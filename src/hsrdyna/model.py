"""One study case put together: vehicle, rail mesh and matrices, contact, irregularity, run.

:func:`build_model` turns a validated :class:`~hsrdyna.config.Config` and the three study
parameters into a :class:`Model` that the equilibrium solver and the integrators consume. It
holds no state that changes during a run.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

from .config import Config, ConfigError
from .contact import hertz_constant
from .irregularity import Irregularity, from_params
from .limits import (
    UnresolvedInputWarning,
    case_values,
    check_excitation_crossed,
    check_physical_case,
    check_run_size,
    estimate_run_size,
    resolution_problems,
)
from .track import Mesh, TrackMatrices, assemble, uniform_mesh, window_mesh
from .train import Train, train_layout
from .units import kmh_to_m_per_s
from .vehicle import HalfVehicle, half_vehicle

__all__ = [
    "Model",
    "CheckedCase",
    "build_model",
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
    speed_kmh, wavelength_m, amplitude_mm : float
        The study parameters in their study units.
    vehicle : HalfVehicle
    irregularity : Irregularity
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
    """

    config: Config
    speed: float
    speed_kmh: float
    wavelength_m: float
    amplitude_mm: float
    vehicle: HalfVehicle
    irregularity: Irregularity
    hertz_constant: float
    mesh: Mesh
    track: TrackMatrices
    time_step: float
    n_steps: int
    end_position: float
    warnings: tuple[str, ...] = ()
    train: Train | None = None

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
    is not a number here), see :func:`hsrdyna.limits.case_values`."""
    case_values(speed_kmh, wavelength_m, amplitude_mm)


@dataclass(frozen=True)
class CheckedCase:
    """A case that passed every check of docs/limits.md (what :func:`check_model` returns).

    Attributes
    ----------
    speed_kmh, wavelength_m, amplitude_mm : float
        The case, as floats.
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
    wavelength_m: float
    amplitude_mm: float
    vehicle: HalfVehicle
    irregularity: Irregularity
    end_position: float
    n_steps: int
    warnings: tuple[str, ...]
    train: Train | None = None


def check_model(
    cfg: Config,
    speed_kmh: float,
    wavelength_m: float,
    amplitude_mm: float,
    *,
    warn: bool = True,
) -> CheckedCase:
    """Every check :func:`build_model` makes, without building the mesh or the matrices.

    Cheap (well under a millisecond a case): a study can check each case of its grid before
    any job runs. The checks, in order: argument types and ranges, speed below the critical
    speed, the rough zone (``irregularity.*``) crossed by every wheel, the end of the run, the
    resolution limits (refused unless ``solver.allow_unresolved``), ``solver.max_steps`` and
    ``output.max_memory_mb`` (see :mod:`hsrdyna.limits` and docs/limits.md).

    Parameters
    ----------
    cfg : Config
    speed_kmh, wavelength_m, amplitude_mm : float
        The case [km/h, m, mm].
    warn : bool
        Issue an :class:`~hsrdyna.limits.UnresolvedInputWarning` per waived limit.

    Raises
    ------
    hsrdyna.ConfigError
        Naming the key, the value and the limit (a ``ConfigTypeError`` for wrong types).
    """
    if not isinstance(cfg, Config):
        from .config import ConfigTypeError

        raise ConfigTypeError(f"expected a hsrdyna.Config, got {type(cfg).__name__}")
    speed_kmh, wavelength_m, amplitude_mm = check_physical_case(
        cfg, speed_kmh, wavelength_m, amplitude_mm
    )
    speed = kmh_to_m_per_s(speed_kmh)
    vehicle = half_vehicle(cfg.vehicle, cfg.scenario.gravity)
    try:
        irr = from_params(cfg.irregularity, wavelength_m, amplitude_mm)
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    train = train_layout(cfg, vehicle)
    d = train.wheel_offsets
    check_excitation_crossed(irr.extent, d, amplitude_mm)
    # the run ends when the trailing wheel is scenario.run_out past the end of the rough zone
    end_position = irr.extent[1] + cfg.scenario.run_out - d.min()
    if end_position <= 0:
        raise ConfigError(
            f"irregularity.rough_start = {cfg.irregularity.rough_start:g} m + rough_length = "
            f"{irr.extent[1] - irr.extent[0]:g} m + scenario.run_out = {cfg.scenario.run_out:g}"
            f" m put the end of the run behind its start (the car centre would end at "
            f"{end_position:.3g} m, the trailing wheel starts at x = {d.min():g} m)"
        )
    n_steps = math.ceil(end_position / speed / cfg.solver.time_step - 1e-9)
    check_observation_points(cfg, d, end_position)
    problems = resolution_problems(cfg, speed_kmh, wavelength_m)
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
    check_run_size(cfg, estimate_run_size(cfg, speed_kmh, d, n_steps), speed_kmh, end_position)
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
    )


def build_model(cfg: Config, speed_kmh: float, wavelength_m: float, amplitude_mm: float) -> Model:
    """Assemble the model of one case, after every check of :func:`check_model`.

    Parameters
    ----------
    cfg : Config
        Validated configuration.
    speed_kmh : float
        Train speed [km/h], > 0.
    wavelength_m : float
        Irregularity wavelength [m], > 0.
    amplitude_mm : float
        Irregularity amplitude [mm], >= 0.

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
    if cfg.solver.mode == "window" and train.n_cars == 1 and cfg.train.window_length is None:
        mesh = window_mesh(m, d, cfg.solver.reinjection_interval)
    elif cfg.solver.mode == "window":
        mesh = window_mesh(
            m, d, cfg.solver.reinjection_interval, train.window_length, train.window_centre
        )
    else:
        x0 = d.min() - m.end_margin
        x1 = n_steps * dt * speed + d.max() + m.end_margin
        mesh = uniform_mesh(x0, x1, m.fine_element_size)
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
        track=assemble(mesh, rail, foundation),
        time_step=dt,
        n_steps=n_steps,
        end_position=case.end_position,
        warnings=case.warnings,
        train=train,
    )


def check_observation_points(cfg: Config, wheel_offsets, end_position: float) -> None:
    """Refuse observation points outside the run or given twice, and on discrete track.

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
    support = getattr(cfg.track, "support", "continuous")
    if support != "continuous":
        problems.append(
            f"config key 'output.observation_points' with track.support = {support!r}: the "
            "ground force of discrete track (the nearest sleeper's subgrade force) is not yet "
            "implemented; observation points need continuous track for now"
        )
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def run_length(
    cfg: Config, speed_kmh: float, wavelength_m: float, amplitude_mm: float
) -> tuple[float, int]:
    """Length of the run of one case, as :func:`build_model` computes it (without the mesh).

    The run ends when the trailing wheel is ``scenario.run_out`` past the end of the rough
    zone used (``irregularity.end_at_zero_crossing`` included). Cheap (the checks of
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
