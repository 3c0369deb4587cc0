"""What one case can compute: the checks run before any work is done (docs/limits.md).

Four kinds of limit, each refused with a :class:`~hsrdyna.errors.ConfigError` that names the
dotted key, its value and the limit:

* **physical** (:func:`check_physical_case`, shared by the time integrator's
  :func:`hsrdyna.model.build.build_model` and the steady state's
  :func:`hsrdyna.steady.coupled.linear_steady_state`): finite case values in range, a speed
  below the track's critical speed;
* **excitation** (:func:`check_excitation_crossed`): every wheel crosses the whole rough zone;
* **resolution** (:func:`resolution_problems`): enough time steps per period, fine elements
  per wavelength and mesh clearance around the wheels; the limits come from the convergence
  studies of ``benchmarks/limits_study.py``. ``solver.allow_unresolved: true`` runs such a
  case anyway, with an :class:`UnresolvedInputWarning` that is also stored in the case file;
* **size** (:func:`check_run_size`): the number of steps (``solver.max_steps``), the work
  (steps x rail DOFs, ``solver.max_dof_steps``) and the estimated memory
  (``output.max_memory_mb``), checked before anything is allocated.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.errors import ConfigError, ConfigTypeError
from hsrdyna.physics.contact import hertz_constant, linearised_stiffness
from hsrdyna.physics.timoshenko import bending_wavenumber, dispersion_frequencies
from hsrdyna.physics.track import timoshenko_rail
from hsrdyna.physics.vehicle import WHEEL_DOFS, half_vehicle
from hsrdyna.units import KMH_PER_M_PER_S

__all__ = [
    "run_end_source",
    "MIN_STEPS_PER_PERIOD",
    "MIN_ELEMENTS_PER_WAVELENGTH",
    "MIN_END_CLEARANCE",
    "MIN_FINE_ZONE_MARGIN",
    "BYTES_PER_SAMPLE",
    "bytes_per_sample",
    "BYTES_PER_RAIL_DOF",
    "UnresolvedInputWarning",
    "RunSize",
    "case_values",
    "critical_speed_kmh",
    "check_physical_case",
    "check_excitation_crossed",
    "hertz_period",
    "rail_wavelength",
    "resolution_problems",
    "estimate_run_size",
    "check_run_size",
]

#: time steps per shortest period min(lambda / V, T_H) (docs/limits.md, study ``dt``): below
#: 20 the worst DAF is off by 24-51 %; at 20 or more by at most 6.4 % (80 or more: 0.6 %)
MIN_STEPS_PER_PERIOD = 20.0
#: fine elements per rail bending wavelength at the excitation frequency (study ``h``): below
#: 5 the DAF is off by 6-105 %; at 5 or more by at most 3.6 % (7 or more: 0.6 %). The
#: irregularity's own wavelength does not limit the mesh (it is sampled exactly at the wheels)
MIN_ELEMENTS_PER_WAVELENGTH = 5.0
#: clearance between an outer wheel and a window end in mode window [m] (study ``margin``;
#: in mode fixed the mesh ends are behind the train at the start and ahead of it only at the
#: end of the run, and even 0.25 m changes no DAF by more than 0.03 %)
MIN_END_CLEARANCE = 8.0
#: fine-zone margin beyond the outer wheels in mode window when the coarse elements do not
#: resolve the rail's static bending wavelength 2 pi / beta with MIN_ELEMENTS_PER_WAVELENGTH
#: elements [m] (study ``coarse``: below 8 m, coarse elements of 2-8 m change the DAF by up to
#: 6.2 %; at 8 m or more by at most 0.28 %; coarse elements of 1 m by at most 0.55 % even
#: without a fine-zone margin)
MIN_FINE_ZONE_MARGIN = 8.0
#: stored bytes per time-history sample of one car without observation points: time, 4 wheels
#: x 4 variables, the car body's and the 2 bogies' accelerations, float64 (20 doubles);
#: :func:`bytes_per_sample` counts every wheel, car and observation point
BYTES_PER_SAMPLE = 8 * (1 + 4 * 4 + 3)
#: bytes per rail DOF during a run: banded M, C, K (3 x 4), their factor and diagonals (12),
#: the Newmark state and work arrays (8) and the kernel's contact columns (4 x 4)
BYTES_PER_RAIL_DOF = 8 * (12 + 12 + 8 + 16)


class UnresolvedInputWarning(UserWarning):
    """A case beyond a resolution limit runs because ``solver.allow_unresolved`` is true."""


def case_values(
    speed_kmh: object, wavelength_m: object, amplitude_mm: object
) -> tuple[float, float, float]:
    """The three case parameters as floats, refused unless each is a finite real number in
    range: ``speed_kmh > 0`` [km/h], ``wavelength_m > 0`` [m], ``amplitude_mm >= 0`` [mm].

    Python and numpy integers and floats are accepted; ``bool``, strings and arrays are not.

    Raises
    ------
    hsrdyna.errors.ConfigTypeError
        For a value that is not a real number (also a ``TypeError``).
    hsrdyna.ConfigError
        For a non-finite or out-of-range value.
    """
    out = []
    for name, value, allowed, positive in (
        ("speed_kmh", speed_kmh, "a finite number > 0 [km/h]", True),
        ("wavelength_m", wavelength_m, "a finite number > 0 [m]", True),
        ("amplitude_mm", amplitude_mm, "a finite number >= 0 [mm]", False),
    ):
        if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
            raise ConfigTypeError(
                f"{name} = {value!r}: must be {allowed}, given as an int or float, not "
                f"{type(value).__name__}"
            )
        v = float(value)
        if not (math.isfinite(v) and (v > 0 if positive else v >= 0)):
            raise ConfigError(f"{name} = {value!r}: must be {allowed}")
        out.append(v)
    return out[0], out[1], out[2]


def critical_speed_kmh(cfg: Config) -> float:
    """The track's critical speed ``(4 k EI / m^2)^(1/4)`` [km/h]; a Timoshenko rail: the
    least phase speed ``omega(k) / k`` of its flexural branch on the foundation."""
    rail, foundation = cfg.track.rail, cfg.track.foundation
    v_cr = (4 * foundation.stiffness * rail.bending_stiffness / rail.mass_per_length**2) ** 0.25
    if rail.beam == "timoshenko":
        beta = (foundation.stiffness / (4 * rail.bending_stiffness)) ** 0.25
        k = beta * np.geomspace(0.25, 4.0, 2001)
        w = dispersion_frequencies(k, timoshenko_rail(rail), foundation.stiffness)[0]
        v_cr = float(np.min(w / k))
    return v_cr * KMH_PER_M_PER_S


def check_physical_case(
    cfg: Config, speed_kmh: object, wavelength_m: object, amplitude_mm: object
) -> tuple[float, float, float]:
    """Refuse what neither solution method can compute: the check shared by ``run`` and
    ``steady``.

    A case parameter that is not a finite number in range (:func:`case_values`), or a speed at
    or above the track's critical speed, where the rail's response does not stay near the
    train (no moving window, no decaying steady state).

    Returns
    -------
    tuple of float
        ``(speed_kmh, wavelength_m, amplitude_mm)``.
    """
    if not isinstance(cfg, Config):
        raise ConfigTypeError(
            f"expected a hsrdyna.Config (hsrdyna.load_config(...)), got {type(cfg).__name__}"
        )
    v, lam, a = case_values(speed_kmh, wavelength_m, amplitude_mm)
    v_cr = critical_speed_kmh(cfg)
    if v >= v_cr:
        raise ConfigError(
            f"speed_kmh = {speed_kmh!r}: must be below the track's critical speed "
            f"{v_cr:.0f} km/h (= (4 k EI / m^2)^(1/4) of track.foundation.stiffness, "
            "track.rail; the model assumes sub-critical motion)"
        )
    return v, lam, a


def check_excitation_crossed(
    extent: tuple[float, float],
    wheel_offsets: np.ndarray,
    amplitude_mm: float,
    key: str = "irregularity.rough_start",
) -> None:
    """Refuse a rough zone that the wheels do not all cross from its start.

    At ``t = 0`` the car centre is at ``x = 0`` and wheel i at ``x = d_i`` (wheel 1, the
    leading one, furthest ahead); the train moves towards +x. Every wheel's DAF is reported, so
    the zone must start at or ahead of the leading wheel: a zone that starts behind it is
    partly or wholly never crossed by the leading wheels. Nothing is checked without an
    excitation (``amplitude_mm = 0``). ``key`` is the config key of the zone's start, named
    in the message (``irregularity.random.start`` for a random zone).
    """
    if amplitude_mm == 0:
        return
    d = np.asarray(wheel_offsets, dtype=float)
    start, end = extent
    lead = float(d.max())
    if start < lead - 1e-9:
        missed = [f"wheel {i + 1} at x = {x:g} m" for i, x in enumerate(d) if x > start + 1e-9]
        one = len(missed) == 1
        if end <= lead:
            how = "never reaches it" if one else "never reach it"
        else:
            how = "misses its first part" if one else "miss its first part"
        raise ConfigError(
            f"{key} = {start:g} m: the rough zone ({start:g} to {end:g} m) "
            f"must start at or ahead of the leading wheel, which is at x = {lead:g} m at t = 0 "
            f"(wheels at x = {', '.join(f'{x:g}' for x in d)} m; the train moves towards +x); "
            f"{', '.join(missed)} start{'s' if one else ''} past the zone's start and {how}. "
            f"Use {key} >= {lead:g}"
        )


def hertz_period(cfg: Config) -> float:
    """``T_H = 2 pi sqrt(m_w / k_H)`` [s]: a wheel (half wheelset mass ``m_w``) on the Hertz
    spring linearised at the static wheel load, ``k_H = 1.5 K_H^(2/3) P0^(1/3)``; the shortest
    vehicle-contact period a step must resolve whatever the excitation."""
    hv = half_vehicle(cfg.vehicle, cfg.scenario.gravity)
    k_h = linearised_stiffness(
        hertz_constant(cfg.contact.hertz_constant, cfg.vehicle.wheel_radius), hv.static_wheel_load
    )
    m_w = float(hv.M[WHEEL_DOFS[0], WHEEL_DOFS[0]])
    return 2 * math.pi * math.sqrt(m_w / k_h)


def rail_wavelength(cfg: Config, speed_kmh: float, wavelength_m: float | None) -> float:
    """``2 pi / kappa`` [m]: the rail's bending wavelength at the excitation frequency,
    ``kappa = max(beta, (m Omega^2 / EI)^(1/4))``, ``beta = (k / 4 EI)^(1/4)``,
    ``Omega = 2 pi V / lambda``; the shortest wave of the rail the fine mesh must resolve
    (``wavelength_m`` None: no excitation wavelength, Omega = 0). A Timoshenko rail
    (``track.rail.beam``) takes the free Timoshenko rail's bending wavenumber at Omega
    (:func:`hsrdyna.physics.timoshenko.bending_wavenumber`) for the second term."""
    rail, foundation = cfg.track.rail, cfg.track.foundation
    EI = rail.bending_stiffness
    if wavelength_m is None:
        return 2 * math.pi / (foundation.stiffness / (4 * EI)) ** 0.25
    omega = 2 * math.pi * speed_kmh / KMH_PER_M_PER_S / wavelength_m
    beta = (foundation.stiffness / (4 * EI)) ** 0.25
    if rail.beam == "timoshenko":  # the free Timoshenko rail's (shorter) bending wave
        k_t = float(bending_wavenumber(omega / (2 * math.pi), timoshenko_rail(rail), 0.0))
        return 2 * math.pi / max(beta, k_t)
    kappa = max(beta, (rail.mass_per_length * omega**2 / EI) ** 0.25)
    return 2 * math.pi / kappa


def resolution_problems(
    cfg: Config, speed_kmh: float, wavelength_m: float | None, length_name: str = "wavelength_m"
) -> list[str]:
    """The resolution limits this case breaks, one message each (empty when resolved).

    ``wavelength_m`` is the shortest length [m] the excitation varies over (the sinusoid's
    wavelength; for the other irregularity kinds see
    :func:`hsrdyna.model.excitation.shortest_excitation_length`, named ``length_name`` in the
    messages);
    None: only the wheel-on-Hertz-spring period limits the time step.

    * time step: at least :data:`MIN_STEPS_PER_PERIOD` steps per ``min(lambda / V, T_H)``;
    * fine elements: at least :data:`MIN_ELEMENTS_PER_WAVELENGTH` per rail bending
      wavelength at the excitation frequency (:func:`rail_wavelength`);
    * clearance (mode window): at least :data:`MIN_END_CLEARANCE` m between an outer wheel
      and a window end, ``window_length / 2 - (Lc + Lt) - reinjection_interval`` (the
      leading wheel's distance to the front end just before a shift);
    * fine zone (mode window): ``track.mesh.fine_zone_margin`` at least
      :data:`MIN_FINE_ZONE_MARGIN` m, unless the coarse elements resolve the rail's static
      bending wavelength ``2 pi / beta`` with :data:`MIN_ELEMENTS_PER_WAVELENGTH` elements.
    """
    problems = []
    speed = speed_kmh / KMH_PER_M_PER_S
    dt = cfg.solver.time_step
    t_exc = math.inf if wavelength_m is None else wavelength_m / speed
    lam_text = "none" if wavelength_m is None else f"{wavelength_m:g}"
    t_h = hertz_period(cfg)
    period = min(t_exc, t_h)
    if period / dt < MIN_STEPS_PER_PERIOD * (1 - 1e-9):
        what = (
            f"the excitation period wavelength / speed = {wavelength_m:g} m / {speed:.4g} m/s"
            if t_exc <= t_h
            else "the wheel-on-Hertz-spring period 2 pi sqrt(m_w / k_H)"
        )
        problems.append(
            f"config key 'solver.time_step' = {dt:g} s: only {period / dt:.3g} steps per "
            f"{what} = {period * 1e3:.4g} ms, fewer than the limit of {MIN_STEPS_PER_PERIOD:g} "
            f"(speed_kmh = {speed_kmh:g}, {length_name} = {lam_text}); use "
            f"solver.time_step <= {period / MIN_STEPS_PER_PERIOD:.3g} s"
        )
    m = cfg.track.mesh
    rail_lambda = rail_wavelength(cfg, speed_kmh, wavelength_m)
    per = rail_lambda / m.fine_element_size
    if per < MIN_ELEMENTS_PER_WAVELENGTH * (1 - 1e-9):
        problems.append(
            f"config key 'track.mesh.fine_element_size' = {m.fine_element_size:g} m: only "
            f"{per:.3g} fine elements per rail bending wavelength ({rail_lambda:.3g} m at the "
            f"excitation frequency of speed_kmh = {speed_kmh:g}, {length_name} = "
            f"{lam_text}), fewer than the limit of {MIN_ELEMENTS_PER_WAVELENGTH:g}; use "
            f"track.mesh.fine_element_size <= {rail_lambda / MIN_ELEMENTS_PER_WAVELENGTH:.3g} m"
        )
    half_vehicle_length = cfg.vehicle.bogie_half_distance + cfg.vehicle.wheelbase_half
    if cfg.solver.mode == "window":
        ri = cfg.solver.reinjection_interval
        clearance = m.window_length / 2 - half_vehicle_length - ri
        if clearance < MIN_END_CLEARANCE - 1e-9:
            problems.append(
                f"config key 'track.mesh.window_length' = {m.window_length:g} m: the outer "
                f"wheels come within {clearance:.3g} m of a window end (window_length / 2 - "
                f"(Lc + Lt) - solver.reinjection_interval), less than the limit of "
                f"{MIN_END_CLEARANCE:g} m; use window_length >= "
                f"{2 * (half_vehicle_length + ri + MIN_END_CLEARANCE):.4g} m"
            )
        beta = (cfg.track.foundation.stiffness / (4 * cfg.track.rail.bending_stiffness)) ** 0.25
        coarse_ok = 2 * math.pi / beta / MIN_ELEMENTS_PER_WAVELENGTH
        if (
            m.coarse_element_size > coarse_ok * (1 + 1e-9)
            and m.fine_zone_margin < MIN_FINE_ZONE_MARGIN - 1e-9
        ):
            problems.append(
                f"config key 'track.mesh.fine_zone_margin' = {m.fine_zone_margin:g} m: less than "
                f"the limit of {MIN_FINE_ZONE_MARGIN:g} m of fine elements beyond the outer "
                f"wheels, with track.mesh.coarse_element_size = {m.coarse_element_size:g} m "
                f"longer than {coarse_ok:.3g} m ({MIN_ELEMENTS_PER_WAVELENGTH:g} elements per "
                "static rail bending wavelength 2 pi / beta); use fine_zone_margin >= "
                f"{MIN_FINE_ZONE_MARGIN:g} m or coarse_element_size <= {coarse_ok:.3g} m"
            )
    return problems


@dataclass(frozen=True)
class RunSize:
    """Estimated size of one run, before it starts.

    Attributes
    ----------
    n_steps : int
        Time steps.
    n_samples : int
        Stored samples of the time histories.
    n_snapshots, snapshot_points : int
        Rail snapshots and points per snapshot.
    rail_dofs : int
        Rail degrees of freedom of the mesh.
    history_bytes, snapshot_bytes, rail_bytes : int
        Memory of the time histories, the snapshots and the rail's matrices and state [B].
    """

    n_steps: int
    n_samples: int
    n_snapshots: int
    snapshot_points: int
    rail_dofs: int
    history_bytes: int
    snapshot_bytes: int
    rail_bytes: int

    @property
    def total_bytes(self) -> int:
        """Sum of the parts [B]."""
        return self.history_bytes + self.snapshot_bytes + self.rail_bytes


def bytes_per_sample(cfg: Config) -> int:
    """Stored bytes per time-history sample [B]: time, 4 variables per wheel of every car, the
    car body's and bogies' accelerations per car, and 3 per observation point, float64."""
    cars = int(cfg.train.cars)
    return 8 * (1 + 4 * 4 * cars + 3 * cars + 3 * len(cfg.output.observation_points))


def _window(cfg: Config) -> tuple[float, float]:
    """The computational window's length [m] and centre [m, relative to car 1's centre], as
    :func:`hsrdyna.physics.train.train_layout` sets them: a train's window holds every car."""
    n, L = int(cfg.train.cars), cfg.train.car_length
    if cfg.train.window_length is None:
        return cfg.track.mesh.window_length + (n - 1) * L, -(n - 1) * L / 2
    return float(cfg.train.window_length), -(n - 1) * L / 2


