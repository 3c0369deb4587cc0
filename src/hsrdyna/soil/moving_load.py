"""Steady response of an infinite track on the layered soil to loads moving at constant speed,
and the critical speed.

The track (:mod:`hsrdyna.soil.track_on_soil`: :class:`TrackOnSoil`, its
:meth:`TrackOnSoil.from_config` and :func:`track_dynamic_stiffness`) and the wavenumber grid
(:mod:`hsrdyna.soil.wavenumber`: :class:`WavenumberGrid`) are importable from here too. The
model, per rail (each rail carries half of the track mass and of the soil strip):

* the rail, with dynamic stiffness ``R(k, omega)`` per unit length [N/m^2]: Euler-Bernoulli
  ``EI k^4 - m omega^2`` by default, or any callable of ``(k, omega)`` (a Timoshenko rail's);
* the Kelvin layer ``k_f + i omega c_f`` [N/m^2] (rail pads, sleepers and ballast of the
  configuration's continuous foundation);
* half the smeared track mass ``M / 2`` [kg/m] (sleepers and ballast of both rails, ``M``);
* half the dynamic stiffness of the soil under the track's strip, ``K(k, omega) / 2``
  (:func:`hsrdyna.soil.strip.strip_stiffness`).

A load ``P delta(x - V t)`` (downward) has, in the moving frame ``xi = x - V t``, the
components ``exp(i k xi)`` at ``omega = -k V``; the rail's downward displacement is

    u(xi) = (1 / 2 pi) int P exp(i k xi) / D(k) dk,
    D = R + k_f* Z / (k_f* + Z),  k_f* = k_f + i omega c_f,  Z = K / 2 - (M / 2) omega^2.

``D(-k) = conj D(k)`` (hysteretic soil damping with ``sgn omega``), so
``u(xi) = (1 / pi) Re int_0^inf exp(i k xi) P / D(k) dk``. Several loads ``P_j`` at offsets
``d_j`` superpose in the wavenumber domain: ``P -> sum_j P_j exp(-i k d_j)``.

Numerics (:class:`hsrdyna.soil.wavenumber.WavenumberGrid`; convergence in
``docs/critical_speed.md`` and ``tests/test_critical_speed.py``):

* the static Euler-Bernoulli beam on the Kelvin spring, ``1 / (EI k^4 + k_f)``, is subtracted
  from ``1 / D`` and added back in closed form (Winkler's ``(beta / 2 k_f) exp(-beta |xi|)
  (cos beta |xi| + sin beta |xi|)``): for an Euler-Bernoulli rail the remainder falls as
  ``k^-6`` and its truncation at ``k_max`` does not show (``k_max`` 12 -> 24 changes the
  peak displacement by 2e-6);
* the soil's ``K`` is computed at log-spaced wavenumbers (12 per decade for a homogeneous
  half-space, whose ``K / |k|`` depends on ``k b`` only; 48 per decade for a layered soil,
  whose ``K(k, -k V)`` has sharp modal features once ``V`` exceeds a layer's wave speeds) and
  interpolated (cubic spline of ``k / K`` in ``ln k``) onto the transform's nodes;
* the transform: 8-point Gauss-Legendre panels, geometric (ratio 2) from ``k_min = 1e-6``
  (the integrand has a logarithmic singularity at ``k = 0``, the half-space's static
  line-load flexibility; the dropped ``int_0^{k_min}`` is about 1e-6 of the result), then
  uniform panels of ``0.05 1/m`` up to ``k_fine = 6 1/m`` (where the track-soil resonances
  lie; narrower when ``3 / max|xi|`` asks for it, so that ``exp(i k xi)`` is resolved), then
  ``0.5 1/m`` up to ``k_max = 12 1/m``.

A Timoshenko (or any) rail passed as ``rail_stiffness`` goes through the same subtraction;
its remainder then falls only as ``1 / (kappa G A k^2)``, whose truncation misses about
``1 / (pi kappa G A k_max)`` per newton under the load (1.1e-10 m/N with the UIC60 values at
``k_max = 12``, 0.8 % of the default track's displacement): raise ``k_max`` for it.

Conventions: loads positive **downward**; :func:`rail_deflection` returns the rail's
displacement positive **upward** like every displacement in hsrdyna (negative under the load);
:func:`max_rail_displacement` returns the largest **downward** displacement as a positive
number [m].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize_scalar

from hsrdyna.soil.strip import strip_stiffness_on_nodes
from hsrdyna.soil.track_on_soil import (
    DEFAULT_SOIL_LAYERS,
    DEFAULT_TRACK_MASS_PER_LENGTH,
    DEFAULT_TRACK_WIDTH,
    EulerBernoulliRail,
    RailStiffness,
    TrackOnSoil,
    _finite_positive,
    track_dynamic_stiffness,
)
from hsrdyna.soil.wavenumber import (
    WavenumberGrid,
    cached_strip_nodes,
    is_homogeneous,
)

__all__ = [
    "DEFAULT_TRACK_MASS_PER_LENGTH",
    "DEFAULT_TRACK_WIDTH",
    "DEFAULT_SOIL_LAYERS",
    "RailStiffness",
    "EulerBernoulliRail",
    "TrackOnSoil",
    "WavenumberGrid",
    "track_dynamic_stiffness",
    "rail_deflection",
    "max_rail_displacement",
    "unit_load_peak",
    "critical_speed",
    "critical_speed_report",
    "kelvin_only_max_rail_displacement",
    "lowest_wave_speed_of",
]


def lowest_wave_speed_of(soil: Any) -> float:
    """``c_min`` of a soil [m/s] (:func:`hsrdyna.soil.dispersion.lowest_wave_speed`)."""
    from hsrdyna.soil.dispersion import lowest_wave_speed

    return float(lowest_wave_speed(soil))


# --------------------------------------------------------------------------------------------
def _check_speed(speed: Any, name: str = "speed_m_s") -> float:
    return _finite_positive(name, speed, allow_zero=True)


def _check_speeds(speeds: Any, name: str) -> np.ndarray:
    try:
        v = np.atleast_1d(np.asarray(speeds, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {speeds!r:.80}: must be a list of numbers") from None
    if v.ndim != 1 or v.size == 0:
        raise ValueError(f"{name} = {speeds!r:.80}: must be a non-empty 1-D list of speeds")
    bad = ~np.isfinite(v) | (v < 0)
    if bad.any():
        raise ValueError(
            f"{name}: value {v[bad][0]!r} at index {int(np.flatnonzero(bad)[0])} must be a "
            "finite number >= 0"
        )
    return v


class _Solver:
    """The wavenumber-domain quantities of one track at one speed (reused for many xi)."""

    def __init__(self, track: TrackOnSoil, speed: float, xi_extent: float) -> None:
        g = track.grid
        flex = track.flexibility
        if flex is None:
            from hsrdyna.soil.flexibility import surface_flexibility

            flex = surface_flexibility
        ks = g.soil_wavenumbers(layered=not is_homogeneous(track.soil))
        ky, wy = cached_strip_nodes(tuple(ks), track.track_width, g.strip_refine)
        K_soil = strip_stiffness_on_nodes(
            track.soil, ks, -ks * speed, track.track_width, ky, wy, flex
        )
        spline_re = CubicSpline(np.log(ks), (ks / K_soil).real)
        spline_im = CubicSpline(np.log(ks), (ks / K_soil).imag)
        k, w = g.transform_nodes(xi_extent)
        lk = np.log(k)
        K = k / (spline_re(lk) + 1j * spline_im(lk))
        self.k, self.weight = k, w
        D = track_dynamic_stiffness(track, k, -k * speed, K)
        self.kernel = 1.0 / D
        # subtract the static Euler-Bernoulli beam on the Kelvin spring, EI k^4 + k_f, whose
        # transform is known in closed form (Winkler): for an Euler-Bernoulli rail the rest
        # falls as k^-6 and its truncation at k_max vanishes
        kw = track.foundation_stiffness
        self.kernel = self.kernel - 1.0 / (track.bending_stiffness * k**4 + kw)
        self.winkler = ((kw / (4.0 * track.bending_stiffness)) ** 0.25, kw)

    def spectrum(self, offsets: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """Quadrature weights times ``sum_j P_j exp(-i k d_j) (1/D - 1/D_W)`` at the nodes."""
        return (np.exp(-1j * np.outer(self.k, offsets)) @ loads) * self.weight * self.kernel

    def displacement(
        self, xi: np.ndarray, offsets: np.ndarray, loads: np.ndarray, g: np.ndarray | None = None
    ) -> np.ndarray:
        """Downward rail displacement [m] at ``xi`` under loads [N, down] at ``offsets``."""
        if g is None:
            g = self.spectrum(offsets, loads)
        xi = np.asarray(xi, dtype=float)
        flat = xi.ravel()
        out = np.empty(flat.size)
        chunk = max(1, int(4e6 // self.k.size))
        for i in range(0, flat.size, chunk):
            out[i : i + chunk] = (np.exp(1j * np.outer(flat[i : i + chunk], self.k)) @ g).real
        out /= np.pi
        beta, kw = self.winkler
        bx = beta * np.abs(flat[:, None] - offsets[None, :])
        static = (beta / (2.0 * kw)) * np.exp(-bx) * (np.cos(bx) + np.sin(bx))
        out += static @ loads
        return out.reshape(xi.shape)

    def peak(
        self, offsets: np.ndarray, loads: np.ndarray, lo: float, hi: float, step: float = 0.25
    ) -> float:
        """Largest downward displacement [m] over ``lo <= xi <= hi``: on a grid of ``step``,
        then refined by a bounded scalar maximisation around the grid's best point."""
        g = self.spectrum(offsets, loads)
        n = max(3, int(math.ceil((hi - lo) / step)) + 1)
        xi = np.linspace(lo, hi, n)
        u = self.displacement(xi, offsets, loads, g)
        i = int(np.argmax(u))
        a, b = xi[max(i - 1, 0)], xi[min(i + 1, n - 1)]
        res = minimize_scalar(
            lambda x: -float(self.displacement(np.array([x]), offsets, loads, g)[0]),
            bounds=(a, b),
            method="bounded",
            options={"xatol": 1e-3},
        )
        return float(max(-res.fun, u[i]))


