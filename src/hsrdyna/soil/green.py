"""Surface Green's function ``H(r, f)`` of a layered soil (Hankel transform of the flexibility).

``H(r, f)`` [m/N] is the complex vertical displacement of the surface (positive down) at the
horizontal distance ``r`` from a unit vertical harmonic point load on the surface (positive
down), time dependence ``exp(+i omega t)``:

    H(r, omega) = 1/(2 pi) int_0^inf Hhat(k, omega) J0(k r) k dk,

with ``Hhat`` from :func:`hsrdyna.soil.flexibility.surface_flexibility`.

Method (details, figures and limits in docs/soil.md)
------
1. The large-``k`` expansion of the top material's (Lamb) flexibility is subtracted and added
   back analytically: ``Hhat_a = (1 - nu)/mu* [1/k + sum_n c_n (k^2 + kappa^2)^-(n+1/2)]``
   (``n = 1..asymptotic_order``, ``kappa = |k_s|``), whose transform is
   ``(1 - nu)/(2 pi mu*) [1/r + sum_n c_n (r/(2 kappa))^(n-1/2) K_(n-1/2)(kappa r) /
   Gamma(n + 1/2)]``; the first term is Boussinesq's solution with the complex modulus of that
   frequency. The remainder decays like ``k^-9`` (homogeneous) or ``exp(-2 k h_top)``.
2. The remainder is integrated with Gauss-Legendre panels on one wavenumber grid shared by all
   frequencies: geometric panels (width ``pole_panel * beta_min * k``) where a pole of some
   frequency may sit, capped at ``j0_panel`` periods of ``J0(k r_max)``; each frequency is
   truncated at ``k_max = kmax_shear omega / C_s,min + kmax_layer / h_top`` with a smooth
   window from ``taper * k_max``.
3. Per frequency the flexibility is sampled on groups of panels (``interp_nodes`` nodes, width
   ``interp_panel * beta_min * k`` near its own poles and branch points, wider elsewhere) and
   interpolated to the panel nodes.
4. The ``J0(k r)`` matrix is built once (in chunks of ``k``) and applied to all frequencies as
   one matrix product.
5. Homogeneous half-space only: where the result is below ``far_field_switch`` of the static
   term (a deep cancellation on the real axis), it is recomputed by contour deformation
   (Rayleigh residue + the two branch-cut integrals, :func:`_lamb_far_field`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.special import binom, gamma, hankel2, j0, kv

from hsrdyna.soil.flexibility import surface_flexibility
from hsrdyna.soil.layers import Layer, Soil

__all__ = ["surface_green", "GreenOptions", "lamb_coefficients", "MIN_DAMPING"]


#: A homogeneous half-space's values with ``|H|`` below this fraction of the static term
#: ``(1 - nu)/(2 pi mu r)`` are taken from the contour-integral (far-field) form.
FAR_FIELD_SWITCH = 1.0e-10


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
    asymptotic_order : int
        Number of Lagrange-regularised Lamb terms beyond Boussinesq subtracted and added back
        analytically (the remainder then decays like ``k^-(2 N + 3)``).
    interp_nodes : int
        Gauss-Legendre nodes of a flexibility group (interpolated to the fine nodes).
    interp_panel : float
        Group width in the zone of poles and branch points, in units of ``beta_min k``.
    taper : float
        The remainder is multiplied by a smooth (Planck) window from ``taper * k_max`` to
        ``k_max``: no truncation ripple ``~ J0(k_max r)`` at large ``r``.
    far_field_switch : float
        Homogeneous half-space only: values with ``|H|`` below this fraction of the static term
        are recomputed by contour deformation (``_lamb_far_field``); 0 disables it.
    """

    nodes: int = 12
    j0_panel: float = 1.0
    pole_panel: float = 1.0
    kmax_shear: float = 6.0
    kmax_layer: float = 20.0
    chunk: int = 4096
    asymptotic_order: int = 3
    interp_nodes: int = 20
    interp_panel: float = 1.0
    taper: float = 0.7
    far_field_switch: float = FAR_FIELD_SWITCH