def _rail_nodes(cfg: Config, wheel_offsets: np.ndarray, n_steps: int, speed: float) -> float:
    m = cfg.track.mesh
    d = np.asarray(wheel_offsets, dtype=float)
    # on discrete track the elements outside the fine zone are one sleeper bay long
    coarse = (
        cfg.track.sleepers.spacing if cfg.track.support == "discrete" else m.coarse_element_size
    )
    if cfg.solver.mode == "window":
        length, centre = _window(cfg)
        lo = max(d.min() - m.fine_zone_margin, centre - length / 2)
        hi = min(
            d.max() + m.fine_zone_margin + cfg.solver.reinjection_interval, centre + length / 2
        )
        fine = max(hi - lo, 0.0)
        return fine / m.fine_element_size + (length - fine) / coarse + 3
    length = n_steps * cfg.solver.time_step * speed + np.ptp(d) + 2 * m.end_margin
    return length / m.fine_element_size + 2


def _support_dofs(cfg: Config, wheel_offsets: np.ndarray, n_steps: int, speed: float) -> float:
    """The discrete supports' own DOFs (a sleeper and a ballast mass per sleeper, where they
    have a mass) in the window, or over the whole run in mode fixed; 0 on continuous track."""
    t = cfg.track
    if t.support != "discrete":
        return 0.0
    per = int(t.sleepers.sleeper_mass > 0) + int(t.sleepers.ballast_mass > 0)
    per = max(
        [per]
        + [int(s.sleepers.sleeper_mass > 0) + int(s.sleepers.ballast_mass > 0) for s in t.sections]
    )
    if cfg.solver.mode == "window":
        length = _window(cfg)[0]
    else:
        d = np.asarray(wheel_offsets, dtype=float)
        length = n_steps * cfg.solver.time_step * speed + np.ptp(d) + 2 * t.mesh.end_margin
    return per * (length / t.sleepers.spacing + 1)


