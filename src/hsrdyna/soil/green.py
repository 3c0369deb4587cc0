"""Surface Green's function ``H(r, f)`` of a layered soil (Hankel transform of the flexibility).

``H(r, f)`` [m/N] is the complex vertical displacement of the surface (positive down) at the
horizontal distance ``r`` from a unit vertical harmonic point load on the surface (positive
down), time dependence ``exp(+i omega t)``:

    H(r, omega) = 1/(2 pi) int_0^inf Hhat(k, omega) J0(k r) k dk,

with ``Hhat`` from :func:`hsrdyna.soil.flexibility.surface_flexibility`.

Method
------
1. The large-``k`` asymptote of the top material is subtracted and added back analytically:
   ``Hhat_a = (1 - nu)/mu* [1/k + b1 k_s^2/(k^2 + kappa^2)^{3/2}]`` whose transform is
   ``(1 - nu)/(2 pi mu*) [1/r + b1 k_s^2 exp(-kappa r)/kappa]`` (the first term is Boussinesq's
   solution with the complex modulus of that frequency; ``b1`` is the exact second coefficient
   of Lamb's flexibility at large ``k``, ``k_s^2 = rho omega^2/mu*``, ``kappa = |k_s|``). The
   remainder decays like ``k^-5`` (homogeneous) or ``exp(-2 k h_top)`` (layered).
2. The remainder is integrated with Gauss-Legendre panels on one wavenumber grid shared by all
   frequencies: geometric panels (width ``POLE_PANEL * beta_min * k``) where the poles need it,
   capped at ``J0_PANEL`` periods of ``J0(k r_max)``. Each frequency uses the panels up to
   ``k_max = KMAX_SHEAR * omega / C_s,min + KMAX_LAYER / h_top``.
3. The ``J0(k r)`` matrix is built once (in chunks of ``k``) and applied to all frequencies as
   one matrix product.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.special import j0

from hsrdyna.soil.flexibility import surface_flexibility
from hsrdyna.soil.layers import Layer, Soil

__all__ = ["surface_green", "GreenOptions", "lamb_b1"]

from dataclasses import dataclass


@dataclass(frozen=True)
class GreenOptions:
    """Discretisation of the Hankel transform (defaults from the convergence study in docs/soil.md).

    Parameters
    ----------
    nodes : int
        Gauss-Legendre nodes per panel.
    j0_panel : float
        Panel width cap in periods of ``J0(k r_max)`` (``2 pi / r_max`` per period).
    pole_panel : float
        Panel width near a pole, in units of ``beta_min k``.
    kmax_shear : float
        Truncation: ``k_max = kmax_shear * omega / C_s,min + kmax_layer / h_top``.
    kmax_layer : float
        See ``kmax_shear`` [1]; not used for a homogeneous half-space.
    chunk : int
        Wavenumber nodes per chunk of the ``J0`` matrix (memory bound).
    """

    nodes: int = 8
    j0_panel: float = 1.0
    pole_panel: float = 1.0
    kmax_shear: float = 6.0
    kmax_layer: float = 20.0
    chunk: int = 4096


#: Smallest damping ratio the quadrature accepts (the poles sit ``~beta k`` off the real axis).
MIN_DAMPING = 1.0e-3

_BATCH_POINTS = 200_000


def lamb_b1(layer: Layer) -> float:
    """Second coefficient of the homogeneous flexibility at large ``k``.

    ``Hhat = (1 - nu)/(mu k) [1 + b1 (k_s/k)^2 + O(k^-4)]`` with ``q = C_s^2/C_p^2``:
    ``b1 = -q/2 + (q^2 - 2 q + 3)/(4 (1 - q))`` (expansion of Lamb's denominator).
    """
    q = (layer.shear_wave_speed / layer.compression_wave_speed) ** 2
    return -q / 2.0 + (q * q - 2.0 * q + 3.0) / (4.0 * (1.0 - q))


def _panels(k_lo: float, k_hi: float, width_j0: float, rel_pole: float) -> np.ndarray:
    """Panel edges 0 < ... >= k_hi: uniform below k_lo, geometric, then uniform at width_j0."""
    edges = [0.0]
    w0 = min(width_j0, k_lo, rel_pole * k_lo) if k_lo > 0 else width_j0
    n0 = max(int(np.ceil(k_lo / w0)), 1) if k_lo > 0 else 0
    if n0:
        edges.extend(np.linspace(0.0, k_lo, n0 + 1)[1:].tolist())
    k = edges[-1]
    # geometric part: width rel_pole * k until it reaches width_j0
    if k > 0 and rel_pole * k < width_j0 and k < k_hi:
        k_cap = min(width_j0 / rel_pole, k_hi)
        q = 1.0 + rel_pole
        m = int(np.ceil(np.log(k_cap / k) / np.log(q)))
        geo = k * q ** np.arange(1, m + 1)
        edges.extend(geo.tolist())
        k = edges[-1]
    if k < k_hi:
        m = int(np.ceil((k_hi - k) / width_j0))
        edges.extend((k + width_j0 * np.arange(1, m + 1)).tolist())
    return np.asarray(edges)


def surface_green(
    layers: Any,
    distance_m: Any,
    frequency_hz: Any,
    *,
    options: GreenOptions | None = None,
) -> np.ndarray:
    """Surface Green's function ``H(r, f)`` [m/N] of a layered soil.

    Parameters
    ----------
    layers : list of dict or Soil
        ``soil.layers`` of the config (top first, last ``thickness: null``) or a ``Soil``.
    distance_m : array_like, 1-D
        Horizontal distances ``r > 0`` [m] from the load (``r = 0`` is singular: refused).
    frequency_hz : array_like, 1-D
        Frequencies ``f`` [Hz] (finite; ``f < 0`` gives the complex conjugate of ``|f|``).
    options : GreenOptions, optional
        Discretisation; the defaults meet 1 % (see docs/soil.md).

    Returns
    -------
    numpy.ndarray of complex, shape (len(distance_m), len(frequency_hz))
        Vertical surface displacement, positive down, per unit downward point load, for time
        dependence ``exp(+i 2 pi f t)``.

    Raises
    ------
    ValueError
        ``r <= 0`` or not finite, a frequency not finite, a damping ratio below
        ``MIN_DAMPING`` in a layer (the real-axis quadrature needs the poles off the axis).
    """
    opt = options or GreenOptions()
    soil = Soil.from_config(layers)
    r = np.atleast_1d(np.asarray(distance_m, dtype=float))
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    if r.ndim != 1 or f.ndim != 1:
        raise ValueError("distance_m and frequency_hz must be 1-D arrays")
    bad = ~(np.isfinite(r) & (r > 0.0))
    if np.any(bad):
        raise ValueError(
            f"distance_m = {r[bad][0]!r}: finite distances > 0 [m] are required "
            "(H is singular like 1/r at the load)"
        )
    if not np.all(np.isfinite(f)):
        raise ValueError(f"frequency_hz = {f[~np.isfinite(f)][0]!r}: finite values are required")
    for i, layer in enumerate(soil.layers):
        if layer.damping_ratio < MIN_DAMPING:
            raise ValueError(
                f"soil.layers[{i}].damping_ratio = {layer.damping_ratio!r}: surface_green needs "
                f">= {MIN_DAMPING} (the poles of the flexibility must lie off the real axis)"
            )
    out = np.empty((r.size, f.size), dtype=complex)
    if r.size == 0 or f.size == 0:
        return out

    top = soil.layers[0]
    nu0 = top.poisson_ratio
    b1 = lamb_b1(top)
    cs_min = min(layer.shear_wave_speed for layer in soil.layers)
    cp_max = max(layer.compression_wave_speed for layer in soil.layers)
    beta_min = min(layer.damping_ratio for layer in soil.layers)
    h_top = soil.layers[0].thickness

    fa, inv = np.unique(np.abs(f), return_inverse=True)
    w = 2.0 * np.pi * fa
    kmax = opt.kmax_shear * w / cs_min
    if h_top is not None:
        kmax = kmax + opt.kmax_layer / h_top
    r_max = float(r.max())
    width_j0 = opt.j0_panel * 2.0 * np.pi / r_max
    wpos = w[w > 0]
    k_lo = 0.5 * float(wpos.min()) / cp_max if wpos.size else 0.0

    # analytic part: Boussinesq with the complex modulus + the b1 correction
    mu0 = top.shear_modulus(w)  # (nf,)
    ks2 = top.density * w * w / mu0
    kappa = np.sqrt(np.abs(ks2))
    kap_safe = np.where(kappa > 0, kappa, 1.0)
    c0 = (1.0 - nu0) / mu0
    h_an = (
        c0[None, :]
        / (2.0 * np.pi)
        * (
            1.0 / r[:, None]
            + b1 * ks2[None, :] * np.where(kappa > 0, np.exp(-np.outer(r, kappa)) / kap_safe, 0.0)
        )
    )

    needs = (kmax > 0) & ~((h_top is None) & (w == 0.0))  # homogeneous static: exact already
    h_num = np.zeros((r.size, fa.size), dtype=complex)
    if np.any(needs):
        edges = _panels(k_lo, float(kmax[needs].max()), width_j0, opt.pole_panel * beta_min)
        x, wt = np.polynomial.legendre.leggauss(opt.nodes)
        a = edges[:-1, None]
        b = edges[1:, None]
        nodes = (0.5 * (b - a) * x[None, :] + 0.5 * (a + b)).ravel()
        weights = (0.5 * (b - a) * wt[None, :]).ravel()
        # number of nodes per frequency: whole panels whose left edge is below k_max
        n_f = np.searchsorted(edges[:-1], kmax, side="left") * opt.nodes
        n_f = np.where(needs, np.maximum(n_f, opt.nodes), 0)
        nk = int(n_f.max())
        g = np.zeros((nk, fa.size), dtype=complex)
        # flexibility in batches of frequencies (memory bound ~ 2e5 points per call)
        batches: list[list[int]] = [[]]
        count = 0
        for jf in np.flatnonzero(needs).tolist():
            if batches[-1] and count + n_f[jf] > _BATCH_POINTS:
                batches.append([])
                count = 0
            batches[-1].append(jf)
            count += int(n_f[jf])
        for batch in batches:
            if not batch:
                continue
            kk = np.concatenate([nodes[: n_f[j]] for j in batch])
            ww = np.concatenate([np.full(n_f[j], w[j]) for j in batch])
            hh = surface_flexibility(soil, kk, ww)
            pos = 0
            for j in batch:
                n = int(n_f[j])
                kj = kk[pos : pos + n]
                ha = c0[j] * (1.0 / kj + b1 * ks2[j] / (kj * kj + kappa[j] ** 2) ** 1.5)
                g[:n, j] = (hh[pos : pos + n] - ha) * kj * weights[:n] / (2.0 * np.pi)
                pos += n
        for s in range(0, nk, opt.chunk):
            e = min(s + opt.chunk, nk)
            jm = j0(np.outer(r, nodes[s:e]))
            h_num += jm @ g[s:e].real + 1j * (jm @ g[s:e].imag)
    res = (h_an + h_num)[:, inv]
    neg = f < 0.0
    res[:, neg] = np.conj(res[:, neg])
    out[:] = res
    return out