#: Smallest damping ratio the quadrature accepts (the poles sit ``~beta k`` off the real axis).
MIN_DAMPING = 1.0e-3

_BATCH_POINTS = 200_000


def _ps_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    n = a.size
    return np.convolve(a, b)[:n]


def _ps_pow(t: np.ndarray, p: float) -> np.ndarray:
    """(1 + t(x))^p as a truncated power series (t[0] must be 0)."""
    n = t.size
    out = np.zeros(n)
    term = np.zeros(n)
    term[0] = 1.0
    coef = 1.0
    for m in range(n):
        out += coef * term
        term = _ps_mul(term, t)
        coef *= (p - m) / (m + 1)
    return out


def lamb_coefficients(layer: Layer, order: int) -> np.ndarray:
    """Coefficients ``a_n`` of the homogeneous flexibility at large ``k``.

    ``mu k Hhat = sum_n a_n x^n`` with ``x = k_s^2 / k^2`` (``k_s^2 = rho omega^2 / mu*``), from
    Lamb's closed form ``mu k Hhat = x sqrt(1 - q x) / D(x)``,
    ``D = 4 sqrt((1 - q x)(1 - x)) - (2 - x)^2``, ``q = C_s^2 / C_p^2`` (real: the damping
    factors of both moduli are equal). ``a_0 = 1 - nu``; ``a_1 / a_0 = -q/2 + (q^2 - 2q + 3) /
    (4 (1 - q))``.
    """
    q = (layer.shear_wave_speed / layer.compression_wave_speed) ** 2
    n = order + 2
    x = np.zeros(n)
    x[1] = 1.0
    prod = np.zeros(n)
    prod[1], prod[2] = -(1.0 + q), q  # (1 - q x)(1 - x) - 1
    d = 4.0 * _ps_pow(prod, 0.5)
    d[0] -= 4.0
    d[1] += 4.0
    d[2] -= 1.0  # D(x) = 4 sqrt(...) - (4 - 4x + x^2)
    d1 = d[1:]  # D / x
    inv = _ps_pow(d1[: order + 1] / d1[0] - np.eye(1, order + 1).ravel(), -1.0) / d1[0]
    sq = np.zeros(order + 1)
    sq[1] = -q
    return _ps_mul(_ps_pow(sq, 0.5), inv)


def _regularised(a: np.ndarray, ks2: complex, kappa: float) -> np.ndarray:
    """Coefficients ``c_n`` with ``sum_n c_n (k^2 + kappa^2)^-(n+1/2)`` matching
    ``sum_{n>=1} a_n ks2^n k^-(2n+1)`` to order ``k^-(2N+1)``; returns c[1..N] (c[0] = 0)."""
    order = a.size - 1
    c = np.zeros(order + 1, dtype=complex)
    for j in range(1, order + 1):
        acc = a[j] * ks2**j
        for n in range(1, j):
            acc -= c[n] * binom(-(n + 0.5), j - n) * kappa ** (2 * (j - n))
        c[j] = acc
    return c


def _transform(n: int, r: np.ndarray, kappa: float) -> np.ndarray:
    """``int_0^inf J0(k r) k (k^2 + kappa^2)^-(n+1/2) dk`` (n >= 1, kappa > 0)."""
    m = n - 0.5
    return (r / (2.0 * kappa)) ** m * kv(m, kappa * r) / gamma(m + 1.0)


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


def _taper(t: np.ndarray, start: float) -> np.ndarray:
    """Smooth (C-infinity) window: 1 for t <= start, 0 for t >= 1 (Planck taper)."""
    out = np.ones_like(t)
    if start >= 1.0:
        out[t >= 1.0] = 0.0
        return out
    u = (t - start) / (1.0 - start)
    mid = (u > 0.0) & (u < 1.0)
    um = u[mid]
    out[mid] = 1.0 / (1.0 + np.exp(np.minimum(1.0 / (1.0 - um) - 1.0 / um, 700.0)))
    out[u >= 1.0] = 0.0
    return out


