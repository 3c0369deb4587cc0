"""The coupled steady state of the vehicle on the track in the frequency domain: the wheel's
dynamic stiffness and receptance, the rail's receptance matrix at the wheels and the linear
steady-state response to a sinusoidal irregularity (one case, or a grid of cases).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.config.params import FoundationParams, RailParams
from hsrdyna.errors import ConfigError
from hsrdyna.model.build import check_case
from hsrdyna.model.limits import case_values, check_physical_case
from hsrdyna.physics.contact import hertz_constant, linearised_stiffness
from hsrdyna.physics.track import timoshenko_rail
from hsrdyna.physics.vehicle import WHEEL_DOFS, HalfVehicle, half_vehicle
from hsrdyna.steady.analytic import KMH, moving_load_deflection, timoshenko_moving_load_deflection
from hsrdyna.units import m_per_s_to_kmh

__all__ = [
    "wheel_dynamic_stiffness",
    "wheel_receptance",
    "rail_receptance_matrix",
    "SteadyState",
    "linear_steady_state",
    "check_continuous_track",
    "steady_state_grid",
]


# --------------------------------------------------------------------------------------------
# Vehicle and rail receptances
def _impedance(hv: HalfVehicle, omega: float) -> np.ndarray:
    return hv.K - omega**2 * hv.M + 1j * omega * hv.C


def wheel_dynamic_stiffness(hv: HalfVehicle, omega: float) -> np.ndarray:
    """Dynamic stiffness of the half vehicle at its 4 wheels [N/m], shape (4, 4).

    The Schur complement ``Z_ww - Z_ws Z_ss^-1 Z_sw`` of ``Z = K - Omega^2 M + i Omega C``:
    the forces on the wheels (upward) that hold them at given complex displacements while the
    sprung DOFs move freely. At ``Omega = 0`` it is the statically condensed stiffness, whose
    null space is the vehicle's rigid bounce and pitch.
    """
    Z = _impedance(hv, omega)
    w = WHEEL_DOFS
    s = np.setdiff1d(np.arange(Z.shape[0]), w)
    return Z[np.ix_(w, w)] - Z[np.ix_(w, s)] @ np.linalg.solve(Z[np.ix_(s, s)], Z[np.ix_(s, w)])


def wheel_receptance(hv: HalfVehicle, omega: float) -> np.ndarray:
    """Receptance ``H_v = E^T (K - Omega^2 M + i Omega C)^-1 E`` [m/N] of the wheels, (4, 4).

    Wheel displacement amplitudes (up) per unit upward wheel force. Singular at
    ``Omega = 0`` (the vehicle has no support of its own).
    """
    Z = _impedance(hv, omega)
    E = np.zeros((Z.shape[0], WHEEL_DOFS.size))
    E[WHEEL_DOFS, np.arange(WHEEL_DOFS.size)] = 1.0
    return E.T @ np.linalg.solve(Z, E)


def rail_receptance_matrix(
    offsets: np.ndarray, speed: float, omega: float, rail: RailParams, foundation: FoundationParams
) -> np.ndarray:
    """``W[i, j] = W_unit(d_i - d_j; Omega)`` [m/N]: rail deflection at wheel i per unit
    downward harmonic load at wheel j, all moving at speed V [m/s], shape (n, n)."""
    d = np.asarray(offsets, dtype=float)
    timo = timoshenko_rail(rail)
    if timo is not None:  # the Timoshenko beam in the wavenumber domain
        return timoshenko_moving_load_deflection(
            d[:, None] - d[None, :],
            1.0,
            speed,
            timo,
            foundation.stiffness,
            foundation.damping,
            omega,
        )
    return moving_load_deflection(
        d[:, None] - d[None, :],
        1.0,
        speed,
        rail.bending_stiffness,
        rail.mass_per_length,
        foundation.stiffness,
        foundation.damping,
        omega,
    )


# --------------------------------------------------------------------------------------------
# Coupled linear steady state
@dataclass(frozen=True)
class SteadyState:
    """Periodic steady state of the linearised coupled system for one (V, lambda, a).

    Complex amplitudes are those of ``Im[X exp(i Omega t)]`` with ``t = 0`` when the car
    centre is at ``x = 0``.

    Attributes
    ----------
    speed_kmh, wavelength_m, amplitude_mm : float
        The case (units in the names).
    omega : float
        Excitation circular frequency ``2 pi V / lambda`` [rad/s].
    force : ndarray of complex, shape (4,)
        Dynamic contact force amplitude of each wheel [N], positive = more compression.
    wheel_displacement, rail_displacement, irregularity : ndarray of complex, shape (4,)
        Amplitudes at each wheel [m], positive upward.
    hertz_stiffness : float
        Linearised contact stiffness k_H [N/m].
    static_wheel_load : float
        P0 [N].
    """

    speed_kmh: float
    wavelength_m: float
    amplitude_mm: float
    omega: float
    force: np.ndarray
    wheel_displacement: np.ndarray
    rail_displacement: np.ndarray
    irregularity: np.ndarray
    hertz_stiffness: float
    static_wheel_load: float

    @property
    def force_amplitude(self) -> np.ndarray:
        """|F| [N] per wheel."""
        return np.abs(self.force)

    @property
    def daf_lin(self) -> np.ndarray:
        """Linear dynamic amplification ``1 + |F| / P0`` [1] per wheel."""
        return 1.0 + self.force_amplitude / self.static_wheel_load

    @property
    def contact_loss_predicted(self) -> np.ndarray:
        """``|F| >= P0`` per wheel: the linearisation is invalid there (contact would open)."""
        return self.force_amplitude >= self.static_wheel_load

    def to_json_dict(self) -> dict[str, Any]:
        """The ``hsrdyna steady --json`` object."""
        return {
            "speed_kmh": self.speed_kmh,
            "wavelength_m": self.wavelength_m,
            "amplitude_mm": self.amplitude_mm,
            "wheel": [1, 2, 3, 4],
            "force_amplitude_N": [float(v) for v in self.force_amplitude],
            "static_wheel_load_N": [float(self.static_wheel_load)] * 4,
            "daf_lin": [float(v) for v in self.daf_lin],
            "contact_loss_predicted": [bool(v) for v in self.contact_loss_predicted],
        }


def _solve(
    cfg: Config, hv: HalfVehicle, k_h: float, speed: float, wavelength: float, amplitude: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """F, wheel displacement, rail displacement and irregularity amplitudes (SI)."""
    omega = 2 * np.pi * speed / wavelength
    d = hv.wheel_offsets
    eta = amplitude * np.exp(1j * 2 * np.pi * (d - cfg.irregularity.rough_start) / wavelength)
    try:
        W = rail_receptance_matrix(d, speed, omega, cfg.track.rail, cfg.track.foundation)
    except ValueError as exc:  # no decaying rail steady state at this speed
        raise ConfigError(f"speed_kmh = {m_per_s_to_kmh(speed):.6g}: {exc}") from exc
    # vehicle + contact as one block system: Z q = E F and F / k_H - W F + E^T q = eta.
    # Equivalent to (I / k_H - W + H_v) F = eta, but regular at Omega = 0 where Z is singular.
    n, nw = hv.M.shape[0], d.size
    E = np.zeros((n, nw))
    E[WHEEL_DOFS, np.arange(nw)] = 1.0
    A = np.zeros((n + nw, n + nw), dtype=complex)
    A[:n, :n] = _impedance(hv, omega)
    A[:n, n:] = -E
    A[n:, :n] = E.T
    A[n:, n:] = np.eye(nw) / k_h - W
    rhs = np.concatenate([np.zeros(n), eta])
    sol = np.linalg.solve(A, rhs)
    F = sol[n:]
    return F, sol[WHEEL_DOFS], W @ F, eta


def check_continuous_track(cfg: Config) -> None:
    """Refuse a track the steady-state solver does not model (ConfigError naming the key):
    it solves the uniform continuous Kelvin foundation only."""
    tr = cfg.track
    if tr.support != "continuous":
        raise ConfigError(
            f"config key 'track.support' = {tr.support!r}: the steady-state solver models the "
            f"continuous foundation only (track.support: continuous); run the time-domain "
            f"solver (hsrdyna run) for discrete supports"
        )
    if any(sec.foundation != tr.foundation for sec in tr.sections):
        raise ConfigError(
            "config key 'track.sections': the steady-state solver models uniform track only; "
            "a section changes the foundation (run the time-domain solver, hsrdyna run)"
        )


def linear_steady_state(
    cfg: Config, speed_kmh: float, wavelength_m: float, amplitude_mm: float
) -> SteadyState:
    """Periodic steady state of the linearised coupled system (docs/model.md §9).

    Wheel i at ``x_i = V t + d_i`` sees ``eta_i = Im[a exp(i phi_i) exp(i Omega t)]``,
    ``Omega = 2 pi V / lambda``, ``phi_i = 2 pi (d_i - x_r0) / lambda``; the rough zone is
    taken as infinitely long. Contact: ``F_i = k_H (r_i + eta_i - v_wi)``; rail:
    ``r_i = sum_j W_unit(d_i - d_j; Omega) F_j``; vehicle: ``v_w = H_v F``. Solves
    ``(I / k_H - W + H_v) F = eta``.

    Parameters
    ----------
    cfg : Config
        Vehicle, track, contact and ``irregularity.rough_start`` (phase origin) are used.
    speed_kmh : float
        Train speed [km/h], > 0.
    wavelength_m : float
        Irregularity wavelength [m], > 0.
    amplitude_mm : float
        Irregularity amplitude [mm], >= 0.

    Raises
    ------
    ConfigError
        For a case that :func:`hsrdyna.model.limits.check_physical_case` refuses, as ``run`` does
        (a non-finite or out-of-range case value, a speed at or above the track's critical
        speed), or a speed with no decaying rail steady state; or an ``irregularity.kind``
        other than ``sinusoidal`` (the steady state is that of an infinitely long sinusoid);
        or discrete or sectioned track (``track.support``, ``track.sections``): this solver
        is for the uniform continuous foundation only.
    """
    speed_kmh, wavelength_m, amplitude_mm = check_physical_case(
        cfg, speed_kmh, wavelength_m, amplitude_mm
    )
    if cfg.irregularity.kind != "sinusoidal":
        raise ConfigError(
            f"irregularity.kind = {cfg.irregularity.kind!r}: the frequency-domain steady state "
            "is that of a sinusoidal irregularity; use irregularity.kind: sinusoidal (or "
            "hsrdyna run for this profile)"
        )
    check_continuous_track(cfg)
    if int(cfg.train.cars) != 1 or cfg.train.vehicles:
        raise ConfigError(
            f"config key 'train.cars' = {cfg.train.cars}: the frequency-domain steady state "
            "models one car (the vehicle section); use hsrdyna run for a train"
        )
    hv = half_vehicle(cfg.vehicle, cfg.scenario.gravity)
    k_h = linearised_stiffness(
        hertz_constant(cfg.contact.hertz_constant, cfg.vehicle.wheel_radius), hv.static_wheel_load
    )
    speed = speed_kmh * KMH
    F, vw, r, eta = _solve(cfg, hv, k_h, speed, wavelength_m, amplitude_mm * 1e-3)
    return SteadyState(
        speed_kmh=float(speed_kmh),
        wavelength_m=float(wavelength_m),
        amplitude_mm=float(amplitude_mm),
        omega=2 * np.pi * speed / wavelength_m,
        force=F,
        wheel_displacement=vw,
        rail_displacement=r,
        irregularity=eta,
        hertz_stiffness=k_h,
        static_wheel_load=hv.static_wheel_load,
    )


def steady_state_grid(
    cfg: Config,
    speeds_kmh: np.ndarray | list[float] | None = None,
    wavelengths_m: np.ndarray | list[float] | None = None,
    amplitudes_mm: np.ndarray | list[float] | None = None,
):
    """Linear steady state over a grid; defaults to the config's study grid.

    The response is linear in the amplitude, so it is solved once per (V, lambda) and scaled.

    Returns
    -------
    xarray.Dataset
        Dims ``(speed_kmh, wavelength_m, amplitude_mm, wheel)``; variables
        ``force_amplitude`` [N], ``force_phase`` [rad] (of ``Im[F exp(i Omega t)]``),
        ``static_wheel_load`` [N], ``daf_lin`` [1], ``contact_loss_predicted`` (bool),
        ``frequency`` [Hz].
    """
    import xarray as xr

    if isinstance(cfg, Config):  # (a wrong type is refused by linear_steady_state)
        check_continuous_track(cfg)
    # every value a real number (not a bool or a string), checked as one case's value is
    for i, given in enumerate((speeds_kmh, wavelengths_m, amplitudes_mm)):
        for value in () if given is None else np.ravel(np.asarray(given, dtype=object)):
            args: list[object] = [1.0, 1.0, 1.0]
            args[i] = value
            case_values(*args)
    V = np.atleast_1d(np.asarray(cfg.study.speeds_kmh if speeds_kmh is None else speeds_kmh, float))
    L = np.atleast_1d(
        np.asarray(cfg.study.wavelengths_m if wavelengths_m is None else wavelengths_m, float)
    )
    A = np.atleast_1d(
        np.asarray(cfg.study.amplitudes_mm if amplitudes_mm is None else amplitudes_mm, float)
    )
    for a in A:
        check_case(1.0, 1.0, float(a))
    unit = np.empty((V.size, L.size, 4), dtype=complex)
    P0 = 0.0
    for i, v in enumerate(V):
        for j, lam in enumerate(L):
            st = linear_steady_state(cfg, float(v), float(lam), 1.0)
            unit[i, j] = st.force
            P0 = st.static_wheel_load
    F = unit[:, :, None, :] * A[None, None, :, None]
    amp = np.abs(F)
    coords = {
        "speed_kmh": ("speed_kmh", V, {"units": "km/h", "long_name": "train speed"}),
        "wavelength_m": ("wavelength_m", L, {"units": "m", "long_name": "irregularity wavelength"}),
        "amplitude_mm": ("amplitude_mm", A, {"units": "mm", "long_name": "irregularity amplitude"}),
        "wheel": ("wheel", np.arange(1, 5), {"long_name": "wheel (1 = leading)"}),
    }
    dims = ("speed_kmh", "wavelength_m", "amplitude_mm", "wheel")
    ds = xr.Dataset(
        {
            "force_amplitude": (
                dims,
                amp,
                {"units": "N", "long_name": "dynamic contact force amplitude |F|"},
            ),
            "force_phase": (
                dims,
                np.angle(F),
                {"units": "rad", "long_name": "phase of F in Im[F exp(i Omega t)]"},
            ),
            "static_wheel_load": ((), P0, {"units": "N", "long_name": "static wheel load P0"}),
            "daf_lin": (dims, 1.0 + amp / P0, {"units": "1", "long_name": "1 + |F| / P0"}),
            "contact_loss_predicted": (
                dims,
                amp >= P0,
                {"long_name": "|F| >= P0: linearisation invalid, contact would be lost"},
            ),
            "frequency": (
                ("speed_kmh", "wavelength_m"),
                V[:, None] * KMH / L[None, :],
                {"units": "Hz", "long_name": "excitation frequency V / lambda"},
            ),
        },
        coords=coords,
        attrs={
            "method": "hsrdyna.steady: linearised frequency-domain steady state (docs/model.md §9)"
        },
    )
    return ds