def rail_deflection(
    track: TrackOnSoil,
    speed_m_s: float,
    xi: np.ndarray | float,
    *,
    load: float = 1.0,
) -> np.ndarray:
    """Steady rail deflection under one load moving at constant speed.

    Parameters
    ----------
    track : TrackOnSoil
    speed_m_s : float
        Load speed V [m/s], >= 0, in the +x direction.
    xi : float or ndarray
        Position relative to the load, ``xi = x - V t``, positive ahead of it [m].
    load : float
        P [N], positive downward.

    Returns
    -------
    ndarray, shape of ``xi``
        Rail displacement [m], positive **upward** (negative under a downward load).
    """
    V = _check_speed(speed_m_s)
    xi_arr = np.asarray(xi, dtype=float)
    if not np.all(np.isfinite(xi_arr)):
        raise ValueError("xi: every position must be finite [m]")
    extent = float(np.abs(xi_arr).max(initial=1.0))
    solver = _Solver(track, V, extent)
    return -solver.displacement(xi_arr, np.zeros(1), np.array([float(load)]))


def _loads(wheel_offsets: Any, wheel_loads: Any) -> tuple[np.ndarray, np.ndarray]:
    d = np.atleast_1d(np.asarray(wheel_offsets, dtype=float))
    P = np.atleast_1d(np.asarray(wheel_loads, dtype=float))
    if d.ndim != 1 or d.size == 0 or not np.all(np.isfinite(d)):
        raise ValueError(f"wheel_offsets = {wheel_offsets!r:.80}: a non-empty list of finite m")
    if P.shape == (1,) and d.size > 1:
        P = np.full(d.size, P[0])
    if P.shape != d.shape or not np.all(np.isfinite(P)):
        raise ValueError(
            f"wheel_loads = {wheel_loads!r:.80}: finite [N], one per wheel offset ({d.size})"
        )
    return d, P


