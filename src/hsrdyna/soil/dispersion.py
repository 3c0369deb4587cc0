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


def fundamental_phase_velocity(layers: Any, frequency_hz: Any) -> np.ndarray:
    """Phase velocity [m/s] of the fundamental Rayleigh mode at ``frequency_hz`` (disba).

    Damping is ignored (elastic speeds). A homogeneous half-space returns ``c_R`` everywhere
    without calling disba.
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
    from disba import PhaseDispersion  # numba compilation on the first call (cached on disk)

    cs_min = min(layer.shear_wave_speed for layer in soil.layers)
    pd = PhaseDispersion(*_model(soil), dc=min(0.005, cs_min / 1000.0 / 100.0))
    order = np.argsort(1.0 / f)
    periods = 1.0 / f[order]
    curve = pd(periods, mode=0, wave="rayleigh")
    if curve.period.size != periods.size:
        raise ValueError(
            "disba found no fundamental Rayleigh mode at some frequencies of "
            f"{f.min():g}..{f.max():g} Hz for this soil"
        )
    out = np.empty_like(f)
    out[order] = curve.velocity * 1000.0
    return out


def lowest_wave_speed(layers: Any) -> float:
    """The lowest wave speed ``c_min`` [m/s] of a soil.

    The minimum over 1-100 Hz (``F_BAND_HZ``) of the fundamental Rayleigh mode's phase velocity:
    ``c_R`` of the half-space for a homogeneous soil (Rayleigh's equation), else from disba on
    100 log-spaced frequencies, refined by a bounded scalar minimisation around the smallest
    sample (the curve is smooth).
    """
    soil = Soil.from_config(layers)
    if soil.is_homogeneous:
        top = soil.layers[0]
        return rayleigh_wave_speed(top.shear_wave_speed, top.compression_wave_speed)
    f = np.geomspace(F_BAND_HZ[0], F_BAND_HZ[1], 100)
    c = fundamental_phase_velocity(soil, f)
    i = int(np.argmin(c))
    if i in (0, f.size - 1):
        return float(c[i])
    lo, hi = math.log(f[i - 1]), math.log(f[i + 1])
    res = minimize_scalar(
        lambda x: float(fundamental_phase_velocity(soil, [math.exp(x)])[0]),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-6},
    )
    return float(min(res.fun, c[i]))
