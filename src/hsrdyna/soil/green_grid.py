"""The surface Green's function on a grid: the table and its interpolation.

Interpolation of a table (:func:`interpolate_green`): the reference phase
``e^{-iωr/c}`` (default in :func:`propagate_to_receivers`: ``c = c_min``, the Rayleigh
speed of a half-space) is taken out, then 4-point Lagrange (cubic) interpolation of
``r H e^{+iωr/c}`` in distance (the ``r`` removes the ``1/r`` of the static near field,
Boussinesq's ``H ∝ 1/r``) and then in frequency on the regular grid, with no stencil across
0 Hz (hysteretic damping makes ``H`` jump there); the phase and ``1/r`` are restored at the
exact distance and frequency. The error is fourth order in the steps. Without the phase
removal, on a wave through a resonance, ``N`` table points per wavelength give 8.5e-3,
5.3e-4, 3.3e-5 for ``N`` = 8, 16, 32; with it, on the package's half-space, the error at
200 Hz and ``Δr = 0.5 m`` falls from 0.59 to 2.8e-3, and in frequency at 50 m and
``Δf = 0.5 Hz`` from 4.5e-3 to 2.0e-5 (``tests/test_propagation.py``). A table must still
sample what is left (the decay of resonances, other wave speeds) finely:
:func:`interpolation_error_estimate` measures the error on the table itself and
:func:`propagate_to_receivers` refuses a table whose estimate exceeds
``max_interpolation_error``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps

__all__ = [
    "GreenFunction",
    "GreenGrid",
    "tabulate_green",
    "lagrange_weights",
    "frequency_weights",
    "interpolate_green",
    "interpolation_error_estimate",
    "as_green",
]

GreenFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class GreenGrid:
    """``H(r, f)`` tabulated on distances and a regular frequency grid from 0 Hz.

    Attributes
    ----------
    distance_m : ndarray (n_distance,)
        Strictly increasing distances [m], all ``> 0``.
    frequency_hz : ndarray (n_frequency,)
        ``k Δf``, ``k = 0 ... n_frequency - 1`` [Hz] (at least 4 frequencies).
    values : complex ndarray (n_distance, n_frequency)
        ``H`` [m/N], positive down for a downward load, ``e^{+iωt}``.
    """

    distance_m: np.ndarray
    frequency_hz: np.ndarray
    values: np.ndarray

    def __post_init__(self) -> None:
        r = np.asarray(self.distance_m, dtype=float)
        f = np.asarray(self.frequency_hz, dtype=float)
        h = np.asarray(self.values, dtype=complex)
        if r.ndim != 1 or r.size < 1 or not np.all(np.isfinite(r)) or r[0] <= 0:
            raise ValueError(f"distance_m must be 1-D, finite and > 0 [m], got {r!r}")
        if np.any(np.diff(r) <= 0):
            raise ValueError("distance_m must be strictly increasing")
        if f.ndim != 1 or f.size < 4 or f[0] != 0.0:
            raise ValueError(
                f"frequency_hz must be a regular grid from 0 Hz with at least 4 frequencies, "
                f"got {f[:4]!r}... ({f.size} values)"
            )
        df = f[1]
        if df <= 0 or not np.allclose(f, df * np.arange(f.size), rtol=0, atol=1e-9 * f[-1]):
            raise ValueError("frequency_hz must be regular: f_k = k Δf")
        if h.shape != (r.size, f.size):
            raise ValueError(f"values must have shape {(r.size, f.size)}, got {h.shape}")
        if not np.all(np.isfinite(h)):
            raise ValueError("values must be finite (no NaN or infinite H)")
        object.__setattr__(self, "distance_m", r)
        object.__setattr__(self, "frequency_hz", f)
        object.__setattr__(self, "values", h)

    @property
    def f_max(self) -> float:
        """The last tabulated frequency [Hz]."""
        return float(self.frequency_hz[-1])


def tabulate_green(
    green: GreenFunction, distance_m: np.ndarray, frequency_hz: np.ndarray
) -> GreenGrid:
    """Evaluate a Green's function callable once on a table.

    Parameters
    ----------
    green : callable
        ``green(distance_m, frequency_hz) -> complex (n_distance, n_frequency)`` [m/N].
    distance_m, frequency_hz : ndarray
        The grids (see :class:`GreenGrid`).
    """
    r = np.asarray(distance_m, dtype=float)
    f = np.asarray(frequency_hz, dtype=float)
    return GreenGrid(r, f, np.asarray(green(r, f), dtype=complex))


def lagrange_weights(nodes: np.ndarray, x: np.ndarray, name: str = "x") -> sps.csr_matrix:
    """Sparse weights of 4-point Lagrange interpolation from ``nodes`` to ``x``.

    Each ``x`` uses the 4 nodes around its interval (one-sided at the ends; fewer when there
    are fewer than 4 nodes). ``x`` outside ``[nodes[0], nodes[-1]]`` is refused.

    Returns
    -------
    scipy.sparse.csr_matrix (len(x), len(nodes))
    """
    nodes = np.asarray(nodes, dtype=float)
    x = np.asarray(x, dtype=float)
    tol = 1e-12 * max(1.0, abs(nodes[-1]))
    if np.any(x < nodes[0] - tol) or np.any(x > nodes[-1] + tol) or not np.all(np.isfinite(x)):
        bad = x[(x < nodes[0] - tol) | (x > nodes[-1] + tol) | ~np.isfinite(x)]
        raise ValueError(
            f"{name} {bad[:3].tolist()} outside the tabulated range [{nodes[0]}, {nodes[-1]}]"
        )
    return _lagrange_rows(nodes, x)


def frequency_weights(table_frequency_hz: np.ndarray, frequency_hz: np.ndarray) -> sps.csr_matrix:
    """Sparse weights of the frequency interpolation of a table (regular grid from 0 Hz).

    ``f = 0`` takes the 0 Hz node; ``f > 0`` takes 4-point Lagrange interpolation on the nodes
    ``Δf, 2Δf, ...`` only (extrapolated over ``(0, Δf)``): with hysteretic damping
    (``sgn ω`` in the moduli) ``H`` jumps at ``f = 0`` (its imaginary part is 0 there and
    ``≈ −2β Re H`` just above), so no stencil may straddle 0 Hz.
    """
    ft = np.asarray(table_frequency_hz, dtype=float)
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    if np.any(f < 0) or np.any(f > ft[-1] * (1 + 1e-12)) or not np.all(np.isfinite(f)):
        raise ValueError(
            f"frequency_hz must lie in the tabulated range [0, {ft[-1]}] Hz, got "
            f"[{f.min()}, {f.max()}]"
        )
    pos = np.nonzero(f > 0)[0]
    zero = np.nonzero(f <= 0)[0]
    inner = _lagrange_rows(ft[1:], f[pos]).tocoo()  # nodes Δf, 2Δf, ...; f < Δf extrapolated
    rows = np.concatenate([zero, pos[inner.row]])
    cols = np.concatenate([np.zeros(zero.size, dtype=int), inner.col + 1])
    data = np.concatenate([np.ones(zero.size), inner.data])
    return sps.csr_matrix((data, (rows, cols)), shape=(f.size, ft.size))


def _lagrange_rows(nodes: np.ndarray, x: np.ndarray) -> sps.csr_matrix:
    """4-point Lagrange weights without a range check (stencils clipped to the nodes)."""
    n = nodes.size
    m = min(4, n)
    i = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, n - 1)
    start = np.clip(i - (m // 2 - 1), 0, n - m)
    idx = start[:, None] + np.arange(m)[None, :]
    xn = nodes[idx]
    w = np.ones(idx.shape)
    for a in range(m):
        for b in range(m):
            if a != b:
                w[:, a] *= (x - xn[:, b]) / (xn[:, a] - xn[:, b])
    rows = np.repeat(np.arange(x.size), m)
    return sps.csr_matrix((w.ravel(), (rows, idx.ravel())), shape=(x.size, n))


def _slowness(table: GreenGrid, phase_speed_m_s: float | np.ndarray | None) -> np.ndarray:
    """Reference slowness 1/c [s/m] on the table's frequencies (0: no phase removed)."""
    nf = table.frequency_hz.size
    if phase_speed_m_s is None:
        return np.zeros(nf)
    c = np.asarray(phase_speed_m_s, dtype=float)
    if c.ndim == 0:
        c = np.full(nf, float(c))
    if c.shape != (nf,) or np.any(np.isnan(c)) or np.any(c <= 0):
        raise ValueError(
            f"phase_speed_m_s must be > 0 [m/s] (np.inf: no phase removed), one value or one "
            f"per table frequency ({nf}); got shape {c.shape}"
        )
    return 1.0 / c


