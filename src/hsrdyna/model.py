"""One study case put together: vehicle, rail mesh and matrices, contact, irregularity, run.

:func:`build_model` turns a validated :class:`~hsrdyna.config.Config` and the three study
parameters into a :class:`Model` that the equilibrium solver and the integrators consume. It
holds no state that changes during a run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .config import Config, ConfigError
from .contact import hertz_constant
from .irregularity import Irregularity, from_params
from .track import Mesh, TrackMatrices, assemble, uniform_mesh, window_mesh
from .units import kmh_to_m_per_s
from .vehicle import HalfVehicle, half_vehicle, wheel_offsets

__all__ = ["Model", "CheckedCase", "build_model", "check_case", "check_model", "run_length"]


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

    @property
    def window(self) -> bool:
        """True when the mesh travels with the train."""
        return self.config.solver.mode == "window"

    @property
    def duration(self) -> float:
        """Simulated time [s]."""
        return self.n_steps * self.time_step


def check_case(speed_kmh: float, wavelength_m: float, amplitude_mm: float) -> None:
    """Refuse a non-finite or out-of-range case parameter with a clear message."""
    for name, value, allowed in (
        ("speed_kmh", speed_kmh, "a finite number > 0 [km/h]"),
        ("wavelength_m", wavelength_m, "a finite number > 0 [m]"),
        ("amplitude_mm", amplitude_mm, "a finite number >= 0 [mm]"),
    ):
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ConfigError(f"{name} = {value!r}: must be {allowed}") from None
        ok = math.isfinite(v) and (v >= 0 if name == "amplitude_mm" else v > 0)
        if not ok:
            raise ConfigError(f"{name} = {value!r}: must be {allowed}")


@dataclass(frozen=True)
class CheckedCase:
    """A case that passed the checks of :func:`check_model`: its number of time steps."""

    n_steps: int


def check_model(
    cfg: Config, speed_kmh: float, wavelength_m: float, amplitude_mm: float, *, warn: bool = True
) -> CheckedCase:
    """Refuse a case the model cannot compute, without building it (what ``build_model`` checks
    first); cheap enough to check every case of a study before any runs. ``warn`` is accepted
    for the interface of the later checks (limits that may be waived with a warning).

    Raises
    ------
    ConfigError
        Naming the key or case parameter, the value and what is allowed.
    """
    check_case(speed_kmh, wavelength_m, amplitude_mm)
    rail, foundation = cfg.track.rail, cfg.track.foundation
    v_cr = (4 * foundation.stiffness * rail.bending_stiffness / rail.mass_per_length**2) ** 0.25
    if float(speed_kmh) / 3.6 >= v_cr:
        raise ConfigError(
            f"speed_kmh = {speed_kmh}: must be below the track's critical speed "
            f"{v_cr * 3.6:.0f} km/h (the window model assumes sub-critical motion)"
        )
    return CheckedCase(run_length(cfg, speed_kmh, wavelength_m, amplitude_mm)[1])


def build_model(cfg: Config, speed_kmh: float, wavelength_m: float, amplitude_mm: float) -> Model:
    """Assemble the model of one case.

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
    """
    check_model(cfg, speed_kmh, wavelength_m, amplitude_mm)
    speed = float(speed_kmh) / 3.6
    rail, foundation = cfg.track.rail, cfg.track.foundation
    vehicle = half_vehicle(cfg.vehicle, cfg.scenario.gravity)
    irr = _irregularity(cfg, wavelength_m, amplitude_mm)
    d = vehicle.wheel_offsets
    end_position, n_steps = _run_length(cfg, irr, d, speed)
    dt = cfg.solver.time_step
    m = cfg.track.mesh
    if cfg.solver.mode == "window":
        mesh = window_mesh(m, d, cfg.solver.reinjection_interval)
    else:
        x0 = d.min() - m.end_margin
        x1 = n_steps * dt * speed + d.max() + m.end_margin
        mesh = uniform_mesh(x0, x1, m.fine_element_size)
    return Model(
        config=cfg,
        speed=speed,
        speed_kmh=float(speed_kmh),
        wavelength_m=float(wavelength_m),
        amplitude_mm=float(amplitude_mm),
        vehicle=vehicle,
        irregularity=irr,
        hertz_constant=hertz_constant(cfg.contact.hertz_constant, cfg.vehicle.wheel_radius),
        mesh=mesh,
        track=assemble(mesh, rail, foundation),
        time_step=dt,
        n_steps=n_steps,
        end_position=float(end_position),
    )


def _irregularity(cfg: Config, wavelength_m: float, amplitude_mm: float) -> Irregularity:
    try:
        return from_params(cfg.irregularity, float(wavelength_m), float(amplitude_mm))
    except ValueError as exc:
        raise ConfigError(str(exc)) from None


def _run_length(
    cfg: Config, irr: Irregularity, offsets: np.ndarray, speed: float
) -> tuple[float, int]:
    # the run ends when the trailing wheel is scenario.run_out past the end of the rough zone
    end_position = irr.extent[1] + cfg.scenario.run_out - offsets.min()
    if end_position <= 0:
        raise ConfigError(
            "irregularity.rough_start + rough_length + scenario.run_out put the end of the run "
            f"behind the start (car centre would end at {end_position:.3g} m)"
        )
    n_steps = math.ceil(end_position / speed / cfg.solver.time_step - 1e-9)
    return float(end_position), n_steps


def run_length(
    cfg: Config, speed_kmh: float, wavelength_m: float, amplitude_mm: float
) -> tuple[float, int]:
    """Length of the run of one case, as :func:`build_model` computes it (without the mesh).

    The run ends when the trailing wheel is ``scenario.run_out`` past the end of the rough
    zone used (``irregularity.end_at_zero_crossing`` included). Cheap: no matrices are built,
    so the workflow can call it for every case when it plans the jobs.

    Parameters
    ----------
    cfg : Config
        Validated configuration.
    speed_kmh, wavelength_m, amplitude_mm : float
        The case [km/h], [m], [mm].

    Returns
    -------
    end_position : float
        Car-centre position at the end of the run [m].
    n_steps : int
        Number of time steps of ``solver.time_step`` [s].
    """
    check_case(speed_kmh, wavelength_m, amplitude_mm)
    irr = _irregularity(cfg, wavelength_m, amplitude_mm)
    return _run_length(cfg, irr, wheel_offsets(cfg.vehicle), kmh_to_m_per_s(float(speed_kmh)))
