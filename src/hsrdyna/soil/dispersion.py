"""Rayleigh wave speeds: the homogeneous closed form and the lowest speed of a layered soil.

``c_min`` of a soil is the minimum over 1-100 Hz of the phase velocity of the fundamental
Rayleigh mode. A homogeneous half-space has no dispersion: ``c_min = c_R``, the root of the
Rayleigh equation. A layered soil uses ``disba`` (Luu 2021, numba-accelerated surf96 / Dunkin
delta matrices), which ignores damping: the elastic speeds ``C_s``, ``C_p`` are used.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from hsrdyna.soil.layers import Soil

__all__ = ["rayleigh_wave_speed", "lowest_wave_speed", "fundamental_phase_velocity", "F_BAND_HZ"]

#: Frequency band [Hz] over which ``c_min`` is taken.
F_BAND_HZ = (1.0, 100.0)


def rayleigh_wave_speed(shear_wave_speed: float, compression_wave_speed: float) -> float:
    """Rayleigh wave speed ``c_R`` [m/s] of a homogeneous elastic half-space.

    The root ``xi = c_R / C_s`` in ``(0, 1)`` of Rayleigh's equation
    ``(2 - xi^2)^2 = 4 sqrt(1 - xi^2) sqrt(1 - q xi^2)``, ``q = C_s^2 / C_p^2``.
    """
    cs = float(shear_wave_speed)
    cp = float(compression_wave_speed)
    if not (cs > 0 and cp > math.sqrt(2.0) * cs * (1 - 1e-12)):
        raise ValueError(
            f"compression_wave_speed = {cp!r}: must be >= sqrt(2) * shear_wave_speed = "
            f"{math.sqrt(2.0) * cs:.6g} (Poisson's ratio in [0, 0.5))"
        )
    q = (cs / cp) ** 2

    def f(xi: float) -> float:
        return (2.0 - xi * xi) ** 2 - 4.0 * math.sqrt(1.0 - xi * xi) * math.sqrt(1.0 - q * xi * xi)

    return cs * brentq(f, 0.5, 1.0 - 1e-15, xtol=1e-15, rtol=1e-15)


def _model(soil: Soil) -> tuple[np.ndarray, ...]:
    """disba's velocity model: thickness [km], C_p [km/s], C_s [km/s], rho [g/cm^3]."""
    thick = [layer.thickness if layer.thickness is not None else 0.0 for layer in soil.layers]
    # the half-space row needs a thickness; disba treats the last row as a half-space
    thick[-1] = max(1.0, 10.0 * sum(thick))
    return (
        np.asarray(thick) / 1000.0,
        np.array([layer.compression_wave_speed for layer in soil.layers]) / 1000.0,
        np.array([layer.shear_wave_speed for layer in soil.layers]) / 1000.0,
        np.array([layer.density for layer in soil.layers]) / 1000.0,
    )


def _disba_curve(soil: Soil, periods: np.ndarray) -> np.ndarray:
    """Fundamental-mode phase velocity [m/s] at ascending ``periods`` [s]; NaN where disba finds
    no trapped root.

    Dunkin's algorithm first, then the fast delta matrix; when a whole call fails, period by
    period. A root is kept only where a trapped (normal) mode can exist: ``0.5 C_s,min < c <
    C_s`` of the half-space (disba can return spurious roots above it when the half-space is
    slower than the layers over it).
    """
    from disba import DispersionError, PhaseDispersion  # numba compilation on the first call

    cs_min = min(layer.shear_wave_speed for layer in soil.layers)
    cs_hs = soil.layers[-1].shear_wave_speed
    dc = min(0.005, cs_min / 1000.0 / 100.0)
    model = _model(soil)
    out = np.full(periods.size, np.nan)
    for algorithm in ("dunkin", "fast-delta"):
        pd = PhaseDispersion(*model, algorithm=algorithm, dc=dc)
        todo = np.flatnonzero(np.isnan(out))
        if todo.size == 0:
            break
        try:
            curve = pd(periods[todo], mode=0, wave="rayleigh")
            found = np.searchsorted(periods[todo], curve.period)
            out[todo[found]] = curve.velocity * 1000.0
        except DispersionError:
            for i in todo.tolist():
                try:
                    c = pd(periods[i : i + 1], mode=0, wave="rayleigh").velocity
                except DispersionError:
                    continue
                if c.size:
                    out[i] = c[0] * 1000.0
        bad = ~((out > 0.5 * cs_min) & (out < cs_hs * (1.0 + 1e-9)))
        out[bad] = np.nan
    return out


def fundamental_phase_velocity(layers: Any, frequency_hz: Any) -> np.ndarray:
    """Phase velocity [m/s] of the fundamental Rayleigh mode at ``frequency_hz`` (disba).

    Damping is ignored (elastic speeds). NaN where the fundamental mode is not a trapped mode
    (phase velocity above the half-space's ``C_s``: possible when the half-space is slower than
    a layer above it) or disba finds no root. A homogeneous half-space returns ``c_R``
    everywhere without calling disba.
    """
    soil = Soil.from_config(layers)
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    if not np.all(np.isfinite(f) & (f > 0)):
        raise ValueError("frequency_hz: finite values > 0 [Hz] are required")
    if soil.is_homogeneous:
        top = soil.layers[0]
        return np.full(
            f.shape, rayleigh_wave_speed(top.shear_wave_speed, top.compression_wave_speed)
        )
    order = np.argsort(1.0 / f, kind="stable")
    out = np.empty_like(f)
    out[order] = _disba_curve(soil, 1.0 / f[order])
    return out


def lowest_wave_speed(layers: Any) -> float:
    """The lowest wave speed ``c_min`` [m/s] of a soil.

    The minimum over 1-100 Hz (``F_BAND_HZ``) of the fundamental Rayleigh mode's phase velocity:
    ``c_R`` of the half-space for a homogeneous soil (Rayleigh's equation), else from disba on
    100 log-spaced frequencies, refined by a bounded scalar minimisation around the smallest
    sample (the curve is smooth). Frequencies where the fundamental mode is not trapped (see
    :func:`fundamental_phase_velocity`) are left out.

    When the fundamental mode is trapped nowhere in the band (a half-space slower than the
    layers above it, where disba finds no normal mode), the smallest Rayleigh speed of any
    layer is returned instead (a conservative bound for the critical-speed check).
    """
    soil = Soil.from_config(layers)
    if soil.is_homogeneous:
        top = soil.layers[0]
        return rayleigh_wave_speed(top.shear_wave_speed, top.compression_wave_speed)
    f = np.geomspace(F_BAND_HZ[0], F_BAND_HZ[1], 100)
    c = fundamental_phase_velocity(soil, f)
    if np.all(np.isnan(c)):
        # no trapped fundamental mode in the band (a half-space slower than the layers above
        # it): the conservative bound, the smallest Rayleigh speed of any layer
        return min(
            rayleigh_wave_speed(layer.shear_wave_speed, layer.compression_wave_speed)
            for layer in soil.layers
        )
    i = int(np.nanargmin(c))
    if i in (0, f.size - 1) or np.isnan(c[i - 1]) or np.isnan(c[i + 1]):
        return float(c[i])
    lo, hi = math.log(f[i - 1]), math.log(f[i + 1])

    def speed(x: float) -> float:
        v = float(fundamental_phase_velocity(soil, [math.exp(x)])[0])
        return v if math.isfinite(v) else float(c[i])

    res = minimize_scalar(speed, bounds=(lo, hi), method="bounded", options={"xatol": 1e-6})
    return float(min(res.fun, c[i]))