@dataclass(frozen=True)
class _Asymptote:
    """``Hhat_a(k)`` per frequency: ``c0 [1/k + sum_n coef_n (k^2 + kappa^2)^-(n+1/2)]``."""

    c0: np.ndarray
    coef: np.ndarray
    kappa: np.ndarray
    order: int

    def __call__(self, j: int, k: np.ndarray) -> np.ndarray:
        ha = 1.0 / k
        if self.kappa[j] > 0:
            q2 = k * k + self.kappa[j] ** 2
            for m in range(1, self.order + 1):
                ha = ha + self.coef[j, m] * q2 ** -(m + 0.5)
        return self.c0[j] * ha


@dataclass(frozen=True)
class _Grid:
    """Quadrature panels shared by all frequencies, and per-frequency flexibility samples.

    ``nodes``/``weights``: Gauss-Legendre nodes of the fine panels (what ``J0`` is sampled on;
    fine enough for ``J0(k r_max)`` and, at small ``k``, for a pole of any frequency). For one
    frequency the flexibility is smooth on a coarser scale away from its own poles and branch
    points, so consecutive fine panels are grouped (width ``target_width``), the flexibility is
    evaluated on ``interp_nodes`` Gauss-Legendre nodes of each group and interpolated
    (Lagrange) to the group's fine nodes; a group of one panel is evaluated directly.
    """

    edges: np.ndarray
    nodes: np.ndarray
    weights: np.ndarray
    n: int
    nc: int
    xc: np.ndarray
    bary: np.ndarray
    _lagrange_cache: dict = dataclasses.field(default_factory=dict)

    @classmethod
    def build(cls, k_lo, k_hi, width_j0, rel_pole, opt: GreenOptions) -> _Grid:
        edges = _panels(k_lo, k_hi, width_j0, rel_pole)
        n = opt.nodes
        x, wt = np.polynomial.legendre.leggauss(n)
        a = edges[:-1, None]
        b = edges[1:, None]
        nodes = (0.5 * (b - a) * x[None, :] + 0.5 * (a + b)).ravel()
        weights = (0.5 * (b - a) * wt[None, :]).ravel()
        xc, _ = np.polynomial.legendre.leggauss(opt.interp_nodes)
        return cls(edges, nodes, weights, n, opt.interp_nodes, xc, _bary_weights(xc))

    def groups(self, npan: int, width_fn) -> tuple[np.ndarray, np.ndarray]:
        """Greedy grouping of fine panels 0..npan-1: (first panel, count) per group."""
        e = self.edges
        firsts, counts = [], []
        p = 0
        while p < npan:
            target = float(width_fn(e[p]))
            q = int(np.searchsorted(e, e[p] + target, side="right")) - 1
            m = max(1, min(q - p, npan - p))
            firsts.append(p)
            counts.append(m)
            p += m
        return np.asarray(firsts), np.asarray(counts)

    def samples(self, firsts, counts) -> tuple[np.ndarray, list]:
        """Flexibility sample points of the groups and, per group, its interpolation matrix."""
        n = self.n
        pts, mats = [], []
        cache: dict[tuple[int, float], np.ndarray] = self._lagrange_cache
        for p, m in zip(firsts.tolist(), counts.tolist(), strict=True):
            if m == 1:
                pts.append(self.nodes[p * n : (p + 1) * n])
                mats.append(None)
            else:
                lo, hi = self.edges[p], self.edges[p + m]
                mid, half = 0.5 * (hi + lo), 0.5 * (hi - lo)
                pts.append(half * self.xc + mid)
                wd = np.diff(self.edges[p : p + m + 1])
                ratio = wd[1:] / wd[:-1]
                # uniform or geometric panels: the relative node positions depend on (m, ratio)
                regular = ratio.max() - ratio.min() <= 1e-9
                key = (m, round(float(ratio[0]), 9))
                mat = cache.get(key) if regular else None
                if mat is None:
                    t = (self.nodes[p * n : (p + m) * n] - mid) / half
                    mat = _lagrange(self.xc, self.bary, t)
                    if regular:
                        cache[key] = mat
                mats.append(mat)
        return np.concatenate(pts), mats


