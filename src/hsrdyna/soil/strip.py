"""Dynamic stiffness of the soil under a strip: the track's footprint on the ground.

The track loads the ground surface through a strip of width ``b`` (the sleepers' length)
centred on the track axis ``y = 0``. A line load along the track with wavenumber ``k`` and
angular frequency ``omega``, ``F exp(i (k x + omega t))`` [N/m], spread as the uniform vertical
stress ``F / b`` over ``|y| <= b / 2``, moves the centreline ``y = 0`` by
``U = F / K(k, omega)`` with

    K(k, omega) = 2 pi / I,    I = int_{-inf}^{inf} H(sqrt(k^2 + k_y^2), omega) sinc(k_y b / 2) dk_y

where ``H(k_r, omega)`` is the soil surface's vertical flexibility in the two-dimensional
wavenumber domain [m^3/N] (:func:`hsrdyna.soil.flexibility.surface_flexibility`, normalised so
that the point-load Green's function is ``(1 / 2 pi) int H J0(k_r r) k_r dk_r``) and
``sinc(u) = sin(u) / u`` is the transform of the uniform stress across the strip.
Sign convention: load and displacement both positive **downward** (the soil's convention),
time dependence ``exp(+i omega t)``; K is the complex stiffness per unit length [N/m^2].

Quadrature of the ``k_y`` integral (even in ``k_y``, so twice the half line), with
``u = k_y b / 2``:

* ``0 <= k_y <= Y_end = max(2 U_END / b, min(6 |k|, 2 U_CAP / b))`` (``U_END = 6 pi``,
  ``U_CAP = 16 pi``) in the variable ``s``, ``k_y = |k| sinh s``: then ``k_r = |k| cosh s``
  and the integrand ``H k_r ds`` stays bounded where ``H ~ 1/k_r``. 8-point Gauss-Legendre
  panels at most ``0.1`` wide in ``s`` below ``s = 2.5`` (``k_r <= 6.1 |k|``: they resolve
  the Rayleigh peak of the supersonic case ``|omega / k| > c_R`` at
  ``k_r = |omega| / c_R``, about ``beta |omega / k| / (c_R t_0)`` wide in ``s`` with
  ``t_0 = sqrt(omega^2 / (k c_R)^2 - 1)``, and the near-sonic peak at ``s = 0``), ``2.0``
  wide beyond (there ``H`` is nearly quasi-static and ``s`` is the logarithm of ``k_r``), and
  never wider than ``3 pi / 2`` in ``u`` (3/4 of a period of the sinc);
* the tail ``k_y > Y_end`` analytically with ``H ~ A / k_y`` (``A = H k_r`` at ``Y_end``):
  ``2 int_{Y_end}^inf (A / k_y) sinc(k_y b / 2) dk_y = 2 A (sin u_e / u_e - Ci(u_e))``,
  ``u_e = Y_end b / 2``; the tail itself is ``O(1 / u_e^2)`` of the integral.

Accuracy, measured in ``tests/test_critical_speed.py`` against an adaptive quadrature of
Lamb's closed form and against the closed-form static strip: relative error of ``K`` at most
``1e-5`` for ``|k| <= 1 1/m`` below ``c_R`` and ``4e-4`` up to ``|omega / k| = 3 c_R`` and
``|k| = 3 1/m``; ``1.6e-4`` (static) at ``k = 10 1/m``, where the soil no longer matters to
the rail. Rows of wavenumbers with fewer panels are padded with zero weights and the soil
is evaluated only where a weight is nonzero. ``k = 0`` is refused (a line load with no
variation along the track has no finite static strip stiffness).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.special import sici

__all__ = [
    "strip_stiffness",
    "strip_stiffness_on_nodes",
    "strip_nodes",
    "strip_end",
    "Flexibility",
]

#: signature of a surface flexibility ``H(soil, k_r, omega)`` [m^3/N]
Flexibility = Callable[[Any, np.ndarray, np.ndarray], np.ndarray]

_S_FINE = 2.5  # s below which panels are at most _DS_FINE wide (cosh 2.5 = 6.1)
_DS_FINE = 0.1
_DS_COARSE = 2.0
_U_END = 6.0 * np.pi  # the rule ends at u = k_y b / 2 >= _U_END ...
_RATIO_END = 6.0  # ... and at k_y >= 6 |k| ...
_U_CAP = 16.0 * np.pi  # ... but not beyond u = _U_CAP
_DU_MAX = 1.5 * np.pi  # panel width in u = k_y b / 2 at most (3/4 of a period of the sinc)
_GL = np.polynomial.legendre.leggauss(8)


def _panels(edges: np.ndarray, rule: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, ...]:
    """Gauss-Legendre nodes and weights on panels ``edges[..., i] .. edges[..., i + 1]``.

    ``edges`` has shape (..., n + 1); returns nodes and weights of shape (..., n * order).
    """
    x, w = rule
    lo, hi = edges[..., :-1, None], edges[..., 1:, None]
    half = 0.5 * (hi - lo)
    nodes = 0.5 * (hi + lo) + half * x
    weights = half * w
    shape = (*edges.shape[:-1], -1)
    return nodes.reshape(shape), weights.reshape(shape)


def strip_end(wavenumber: np.ndarray, width: float) -> np.ndarray:
    """Where the quadrature stops and the analytic tail starts, ``Y_end(k)`` [1/m]."""
    q = np.abs(np.asarray(wavenumber, dtype=float))
    y_end = np.maximum(2.0 * _U_END / width, np.minimum(_RATIO_END * q, 2.0 * _U_CAP / width))
    return y_end


def strip_nodes(
    wavenumber: np.ndarray, width: float, refine: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """The ``k_y`` nodes and weights of the half-line rule for each ``|k|`` (see module doc).

    Panels of 8-point Gauss-Legendre in ``s`` (``k_y = |k| sinh s``) from ``s = 0`` to
    ``Y_end`` (:func:`strip_end`), as many as the density ``max(1 / ds(s), |k| cosh(s) /
    dk_max)`` asks for: ``ds = 0.1`` below ``s = 2.5`` and ``2.0`` beyond,
    ``dk_max = 3 pi / b`` (3/4 of a period of the sinc). Rows with fewer panels are
    padded with zero weights.

    Parameters
    ----------
    wavenumber : ndarray, shape (n,)
        ``k`` [1/m], nonzero.
    width : float
        Strip width b [m].
    refine : float
        Divides every panel width (convergence studies).

    Returns
    -------
    ky, weight : ndarray, shape (n, m)
        Nodes [1/m] and weights [1/m] of ``int_0^{Y_end} f(k_y) dk_y``.
    """
    q = np.abs(np.asarray(wavenumber, dtype=float))[:, None]
    s_end = np.arcsinh(strip_end(q, width) / q)
    sigma = np.linspace(0.0, 1.0, 1025)[None, :]
    s = s_end * sigma
    ds = np.where(s < _S_FINE, _DS_FINE, _DS_COARSE)
    density = refine * np.maximum(1.0 / ds, q * np.cosh(s) * width / (2.0 * _DU_MAX))
    cum = np.concatenate(
        [
            np.zeros((q.shape[0], 1)),
            np.cumsum(0.5 * (density[:, 1:] + density[:, :-1]) * np.diff(s), axis=1),
        ],
        axis=1,
    )
    n_panels = np.ceil(cum[:, -1]).astype(int)
    n_max = int(n_panels.max())
    edges = np.empty((q.shape[0], n_max + 1))
    j = np.arange(n_max + 1)
    for i in range(q.shape[0]):
        target = np.minimum(j, n_panels[i]) * (cum[i, -1] / n_panels[i])
        edges[i] = np.interp(target, cum[i], s[i])
    s_n, w_n = _panels(edges, _GL)
    return q * np.sinh(s_n), w_n * q * np.cosh(s_n)


def _check_width(width: float) -> float:
    try:
        b = float(width)
    except (TypeError, ValueError):
        raise ValueError(f"width = {width!r}: must be a finite number > 0 [m]") from None
    if not (np.isfinite(b) and b > 0):
        raise ValueError(f"width = {width!r}: must be a finite number > 0 [m]")
    return b


def _default_flexibility() -> Flexibility:
    from hsrdyna.soil.flexibility import surface_flexibility

    return surface_flexibility


def strip_stiffness(
    soil: Any,
    wavenumber: np.ndarray | float,
    angular_frequency: np.ndarray | float,
    width: float,
    *,
    flexibility: Flexibility | None = None,
    refine: float = 1.0,
) -> np.ndarray:
    """Dynamic stiffness per unit length of the soil under a uniformly loaded strip.

    ``K(k, omega) = 2 pi / int H(sqrt(k^2 + k_y^2), omega) sinc(k_y b / 2) dk_y`` (module doc):
    a vertical line load ``F exp(i (k x + omega t))`` [N/m] spread uniformly over the strip
    ``|y| <= b / 2`` moves the strip's centreline by ``F / K``; load and displacement positive
    downward, ``exp(+i omega t)``.

    Parameters
    ----------
    soil : object
        The soil, as :func:`hsrdyna.soil.flexibility.surface_flexibility` takes it
        (:class:`hsrdyna.soil.layers.Soil`).
    wavenumber : float or ndarray
        ``k`` along the track [1/m], nonzero; broadcast against ``angular_frequency``.
    angular_frequency : float or ndarray
        ``omega`` [rad/s] (either sign).
    width : float
        Strip width b [m], > 0.
    flexibility : callable, optional
        ``flexibility(soil, k_r, omega) -> H`` [m^3/N], broadcasting. Default: the package's
        :func:`hsrdyna.soil.flexibility.surface_flexibility` (the one soil implementation);
        the argument exists so that the chain can be checked against an independent
        closed form.
    refine : float
        Divides every quadrature panel's width (for convergence studies; default 1).

    Returns
    -------
    ndarray of complex, broadcast shape of ``wavenumber`` and ``angular_frequency``
        ``K`` [N/m^2].

    Raises
    ------
    ValueError
        For a zero, NaN or infinite wavenumber, a NaN or infinite frequency, a width that is
        not a finite positive number, or a flexibility that is not finite at the nodes.
    """
    b = _check_width(width)
    k, w = np.broadcast_arrays(
        np.asarray(wavenumber, dtype=float), np.asarray(angular_frequency, dtype=float)
    )
    if not np.all(np.isfinite(k)) or np.any(k == 0):
        bad = k[~np.isfinite(k) | (k == 0)].ravel()[0]
        raise ValueError(
            f"wavenumber = {bad!r}: must be finite and nonzero [1/m] (a line load with no "
            "variation along the track has no finite strip stiffness)"
        )
    if not np.all(np.isfinite(w)):
        bad = w[~np.isfinite(w)].ravel()[0]
        raise ValueError(f"angular_frequency = {bad!r}: must be finite [rad/s]")
    flex = _default_flexibility() if flexibility is None else flexibility
    shape = k.shape
    kf, wf = k.ravel(), w.ravel()
    ky, weight = strip_nodes(kf, b, refine)
    return strip_stiffness_on_nodes(soil, kf, wf, b, ky, weight, flex).reshape(shape)


def strip_stiffness_on_nodes(
    soil: Any,
    wavenumber: np.ndarray,
    angular_frequency: np.ndarray,
    width: float,
    ky: np.ndarray,
    weight: np.ndarray,
    flexibility: Flexibility,
) -> np.ndarray:
    """:func:`strip_stiffness` on 1-D ``wavenumber`` / ``angular_frequency`` (same shape (n,),
    unchecked) with the nodes of :func:`strip_nodes` given (reused across calls by the
    moving-load solver, whose wavenumbers are the same at every speed)."""
    kf, wf, b = wavenumber, angular_frequency, width
    used = weight > 0  # rows are padded with zero weights: evaluate the soil where it counts
    rows = np.broadcast_to(np.arange(kf.size)[:, None], ky.shape)[used]
    kr = np.sqrt(kf[rows] ** 2 + ky[used] ** 2)
    H = np.zeros(ky.shape, dtype=complex)
    H[used] = np.asarray(flexibility(soil, kr, wf[rows]), dtype=complex)
    if not np.all(np.isfinite(H)):
        raise ValueError(
            "the soil flexibility is not finite at some strip quadrature node: an undamped "
            "soil (damping_ratio = 0) has real poles; give every layer a damping_ratio > 0"
        )
    sinc = np.sinc(ky * b / (2.0 * np.pi))
    half = np.sum(H * sinc * weight, axis=1)
    # tail k_y > Y_end with H ~ A / k_y
    y_end = strip_end(kf, b)
    kr_end = np.sqrt(kf**2 + y_end**2)
    A = np.asarray(flexibility(soil, kr_end, wf), dtype=complex) * kr_end
    u_end = 0.5 * b * y_end
    tail = A * (np.sin(u_end) / u_end - sici(u_end)[1])
    return 2.0 * np.pi / (2.0 * half + 2.0 * tail)