def max_rail_displacement(
    track: TrackOnSoil,
    speeds_m_s: Sequence[float] | np.ndarray,
    wheel_offsets: Sequence[float] | np.ndarray,
    wheel_loads: Sequence[float] | np.ndarray,
    *,
    margin: float = 10.0,
) -> np.ndarray:
    """Largest downward rail displacement under a set of moving loads, per speed.

    Parameters
    ----------
    track : TrackOnSoil
    speeds_m_s : sequence of float
        Speeds V [m/s], each finite and >= 0.
    wheel_offsets : sequence of float
        Load positions relative to a common moving origin [m] (positive ahead).
    wheel_loads : sequence of float
        Loads per rail [N], positive downward (one per offset, or one for all).
    margin : float
        The maximum is sought over ``min(d) - margin <= xi <= max(d) + margin`` [m].

    Returns
    -------
    ndarray, shape (n_speeds,)
        ``max_xi u(xi)`` [m]: the largest **downward** rail displacement, a positive number
        for downward loads.
    """
    V = _check_speeds(speeds_m_s, "speeds_m_s")
    d, P = _loads(wheel_offsets, wheel_loads)
    lo, hi = float(d.min() - margin), float(d.max() + margin)
    extent = float(max(abs(lo - d.max()), abs(hi - d.min())))
    out = np.empty(V.size)
    for i, v in enumerate(V):
        out[i] = _Solver(track, float(v), extent).peak(d, P, lo, hi)
    return out


