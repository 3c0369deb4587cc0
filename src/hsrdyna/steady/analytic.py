"""Closed-form solutions of the rail on a Kelvin foundation, and the conventions of the
frequency-domain steady state (docs/model.md §9; the coupled steady state itself is
:mod:`hsrdyna.steady.coupled`).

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

import numpy as np

from hsrdyna.units import KMH_PER_M_PER_S

__all__ = [
    "winkler_deflection",
    "critical_speed",
    "characteristic_roots",
    "moving_load_deflection",
    "moving_load_deflection_fourier",
    "fourier_convergence",
    "fryba_undamped_deflection",
    "timoshenko_moving_load_deflection",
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


def timoshenko_moving_load_deflection(
    xi: np.ndarray | float,
    load: float,
    speed: float,
    rail: object,
    k: float,
    c: float,
    omega: float = 0.0,
) -> np.ndarray:
    """:func:`moving_load_deflection` for a Timoshenko rail (shear and rotary inertia).

    In the moving frame the Fourier transform of the deflection is
    ``-P / (D_T(kappa, w) + k + i c w)`` with the convected frequency ``w = Omega - V kappa``
    and ``D_T`` :func:`hsrdyna.physics.timoshenko.timoshenko_dynamic_stiffness`. Written as
    ``N / Q`` with ``N = EI kappa^2 + kGA - rhoI w^2`` and
    ``Q = (kGA kappa^2 + k + i c w - m w^2) N - (kGA kappa)^2`` (a quartic in kappa), the
    integral is a sum of residues: ``W = -i P sum_{Im r > 0} N(r) exp(i r xi) / Q'(r)`` ahead
    (``xi >= 0``) and ``+i P sum_{Im r < 0} ...`` behind.

    Parameters
    ----------
    xi, load, speed, k, c, omega
        As for :func:`moving_load_deflection` (xi [m], P [N] downward, V [m/s], k [N/m^2],
        c [N s/m^2], Omega [rad/s]).
    rail : hsrdyna.physics.timoshenko.TimoshenkoRail

    Returns
    -------
    ndarray of complex
        W [m], positive upward.

    Raises
    ------
    ValueError
        If the roots do not split 2 + 2 across the real axis (no decaying steady state).
    """
    P = np.polynomial.Polynomial
    EI, kga, m, ri = (
        rail.bending_stiffness,
        rail.shear_stiffness,
        rail.mass_per_length,
        rail.rotary_inertia,
    )
    w = P([omega, -speed])
    kap = P([0.0, 1.0])
    N = EI * kap**2 + kga - ri * w**2
    Q = (kga * kap**2 + k + 1j * c * w - m * w**2) * N - (kga * kap) ** 2
    r = Q.roots()
    scale = np.abs(r).max()
    up = r.imag > 1e-9 * scale
    if np.any(np.abs(r.imag) <= 1e-9 * scale) or up.sum() != 2:
        raise ValueError(
            f"no decaying steady state of the Timoshenko rail at V = {speed:.6g} m/s, "
            f"Omega = {omega:.6g} rad/s, c = {c:.6g} N s/m^2: roots "
            f"{np.array2string(r, precision=4)} do not split 2 + 2 across the real axis"
        )
    res = N(r) / Q.deriv()(r)
    x = np.asarray(xi, dtype=float)[..., None]
    ahead = -1j * load * np.sum(np.where(up, res * np.exp(1j * r * np.maximum(x, 0)), 0), axis=-1)
    behind = 1j * load * np.sum(np.where(~up, res * np.exp(1j * r * np.minimum(x, 0)), 0), axis=-1)
    return np.where(np.asarray(xi) >= 0, ahead, behind)