def estimate_run_size(
    cfg: Config, speed_kmh: float, wheel_offsets: np.ndarray, n_steps: int
) -> RunSize:
    """Estimate a run's steps and memory without allocating anything (docs/limits.md).

    ``samples = n_steps // stride + 1`` with ``stride = round(sample_interval / dt)``;
    histories ``samples * bytes_per_sample(cfg)`` (every wheel, car and observation point);
    snapshots ``n_snap * (2 * n_x + 3 * n_nodes) * 8``
    with ``n_x = 2 floor(window_length / 2 / snapshot_spacing) + 1``; rail
    ``n_dof * BYTES_PER_RAIL_DOF`` with ``n_dof = 2 n_nodes`` of the window (or, in mode fixed,
    of the whole run's mesh; a train's window holds every car), plus the discrete supports'
    sleeper and ballast DOFs.
    """
    dt = cfg.solver.time_step
    out = cfg.output
    stride = 1 if out.sample_interval is None else max(1, round(out.sample_interval / dt))
    n_samples = n_steps // stride + 1
    snap_steps = {round(t / dt) for t in out.snapshot_times}
    n_snap = sum(1 for k in snap_steps if 0 <= k <= n_steps)
    n_x = 2 * math.floor(cfg.track.mesh.window_length / 2 / out.snapshot_spacing + 1e-9) + 1
    nodes = _rail_nodes(cfg, wheel_offsets, n_steps, speed_kmh / KMH_PER_M_PER_S)
    support = _support_dofs(cfg, wheel_offsets, n_steps, speed_kmh / KMH_PER_M_PER_S)
    return RunSize(
        n_steps=int(n_steps),
        n_samples=int(n_samples),
        n_snapshots=int(n_snap),
        snapshot_points=int(n_x),
        rail_dofs=int(2 * nodes + support),
        history_bytes=int(n_samples * bytes_per_sample(cfg)),
        snapshot_bytes=int(n_snap * (2 * n_x + 3 * nodes) * 8),
        rail_bytes=int((2 * nodes + support) * BYTES_PER_RAIL_DOF),
    )


