"""Frequency-domain steady state of the linearised train-track system (docs/model.md §9).

A second solution method, independent of the time integrator, for small irregularities:

* the infinite Euler-Bernoulli rail on a Kelvin foundation under a moving harmonic load,
  solved in the moving frame ``xi = x - V t`` by residues (:func:`moving_load_deflection`) and
  cross-checked by a numerical Fourier integral over the wavenumber
  (:func:`moving_load_deflection_fourier`);
* the half vehicle's dynamic stiffness ``K - Omega^2 M + i Omega C`` seen at its wheels;
* the Hertz spring linearised at the static wheel load, ``k_H = 1.5 K_H^(2/3) P0^(1/3)``;
* an infinitely long sinusoidal irregularity ``eta(x) = a sin(2 pi (x - x_r0) / lambda)``.

Conventions (docs/model.md §1): displacements positive upward; a downward load ``P > 0``
deflects the rail to ``w < 0``. Harmonic quantities are complex amplitudes ``X`` of
``x(t) = Im[X exp(i Omega t)]`` (the irregularity is a sine); the beam solution is stated as
``Re[W exp(i Omega t)]`` for a load ``P cos(Omega t)``, which is the same linear map. A contact
force ``F`` is the dynamic part of the wheel-rail force, positive for more compression: it
pushes the wheel up and the rail down.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.config.params import FoundationParams, RailParams
from hsrdyna.errors import ConfigError
from hsrdyna.model.build import check_case
from hsrdyna.model.limits import case_values, check_physical_case
from hsrdyna.physics.contact import hertz_constant, linearised_stiffness
from hsrdyna.physics.vehicle import WHEEL_DOFS, HalfVehicle, half_vehicle
from hsrdyna.units import KMH_PER_M_PER_S, m_per_s_to_kmh

__all__ = [
    "winkler_deflection",
    "critical_speed",
    "characteristic_roots",
    "moving_load_deflection",
    "moving_load_deflection_fourier",
    "fourier_convergence",
    "fryba_undamped_deflection",
    "wheel_dynamic_stiffness",
    "wheel_receptance",
    "rail_receptance_matrix",
    "SteadyState",
    "linear_steady_state",
    "check_continuous_track",
    "steady_state_grid",
]

KMH = 1.0 / KMH_PER_M_PER_S  # m/s per km/h


# --------------------------------------------------------------------------------------------
# Analytic beam solutions
def winkler_deflection(
    x: np.ndarray | float, load: float, bending_stiffness: float, foundation_stiffness: float
) -> np.ndarray:
    """Static deflection of an infinite beam on a Winkler foundation under a point load.

    ``w(x) = -(P beta / 2k) exp(-beta|x|) (cos beta|x| + sin beta|x|)``,
    ``beta = (k / 4EI)^(1/4)`` (docs/model.md §9).

    Parameters
    ----------
    x : float or array
        Distance from the load [m].
    load : float
        Point load P [N], positive downward.
    bending_stiffness : float
        EI [N m^2].
    foundation_stiffness : float
        k [N/m^2].

    Returns
    -------
    ndarray
        Deflection w [m], positive upward (negative under a downward load).
    """
    beta = (foundation_stiffness / (4.0 * bending_stiffness)) ** 0.25
    bx = beta * np.abs(np.asarray(x, dtype=float))
    return -(load * beta / (2.0 * foundation_stiffness)) * np.exp(-bx) * (np.cos(bx) + np.sin(bx))


def critical_speed(
    bending_stiffness: float, mass_per_length: float, foundation_stiffness: float
) -> float:
    """Critical speed ``v_cr = (4 k EI / m^2)^(1/4)`` of a beam on a Winkler foundation [m/s].

    Parameters
    ----------
    bending_stiffness : float
        EI [N m^2].
    mass_per_length : float
        m [kg/m].
    foundation_stiffness : float
        k [N/m^2].
    """
    return (4.0 * foundation_stiffness * bending_stiffness / mass_per_length**2) ** 0.25


def _check_beam(speed: float, EI: float, m: float, k: float, c: float, omega: float) -> None:
    for name, value in (("EI", EI), ("m", m), ("k", k)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} = {value!r}: must be finite and > 0")
    for name, value in (("speed", speed), ("c", c), ("omega", omega)):
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"{name} = {value!r}: must be finite and >= 0")


def characteristic_roots(
    speed: float, EI: float, m: float, k: float, c: float, omega: float = 0.0
) -> np.ndarray:
    """The 4 roots s [1/m] of ``EI s^4 + m V^2 s^2 - (2i Omega m V + c V) s + (k - m Omega^2
    + i c Omega)`` (the moving-frame beam equation for ``W ~ exp(s xi)``), sorted by Re s."""
    _check_beam(speed, EI, m, k, c, omega)
    coeffs = [
        EI,
        0.0,
        m * speed**2,
        -(2j * omega * m * speed + c * speed),
        k - m * omega**2 + 1j * c * omega,
    ]
    roots = np.roots(coeffs)
    return roots[np.argsort(roots.real)]


def moving_load_deflection(
    xi: np.ndarray | float,
    load: float,
    speed: float,
    EI: float,
    m: float,
    k: float,
    c: float,
    omega: float = 0.0,
) -> np.ndarray:
    """Steady deflection of an infinite beam on a Kelvin foundation under a moving harmonic load.

    The load ``P exp(i Omega t)`` (downward) moves at speed V; in the moving frame
    ``xi = x - V t`` the deflection is ``w(x, t) = Re[W(xi) exp(i Omega t)]`` with
    ``EI W'''' + m V^2 W'' - (2i Omega m V + c V) W' + (k - m Omega^2 + i c Omega) W
    = -P delta(xi)``. Solved by residues of its Fourier integral: with ``D(s)`` the
    characteristic polynomial (:func:`characteristic_roots`),
    ``W(xi) = -P sum_{Re s_j < 0} exp(s_j xi) / D'(s_j)`` for ``xi >= 0`` and
    ``W(xi) = +P sum_{Re s_j > 0} exp(s_j xi) / D'(s_j)`` for ``xi < 0``; this makes W, W',
    W'' continuous and ``EI [W''']`` jump by ``-P`` at the load.

    Parameters
    ----------
    xi : float or array
        Position relative to the load, positive ahead of it [m].
    load : float
        Load amplitude P [N], positive downward.
    speed : float
        Load speed V [m/s], >= 0, in the +x direction.
    EI : float
        Bending stiffness [N m^2].
    m : float
        Mass per length [kg/m].
    k, c : float
        Foundation stiffness [N/m^2] and damping [N s/m^2] per unit length.
    omega : float
        Load circular frequency Omega [rad/s], >= 0.

    Returns
    -------
    ndarray of complex, shape of ``xi``
        Complex deflection amplitude W [m], positive upward.

    Raises
    ------
    ValueError
        If the roots do not split 2 + 2 across the imaginary axis (an undamped beam at or
        above the critical speed, or an undamped beam with propagating waves at Omega > 0):
        there is no decaying steady state.
    """
    s = characteristic_roots(speed, EI, m, k, c, omega)
    scale = np.abs(s).max()
    on_axis = np.abs(s.real) <= 1e-7 * scale
    left = s.real < 0
    if on_axis.any() or left.sum() != 2:
        vcr = critical_speed(EI, m, k)
        raise ValueError(
            f"no decaying steady state at V = {speed:.6g} m/s, Omega = {omega:.6g} rad/s, "
            f"c = {c:.6g} N s/m^2 (critical speed {vcr:.6g} m/s): characteristic roots "
            f"{np.array2string(s, precision=4)} do not split 2 + 2 across the imaginary axis"
        )
    dD = 4.0 * EI * s**3 + 2.0 * m * speed**2 * s - (2j * omega * m * speed + c * speed)
    xi_arr = np.asarray(xi, dtype=float)
    x = xi_arr[..., None]
    ahead = -load * np.sum(
        np.where(left, np.exp(np.where(left, s, 0) * np.maximum(x, 0)) / dD, 0), axis=-1
    )
    behind = load * np.sum(
        np.where(~left, np.exp(np.where(~left, s, 0) * np.minimum(x, 0)) / dD, 0), axis=-1
    )
    return np.where(xi_arr >= 0, ahead, behind)


def fryba_undamped_deflection(
    xi: np.ndarray | float, load: float, speed: float, EI: float, m: float, k: float
) -> np.ndarray:
    """Frýba's closed form for a constant load moving on an undamped Winkler beam, V < v_cr.

    With ``beta = (k / 4EI)^(1/4)``, ``alpha = V / v_cr``, ``p = beta sqrt(1 - alpha^2)``,
    ``q = beta sqrt(1 + alpha^2)``:
    ``w = -(P beta / 2k) / sqrt(1 - alpha^2) exp(-p|xi|) (cos q xi + (p/q) sin q|xi|)``;
    symmetric in xi, and Winkler's static solution at ``alpha = 0``.

    Parameters
    ----------
    xi : float or array
        Position relative to the load [m].
    load : float
        P [N], positive downward.
    speed : float
        V [m/s], ``0 <= V < v_cr``.
    EI, m, k : float
        [N m^2], [kg/m], [N/m^2].

    Returns
    -------
    ndarray
        Deflection [m], positive upward.
    """
    alpha = speed / critical_speed(EI, m, k)
    if not 0 <= alpha < 1:
        raise ValueError(f"V / v_cr = {alpha:.6g}: the closed form needs 0 <= V < v_cr")
    beta = (k / (4.0 * EI)) ** 0.25
    p, q = beta * math.sqrt(1 - alpha**2), beta * math.sqrt(1 + alpha**2)
    a = np.abs(np.asarray(xi, dtype=float))
    amp = -(load * beta / (2.0 * k)) / math.sqrt(1 - alpha**2)
    return amp * np.exp(-p * a) * (np.cos(q * a) + (p / q) * np.sin(q * a))


# Gauss-Legendre rule used on every panel of the Fourier integral
_GL_ORDER = 8
_GL_X, _GL_W = np.polynomial.legendre.leggauss(_GL_ORDER)


def moving_load_deflection_fourier(
    xi: np.ndarray | float,
    load: float,
    speed: float,
    EI: float,
    m: float,
    k: float,
    c: float,
    omega: float = 0.0,
    *,
    cutoff: float = 400.0,
    resolution: float = 4.0,
) -> np.ndarray:
    """The same W(xi) as :func:`moving_load_deflection`, by numerical Fourier integration.

    ``W(xi) = -(P / 2 pi) int exp(i kappa xi) / D(i kappa) dkappa`` with
    ``D(i kappa) = EI kappa^4 - m V^2 kappa^2 + 2 Omega m V kappa + k - m Omega^2
    + i c (Omega - V kappa)``, integrated over ``|kappa| <= cutoff * beta``
    (``beta = (k / 4EI)^(1/4)``) by composite 8-point Gauss-Legendre on panels of width
    ``min(beta, 2 pi / max|xi|) / resolution``. The truncated tail is about
    ``8 / (3 pi cutoff^3)`` of W(0) (``1.3e-8`` at the default cutoff, since the integrand
    decays as ``kappa^-4``); panels resolve both the foundation wavenumber and the
    oscillation of ``exp(i kappa xi)``. :func:`fourier_convergence` measures the error by
    doubling both parameters. Independent of the residue solution: it needs no roots.

    Parameters
    ----------
    xi, load, speed, EI, m, k, c, omega
        As for :func:`moving_load_deflection`.
    cutoff : float
        Truncation wavenumber in units of beta [1].
    resolution : float
        Panels per ``min(beta, 2 pi / max|xi|)`` [1].

    Returns
    -------
    ndarray of complex
        W [m].
    """
    _check_beam(speed, EI, m, k, c, omega)
    xi_arr = np.asarray(xi, dtype=float)
    beta = (k / (4.0 * EI)) ** 0.25
    xmax = float(np.abs(xi_arr).max(initial=0.0))
    h = min(beta, 2 * np.pi / xmax if xmax > 0 else beta) / resolution
    kmax = cutoff * beta
    n_panels = int(np.ceil(kmax / h))
    edges = np.linspace(-kmax, kmax, 2 * n_panels + 1)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[:-1] + edges[1:])
    kappa = (mid[:, None] + half[:, None] * _GL_X[None, :]).ravel()
    weight = (half[:, None] * _GL_W[None, :]).ravel()
    D = (
        EI * kappa**4
        - m * speed**2 * kappa**2
        + 2 * omega * m * speed * kappa
        + k
        - m * omega**2
        + 1j * c * (omega - speed * kappa)
    )
    g = weight / D
    flat = xi_arr.ravel()
    out = np.empty(flat.size, dtype=complex)
    chunk = max(1, int(2e6 // kappa.size))
    for i in range(0, flat.size, chunk):
        out[i : i + chunk] = np.exp(1j * np.outer(flat[i : i + chunk], kappa)) @ g
    return (-load / (2 * np.pi) * out).reshape(xi_arr.shape)


def fourier_convergence(
    xi: np.ndarray,
    load: float,
    speed: float,
    EI: float,
    m: float,
    k: float,
    c: float,
    omega: float = 0.0,
    *,
    levels: tuple[tuple[float, float], ...] = (
        (100.0, 1.0),
        (200.0, 2.0),
        (400.0, 4.0),
        (800.0, 8.0),
    ),
) -> list[dict[str, float]]:
    """Convergence of :func:`moving_load_deflection_fourier` in its integration parameters.

    Returns, for each ``(cutoff, resolution)`` level, the relative change
    ``max|W_level - W_previous| / max|W_level|`` against the previous level and the relative
    difference to the residue solution, both as maxima over ``xi``.

    Returns
    -------
    list of dict
        Keys ``cutoff``, ``resolution``, ``rel_change`` (NaN for the first level),
        ``rel_diff_residue``.
    """
    ref = moving_load_deflection(xi, load, speed, EI, m, k, c, omega)
    scale = np.abs(ref).max()
    rows, prev = [], None
    for cutoff, resolution in levels:
        W = moving_load_deflection_fourier(
            xi, load, speed, EI, m, k, c, omega, cutoff=cutoff, resolution=resolution
        )
        change = float("nan") if prev is None else float(np.abs(W - prev).max() / scale)
        rows.append(
            {
                "cutoff": cutoff,
                "resolution": resolution,
                "rel_change": change,
                "rel_diff_residue": float(np.abs(W - ref).max() / scale),
            }
        )
        prev = W
    return rows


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
            "method": "hsrdyna.steady.analytic: linearised frequency-domain steady state (docs/model.md §9)"
        },
    )
    return ds