def kelvin_only_max_rail_displacement(
    track: TrackOnSoil,
    speeds_m_s: Sequence[float] | np.ndarray,
    wheel_offsets: Sequence[float] | np.ndarray,
    wheel_loads: Sequence[float] | np.ndarray,
    *,
    margin: float = 10.0,
) -> np.ndarray:
    """The one-way model's counterpart of :func:`max_rail_displacement`: the Euler-Bernoulli
    rail on its Kelvin foundation on rigid ground (no track mass, no soil), by the residue
    solution :func:`hsrdyna.steady.moving_load_deflection`. Largest downward displacement [m],
    positive, per speed."""
    from hsrdyna.steady import moving_load_deflection

    V = _check_speeds(speeds_m_s, "speeds_m_s")
    d, P = _loads(wheel_offsets, wheel_loads)
    lo, hi = float(d.min() - margin), float(d.max() + margin)
    xi = np.linspace(lo, hi, max(3, int(math.ceil((hi - lo) / 0.25)) + 1))
    out = np.empty(V.size)
    args = (
        track.bending_stiffness,
        track.rail_mass_per_length,
        track.foundation_stiffness,
        track.foundation_damping,
    )

    def u(x: np.ndarray, v: float) -> np.ndarray:
        w = moving_load_deflection(x[:, None] - d[None, :], 1.0, v, *args).real
        return -(w @ P)

    for i, v in enumerate(V):
        ug = u(xi, float(v))
        j = int(np.argmax(ug))
        res = minimize_scalar(
            lambda x, v=float(v): -float(u(np.array([x]), v)[0]),
            bounds=(xi[max(j - 1, 0)], xi[min(j + 1, xi.size - 1)]),
            method="bounded",
            options={"xatol": 1e-3},
        )
        out[i] = max(-res.fun, ug[j])
    return out


def unit_load_peak(track: TrackOnSoil, speed_m_s: float, *, half_window: float = 10.0) -> float:
    """Largest downward rail displacement [m/N] under one unit load at speed V [m/s]."""
    V = _check_speed(speed_m_s)
    solver = _Solver(track, V, 2.0 * half_window)
    return solver.peak(np.zeros(1), np.ones(1), -half_window, half_window)