def check_run_size(cfg: Config, size: RunSize, speed_kmh: float, distance: float) -> None:
    """Refuse a run above ``solver.max_steps``, ``solver.max_dof_steps`` (steps x rail DOFs,
    the work) or ``output.max_memory_mb``, naming the key that makes it large and the limit
    key that can be raised."""
    sv, out, m = cfg.solver, cfg.output, cfg.track.mesh
    if size.n_steps > sv.max_steps:
        raise ConfigError(
            f"the run needs {size.n_steps:,} time steps, more than solver.max_steps = "
            f"{sv.max_steps:,}: the car centre travels {distance:.6g} m ({run_end_source(cfg)}"
            f" + scenario.run_out = {cfg.scenario.run_out:g} m + half the train's length) at "
            f"speed_kmh = {speed_kmh:g} with solver.time_step = {sv.time_step:g} s. Shorten "
            "the run, raise the speed or the time step, or raise solver.max_steps"
        )
    limit = out.max_memory_mb * 2**20
    if size.total_bytes > limit:
        raise ConfigError(_memory_message(cfg, size, distance))
    work = size.n_steps * size.rail_dofs
    if work > sv.max_dof_steps:
        raise ConfigError(
            f"the run needs {size.n_steps:,} time steps x {size.rail_dofs:,} rail degrees of "
            f"freedom = {work:.3g}, more than solver.max_dof_steps = {sv.max_dof_steps:.3g} "
            f"(about {work * 2e-8 / 60:.3g} min or more at 20 ns a DOF-step): config key "
            f"'solver.mode' = {sv.mode!r}"
            + (
                f" puts the whole run of {distance:.6g} m on one mesh; use solver.mode: window, "
                if sv.mode == "fixed"
                else f" with track.mesh.window_length = {m.window_length:g} m and "
                f"track.mesh.fine_element_size = {m.fine_element_size:g} m; "
            )
            + "shorten the run, or raise solver.max_dof_steps"
        )