class _TableInterpolator:
    """Interpolation of a :class:`GreenGrid` onto fixed target frequencies.

    ``H(r, f) = e^{-2πi f r s(f)} S(r, f) / r`` with ``S = r H e^{+2πi f r s(f)}`` interpolated
    (4-point Lagrange in distance at the table frequencies, then in frequency), ``s`` the
    reference slowness (0: plain interpolation of ``r H``).
    """

    def __init__(self, table: GreenGrid, frequency_hz: np.ndarray, slowness: np.ndarray):
        self.table = table
        ft, rt = table.frequency_hz, table.distance_m
        self.f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
        self.s_tab = slowness
        self.wf = frequency_weights(ft, self.f)
        self.s = np.asarray(self.wf @ slowness)
        self.rs = rt[:, None] * table.values * np.exp(2j * np.pi * ft * rt[:, None] * slowness)

    def smooth(self, r: np.ndarray) -> np.ndarray:
        """``S(r, f_table) / r`` (n_r, n_f_table): phase-free, at the exact distances."""
        wd = lagrange_weights(self.table.distance_m, r, "distance")
        return np.asarray(wd @ self.rs) / r[:, None]

    def __call__(self, r: np.ndarray) -> np.ndarray:
        """``H`` at distances ``r`` on the target frequencies -> (n_f, n_r)."""
        r = np.atleast_1d(np.asarray(r, dtype=float))
        out = np.asarray(self.wf @ self.smooth(r).T)
        return out * np.exp(-2j * np.pi * (self.f * self.s)[:, None] * r[None, :])