def critical_speed(
    track: TrackOnSoil,
    *,
    speed_range_m_s: tuple[float, float] | None = None,
    n_scan: int = 16,
    rtol: float = 1e-3,
) -> float:
    """The critical speed [m/s]: the speed of the largest rail displacement of one load.

    A scan of :func:`unit_load_peak` at ``n_scan`` geometrically spaced speeds over
    ``speed_range_m_s`` (default ``0.3 c_min .. 2 c_min``, ``c_min`` the soil's lowest wave
    speed), then a bounded scalar maximisation between the neighbours of the scan's best speed
    (``scipy.optimize.minimize_scalar``, tolerance ``rtol`` of the speed).

    Raises
    ------
    ValueError
        If the maximum lies at an end of the range (no interior maximum: give a wider range).
    """
    if speed_range_m_s is None:
        c = lowest_wave_speed_of(track.soil)
        speed_range_m_s = (0.3 * c, 2.0 * c)
    lo, hi = (_finite_positive("speed_range_m_s", v) for v in speed_range_m_s)
    if not hi > lo:
        raise ValueError(f"speed_range_m_s = {speed_range_m_s!r}: needs low < high")
    V = np.geomspace(lo, hi, int(n_scan))
    f = np.array([unit_load_peak(track, float(v)) for v in V])
    for _ in range(2):  # the maximum at the high end: carry the scan on, twice at most
        if int(np.argmax(f)) != V.size - 1:
            break
        more = V[-1] * (V[-1] / V[-2]) ** np.arange(1, n_scan // 2 + 1)
        V = np.concatenate([V, more])
        f = np.concatenate([f, [unit_load_peak(track, float(v)) for v in more]])
    i = int(np.argmax(f))
    if i == 0 or i == V.size - 1:
        raise ValueError(
            f"speed_range_m_s = ({lo:.6g}, {hi:.6g}): the largest displacement of a unit load "
            f"is at the {'low' if i == 0 else 'high'} end of the scan ({V[0]:.6g} to "
            f"{V[-1]:.6g} m/s); no critical speed inside it"
        )
    res = minimize_scalar(
        lambda v: -unit_load_peak(track, float(v)),
        bounds=(V[i - 1], V[i + 1]),
        method="bounded",
        options={"xatol": rtol * V[i]},
    )
    return float(res.x) if -res.fun >= f[i] else float(V[i])


def critical_speed_report(
    cfg: Any,
    speeds_kmh: Sequence[float] | np.ndarray | None = None,
    *,
    soil: Any = None,
    track_mass_per_length: float | None = None,
    track_width: float | None = None,
    rail_stiffness: RailStiffness | None = None,
) -> dict[str, Any]:
    """The ``hsrdyna critical-speed --json`` object of a configuration.

    Parameters
    ----------
    cfg : hsrdyna.config.Config
        Track (rail, foundation), train and vehicle (static wheel loads at their offsets).
    speeds_kmh : sequence of float, optional
        Speeds [km/h], finite, >= 0, not empty; default 50 to 500 step 10.
    soil, track_mass_per_length, track_width, rail_stiffness
        As :meth:`TrackOnSoil.from_config`.

    Returns
    -------
    dict
        ``speed_kmh`` (list), ``rail_displacement_max_m`` (list: the largest downward rail
        displacement under the train's static wheel loads, positive [m]),
        ``critical_speed_kmh`` (of one unit load), ``c_min_m_s`` (the soil's lowest wave
        speed).
    """
    from hsrdyna.physics.train import train_layout

    if speeds_kmh is None:
        speeds_kmh = np.arange(50.0, 500.0 + 1e-9, 10.0)
    v_kmh = _check_speeds(speeds_kmh, "speeds_kmh")
    track = TrackOnSoil.from_config(
        cfg,
        soil=soil,
        track_mass_per_length=track_mass_per_length,
        track_width=track_width,
        rail_stiffness=rail_stiffness,
    )
    train = train_layout(cfg)
    c_min = lowest_wave_speed_of(track.soil)
    u = max_rail_displacement(track, v_kmh / 3.6, train.wheel_offsets, train.static_wheel_load)
    vcr = critical_speed(track, speed_range_m_s=(0.3 * c_min, 2.0 * c_min))
    return {
        "speed_kmh": [float(v) for v in v_kmh],
        "rail_displacement_max_m": [float(x) for x in u],
        "critical_speed_kmh": float(vcr * 3.6),
        "c_min_m_s": float(c_min),
    }