def run_end_source(cfg: Config) -> str:
    """What sets the end of a run: the excitation fixed on the track that ends last (the
    sinusoidal or random zone, the measured profile, a defect, a track section) or a wheel
    flat, with its key and end [m]; for the refusal messages that cite a run length."""
    irr = cfg.irregularity
    found: list[tuple[float, str]] = []
    zone = irr.rough_start + irr.rough_length
    if irr.kind == "sinusoidal":
        found.append(
            (zone, f"the sinusoidal zone to irregularity.rough_start + rough_length = {zone:g} m")
        )
    elif irr.kind == "random":
        end = irr.random.start + irr.random.length
        found.append((end, f"the random zone to irregularity.random.start + length = {end:g} m"))
    for i, e in enumerate(irr.defects):
        half = getattr(e, "half_length", None) or getattr(e, "length", 0.0) / 2
        found.append(
            (e.position + half, f"irregularity.defects[{i}] ({e.kind}) to {e.position + half:g} m")
        )
    for i, sec in enumerate(cfg.track.sections):
        found.append((sec.end, f"track.sections[{i}] to {sec.end:g} m"))
    for i, f in enumerate(irr.wheel_flats):
        found.append(
            (
                f.first_contact,
                f"the wheel flat irregularity.wheel_flats[{i}] "
                f"(first_contact = {f.first_contact:g} m, then its turns)",
            )
        )
    if irr.kind == "profile":
        return "the measured profile of irregularity.profile.file" + (
            f" or {max(found)[1]}" if found else ""
        )
    if not found:
        return f"no excitation: irregularity.rough_start + rough_length = {zone:g} m"
    return max(found)[1]