def interpolate_green(
    table: GreenGrid,
    distance_m: np.ndarray,
    frequency_hz: np.ndarray,
    phase_speed_m_s: float | np.ndarray | None = None,
) -> np.ndarray:
    """``H`` at any distances and frequencies inside a table [m/N].

    4-point Lagrange in distance on ``r H e^{+iωr/c}`` and then in frequency on the regular
    grid (no stencil across 0 Hz), the phase ``e^{-iωr/c}`` restored at the end.

    Parameters
    ----------
    table : GreenGrid
    distance_m, frequency_hz : ndarray
        Where [m], [Hz].
    phase_speed_m_s : float or ndarray (n_table_frequency,), optional
        Reference phase speed ``c`` [m/s] whose travelling phase is taken out before
        interpolating (the Rayleigh or lowest wave speed: the dominant far-field phase);
        None or ``np.inf``: none.

    Returns
    -------
    complex ndarray (len(distance_m), len(frequency_hz))
    """
    r = np.atleast_1d(np.asarray(distance_m, dtype=float))
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    return _TableInterpolator(table, f, _slowness(table, phase_speed_m_s))(r).T


def interpolation_error_estimate(
    table: GreenGrid,
    distance_m: np.ndarray,
    f_max_hz: float | None = None,
    phase_speed_m_s: float | np.ndarray | None = None,
) -> tuple[float, float]:
    """Estimated error of :func:`interpolate_green` on a table, in distance and in frequency.

    Each is measured on the table itself, on the function that is interpolated (with the
    reference phase taken out): every other node is dropped, the dropped nodes are
    interpolated from the rest, and the largest difference (relative to the largest ``|H|``
    of its row or column) is divided by 8 (a fourth-order method at twice the step has 16
    times the error asymptotically; 8 keeps the estimate above the true error also before
    the asymptotic range: measured 1.0e-3 against 5.5e-4 in frequency, 1.7e-3 against
    5.3e-4 in distance, on a travelling wave through a resonance). Only the distance range
    ``[min(distance_m), max(distance_m)]`` and the frequencies up to ``f_max_hz`` count.

    Returns
    -------
    (error_in_distance, error_in_frequency) : tuple of float
        Relative errors (0 when there are too few nodes to tell: fewer than 8).
    """
    d = np.asarray(distance_m, dtype=float)
    r, f = table.distance_m, table.frequency_hz
    interp = _TableInterpolator(table, f[:1], _slowness(table, phase_speed_m_s))
    fm = f[-1] if f_max_hz is None else min(float(f_max_hz), f[-1])
    fsel = f <= fm * (1 + 1e-12)
    lo, hi = np.searchsorted(r, d.min(), "right") - 1, np.searchsorted(r, d.max(), "left")
    lo, hi = max(lo - 2, 0), min(hi + 3, r.size)
    while hi - lo < 9 and (lo > 0 or hi < r.size):  # at least 9 nodes to tell the error
        lo, hi = max(lo - 1, 0), min(hi + 1, r.size)
    rsel = np.arange(lo, hi)
    err_d = 0.0
    if rsel.size >= 8:
        rs, hs = r[rsel], interp.rs[rsel][:, fsel]
        even, odd = rs[::2], rs[1::2]
        odd_in = odd[odd <= even[-1]]
        approx = lagrange_weights(even, odd_in) @ hs[::2]
        scale = np.abs(hs).max(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            e = np.abs(approx - hs[1::2][: odd_in.size]).max(axis=0) / scale
        err_d = float(np.nanmax(np.where(scale > 0, e, 0.0))) / 8
    err_f = 0.0
    fi = np.nonzero(fsel)[0][1:]  # the 0 Hz node is never in a stencil for f > 0
    if fi.size >= 8:
        dd = np.unique(np.clip(np.linspace(d.min(), d.max(), 9), r[0], r[-1]))
        rows = interp.smooth(dd)[:, fi]
        even, odd = f[fi][::2], f[fi][1::2]
        odd_in = odd[odd <= even[-1]]
        approx = (lagrange_weights(even, odd_in) @ rows[:, ::2].T).T
        scale = np.abs(rows).max(axis=1)
        e = np.abs(approx - rows[:, 1::2][:, : odd_in.size]).max(axis=1)
        err_f = float(np.max(np.where(scale > 0, e / np.where(scale > 0, scale, 1), 0.0))) / 8
    return err_d, err_f


def as_green(green: object) -> GreenGrid | GreenFunction:
    """The Green's function in a form :func:`propagate_to_receivers` takes.

    A :class:`GreenGrid` or a callable is returned as is; any other object with attributes
    ``distance_m``, ``frequency_hz`` and ``green`` (or ``values``) — such as the disk-cached
    table of :func:`hsrdyna.soil.green_table` — becomes a :class:`GreenGrid`.
    """
    if isinstance(green, GreenGrid):
        return green
    values = getattr(green, "green", None)
    if values is None:
        values = getattr(green, "values", None)
    if hasattr(green, "distance_m") and hasattr(green, "frequency_hz") and values is not None:
        if not callable(values):
            return GreenGrid(green.distance_m, green.frequency_hz, values)
    if callable(green):
        return green
    raise ValueError(
        f"green must be a callable green(distance_m, frequency_hz), a GreenGrid or a table with "
        f"distance_m, frequency_hz and green; got {type(green).__name__}"
    )