def _width_function(
    w: float, beta: float, cp_max: float, cs_min: float, h_min: float | None, opt: GreenOptions
):
    """Group width [rad/m] at ``k`` for one frequency.

    ``interp_panel * beta k`` inside the zone of poles and branch points
    ``[0.5 omega/C_p,max, omega/(0.8 C_s,min)]``; outside it a quarter of the distance to the
    zone (the flexibility is analytic there), at most ``1/h_min`` (scale of ``exp(-2 k h)``).
    """
    ka = 0.5 * w / cp_max
    kb = w / (0.8 * cs_min)
    cap = 1.0 / h_min if h_min else np.inf
    rel = opt.interp_panel * beta

    def width(k: float) -> float:
        dist = ka - k if k < ka else (k - kb if k > kb else 0.0)
        return min(max(rel * k, 0.25 * dist), cap) if w > 0 else cap if h_min else 0.25 * k

    return width


def _integrand(grid: _Grid, soil: Soil, w, kmax, needs, asym: _Asymptote, opt: GreenOptions):
    """``w_i k_i (Hhat - Hhat_a)(k_i) taper / (2 pi)`` on the fine nodes, shape (nodes, freqs)."""
    n = grid.n
    npan_f = np.searchsorted(grid.edges[:-1], kmax, side="left")
    npan_f = np.where(needs, np.maximum(npan_f, 1), 0)
    nk = int(npan_f.max()) * n
    g = np.zeros((nk, w.size), dtype=complex)
    layers = soil.layers
    beta = min(layer.damping_ratio for layer in layers)
    cp_max = max(layer.compression_wave_speed for layer in layers)
    cs_min = min(layer.shear_wave_speed for layer in layers)
    h_min = min(soil.thicknesses) if len(layers) > 1 else None

    def plan(j: int):
        fn = _width_function(float(w[j]), beta, cp_max, cs_min, h_min, opt)
        firsts, counts = grid.groups(int(npan_f[j]), fn)
        pts, mats = grid.samples(firsts, counts)
        return j, firsts, counts, pts, mats

    # plan and evaluate the flexibility in batches of ~_BATCH_POINTS points (memory bound)
    batch: list = []
    count = 0
    for jf in np.flatnonzero(needs).tolist() + [-1]:
        item = plan(jf) if jf >= 0 else None
        if item is not None and (not batch or count + item[3].size <= _BATCH_POINTS):
            batch.append(item)
            count += item[3].size
            continue
        kk = np.concatenate([b[3] for b in batch])
        ww = np.concatenate([np.full(b[3].size, w[b[0]]) for b in batch])
        hh = surface_flexibility(soil, kk, ww)
        pos = 0
        for j, firsts, counts, pts, mats in batch:
            vals = (hh[pos : pos + pts.size] - asym(j, pts)) * pts
            pos += pts.size
            fine = np.empty(int(npan_f[j]) * n, dtype=complex)
            off = 0
            for p, m, mat in zip(firsts.tolist(), counts.tolist(), mats, strict=True):
                if mat is None:
                    fine[p * n : (p + 1) * n] = vals[off : off + n]
                    off += n
                else:
                    fine[p * n : (p + m) * n] = mat @ vals[off : off + grid.nc]
                    off += grid.nc
            kf = grid.nodes[: fine.size]
            fine *= grid.weights[: fine.size] * _taper(kf / kmax[j], opt.taper) / (2.0 * np.pi)
            g[: fine.size, j] = fine
        if item is None:
            break
        batch = [item]
        count = item[3].size
    return g


def _bary_weights(x: np.ndarray) -> np.ndarray:
    d = x[:, None] - x[None, :]
    np.fill_diagonal(d, 1.0)
    return 1.0 / d.prod(axis=1)