def _memory_message(cfg: Config, size: RunSize, distance: float) -> str:
    sv, out, m = cfg.solver, cfg.output, cfg.track.mesh
    mib = 2**20
    parts = {
        "history": size.history_bytes,
        "snapshot": size.snapshot_bytes,
        "rail": size.rail_bytes,
    }
    worst = max(parts, key=parts.__getitem__)
    if worst == "history":
        cause = (
            f"{size.n_samples:,} stored samples of the time histories "
            f"({size.history_bytes / mib:.4g} MiB): config key 'output.sample_interval' = "
            f"{out.sample_interval!r} s over {size.n_steps:,} steps; raise output.sample_interval"
        )
    elif worst == "snapshot":
        cause = (
            f"{size.n_snapshots} rail snapshot(s) of {size.snapshot_points:,} points "
            f"({size.snapshot_bytes / mib:.4g} MiB): config key 'output.snapshot_spacing' = "
            f"{out.snapshot_spacing:g} m over track.mesh.window_length = {m.window_length:g} m, "
            f"output.snapshot_times with {len(out.snapshot_times)} time(s); raise "
            "output.snapshot_spacing or give fewer output.snapshot_times"
        )
    else:
        cause = (
            f"{size.rail_dofs:,} rail degrees of freedom ({size.rail_bytes / mib:.4g} MiB): "
            f"config key 'track.mesh.fine_element_size' = {m.fine_element_size:g} m"
            + (
                f" over the whole run of mode fixed ({distance:.6g} m); use solver.mode: window"
                if sv.mode == "fixed"
                else f" over track.mesh.window_length = {m.window_length:g} m"
            )
            + "; raise track.mesh.fine_element_size"
        )
    return (
        f"the run would need about {size.total_bytes / mib:,.4g} MiB, more than "
        f"output.max_memory_mb = {out.max_memory_mb:g} MiB; mostly {cause}, or raise "
        "output.max_memory_mb"
    )