def _lagrange(x: np.ndarray, bary: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Lagrange interpolation matrix (len(t), len(x)) (barycentric form, exact at nodes)."""
    d = t[:, None] - x[None, :]
    exact = d == 0.0
    d[exact] = 1.0
    q = bary[None, :] / d
    m = q / q.sum(axis=1, keepdims=True)
    rows = exact.any(axis=1)
    m[rows] = exact[rows].astype(float)
    return m


def _hankel2_0(z: np.ndarray) -> np.ndarray:
    """``H0^(2)(z)``: scipy below ``|z| = 30``, the asymptotic (Hankel) expansion with 8 terms
    above (relative error < 1e-12 there, about 30 times cheaper)."""
    z = np.asarray(z, dtype=complex)
    big = np.abs(z) > 30.0
    out = np.empty_like(z)
    if np.any(~big):
        out[~big] = hankel2(0, z[~big])
    if np.any(big):
        zb = z[big]
        # H0^(2)(z) ~ sqrt(2/(pi z)) exp(-i(z - pi/4)) sum_m (-i)^m a_m / z^m ... with
        # a_m = prod_{j=1..m} (-(2j-1)^2) / (8 j): P - iQ series of order 0
        series = np.ones_like(zb)
        term = np.ones_like(zb)
        for j in range(1, 9):
            term = term * (-((2 * j - 1) ** 2)) / (8.0 * j * zb) * (-1j)
            series = series + term
        out[big] = np.sqrt(2.0 / (np.pi * zb)) * np.exp(-1j * (zb - np.pi / 4.0)) * series
    return out


def _lamb_far_field(layer: Layer, r: np.ndarray, w: float, panels: int = 400) -> np.ndarray:
    """Homogeneous half-space ``H(r, omega)`` by contour deformation (accurate far field).

    ``J0 = (H0^(1) + H0^(2))/2``; the ``H0^(1)`` part is rotated onto the positive imaginary
    ``k`` axis (no singularity in the first quadrant), the ``H0^(2)`` part onto the negative
    one, where the two cancel (``Hhat`` depends on ``k^2``). What the rotation sweeps in the
    fourth quadrant remains: the Rayleigh pole ``k_R = omega / (c_R sqrt(1 + 2 i beta))``
    (exact: every speed carries the same factor), residue ``-k_s^2 nu_p / (mu R'(k_R))``, and
    the integrals around the two hyperbolic branch cuts ``k^2 = k_a^2 - s`` (``s >= 0``) of
    ``nu_p`` and ``nu_s``, with Lamb's closed form ``Hhat = -k_s^2 nu_p / (mu R)``,
    ``R = (2k^2 - k_s^2)^2 - 4 k^2 nu_p nu_s``. Every term decays like ``exp(Im(k) r)``: no
    cancellation at large ``r``. ``omega > 0``.
    """
    from hsrdyna.soil.dispersion import rayleigh_wave_speed

    fac = 1.0 + 2j * layer.damping_ratio
    mu = layer.density * layer.shear_wave_speed**2 * fac
    m = layer.density * layer.compression_wave_speed**2 * fac
    ks2 = layer.density * w * w / mu
    kp2 = layer.density * w * w / m

    def lamb(k, nup, nus):
        return -ks2 * nup / (mu * ((2 * k * k - ks2) ** 2 - 4 * k * k * nup * nus))

    c_r = rayleigh_wave_speed(layer.shear_wave_speed, layer.compression_wave_speed)
    k_r = w / (c_r * np.sqrt(fac))
    nup = np.sqrt(k_r * k_r - kp2)
    nus = np.sqrt(k_r * k_r - ks2)
    d_r = (
        8 * k_r * (2 * k_r**2 - ks2)
        - 8 * k_r * nup * nus
        - 4 * k_r**2 * (k_r / nup * nus + nup * k_r / nus)
    )
    out = 0.5j * k_r * ks2 * nup / (mu * d_r) * hankel2(0, k_r * r)
    x, wt = np.polynomial.legendre.leggauss(16)
    for ka2, which in ((kp2, "p"), (ks2, "s")):
        # t = sqrt(s): fine panels where k(s) runs along the real axis and turns down
        # (t < 2 |k_a|, poles of the other sheets lie near), coarser ones further down the cut
        ta = 2.0 * np.sqrt(abs(ka2))
        tmax = max(np.sqrt((60.0 / float(r.min())) ** 2 + 4.0 * abs(ka2)), 1.01 * ta)
        edges = np.concatenate(
            [np.linspace(0.0, ta, panels + 1), np.geomspace(ta, tmax, panels // 4 + 1)[1:]]
        )
        a, b = edges[:-1, None], edges[1:, None]
        t = (0.5 * (b - a) * x + 0.5 * (a + b)).ravel()
        wts = (0.5 * (b - a) * wt).ravel()
        s = t * t
        k = np.sqrt(ka2 - s + 0j)
        nu = 1j * t  # on the cut nu_a = +i sqrt(s) on its left side, -i sqrt(s) on its right
        if which == "p":
            other = np.sqrt(k * k - ks2)
            jump = lamb(k, -nu, other) - lamb(k, nu, other)
        else:
            other = np.sqrt(k * k - kp2)
            jump = lamb(k, other, -nu) - lamb(k, other, nu)
        # (1/4 pi) int (right - left) H0^(2)(k r) k dk along s, with k dk = -ds/2, ds = 2 t dt
        g = jump * (-0.5) * 2.0 * t * wts / (4.0 * np.pi)
        out = out + _hankel2_0(np.outer(r, k)) @ g
    return out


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
            f"distance_m = {float(r[bad][0])!r}: finite distances > 0 [m] are required "
            "(H is singular like 1/r at the load)"
        )
    if not np.all(np.isfinite(f)):
        raise ValueError(
            f"frequency_hz = {float(f[~np.isfinite(f)][0])!r}: finite values are required"
        )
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

    # analytic part: Boussinesq with the complex modulus + the regularised Lamb terms
    mu0 = top.shear_modulus(w)  # (nf,)
    ks2 = top.density * w * w / mu0
    kappa = np.sqrt(np.abs(ks2))
    c0 = (1.0 - nu0) / mu0
    an = lamb_coefficients(top, opt.asymptotic_order) / (1.0 - nu0)
    coef = np.zeros((fa.size, opt.asymptotic_order + 1), dtype=complex)
    h_an = np.empty((r.size, fa.size), dtype=complex)
    for jf in range(fa.size):
        h_an[:, jf] = 1.0 / r
        if kappa[jf] > 0:
            coef[jf] = _regularised(an, ks2[jf], kappa[jf])
            for n in range(1, opt.asymptotic_order + 1):
                h_an[:, jf] += coef[jf, n] * _transform(n, r, kappa[jf])
    h_an *= c0[None, :] / (2.0 * np.pi)

    needs = (kmax > 0) & ~((h_top is None) & (w == 0.0))  # homogeneous static: exact already
    h_num = np.zeros((r.size, fa.size), dtype=complex)
    if np.any(needs):
        grid = _Grid.build(k_lo, float(kmax[needs].max()), width_j0, opt.pole_panel * beta_min, opt)
        asym = _Asymptote(c0, coef, kappa, opt.asymptotic_order)
        g = _integrand(grid, soil, w, kmax, needs, asym, opt)
        nk = g.shape[0]
        for s in range(0, nk, opt.chunk):
            e = min(s + opt.chunk, nk)
            jm = j0(np.outer(r, grid.nodes[s:e]))
            h_num += jm @ g[s:e].real + 1j * (jm @ g[s:e].imag)
    res = h_an + h_num
    if h_top is None:
        # homogeneous half-space: where the real-axis result is a deep cancellation, the
        # contour form (no cancellation) replaces it
        scale = (1.0 - nu0) / (2.0 * np.pi * top.density * top.shear_wave_speed**2 * r)
        for jf in np.flatnonzero(w > 0).tolist():
            far = np.abs(res[:, jf]) < opt.far_field_switch * scale
            if np.any(far):
                res[far, jf] = _lamb_far_field(top, r[far], float(w[jf]))
    res = res[:, inv]
    neg = f < 0.0
    res[:, neg] = np.conj(res[:, neg])
    out[:] = res
    return out
