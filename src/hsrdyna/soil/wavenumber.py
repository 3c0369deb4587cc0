"""The wavenumber grid of the track-on-soil moving-load solution (:mod:`hsrdyna.soil.moving_load`).

* the transform ``int_{k_min}^{k_max} dk``: 8-point Gauss-Legendre panels, geometric (ratio 2)
  from ``k_min = 1e-6`` (the integrand has a logarithmic singularity at ``k = 0``, the
  half-space's static line-load flexibility; the dropped ``int_0^{k_min}`` is about 1e-6 of
  the result), then uniform panels of ``0.05 1/m`` up to ``k_fine = 6 1/m`` (where the
  track-soil resonances lie; narrower when ``3 / max|xi|`` asks for it, so that
  ``exp(i k xi)`` is resolved), then ``0.5 1/m`` up to ``k_max = 12 1/m``;
* the soil's strip stiffness ``K`` is computed at log-spaced wavenumbers (12 per decade for a
  homogeneous half-space, whose ``K / |k|`` depends on ``k b`` only; 48 per decade for a
  layered soil, whose ``K(k, -k V)`` has sharp modal features once ``V`` exceeds a layer's wave
  speeds) and interpolated onto the transform's nodes by the solver;
* the strip's ``k_y`` nodes (:func:`hsrdyna.soil.strip.strip_nodes`) depend only on those
  wavenumbers and the strip width, and are cached across speeds.

Convergence of every parameter: ``docs/critical_speed.md``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hsrdyna.soil.strip import strip_nodes

__all__ = ["WavenumberGrid", "is_homogeneous", "cached_strip_nodes"]


@dataclass(frozen=True)
class WavenumberGrid:
    """Discretisation of the wavenumber integrals (defaults from the convergence study).

    Attributes
    ----------
    k_min : float
        Lowest wavenumber of the transform [1/m]; ``int_0^{k_min}`` is dropped (about
        ``k_min ln(1/k_min)`` of the integral, ``1e-5`` relative at the default).
    k_fine : float
        End of the fine uniform panels [1/m].
    k_max : float
        End of the transform [1/m].
    fine_panel : float
        Panel width below ``k_fine`` [1/m] (8 Gauss-Legendre nodes each).
    coarse_panel : float
        Panel width from ``k_fine`` to ``k_max`` [1/m].
    soil_per_decade : float
        Soil (strip-stiffness) nodes per decade of ``k`` between ``0.01`` and ``k_max`` for a
        homogeneous half-space (no length scale: ``K / |k|`` varies with ``k b`` only).
    soil_per_decade_layered : float
        The same for a layered soil, whose ``K(k, -k V)`` has sharp features once ``V``
        exceeds a layer's wave speeds (a mode's phase velocity equals ``V`` at some ``k``).
    soil_per_decade_low : float
        Soil nodes per decade below ``0.01 1/m``.
    strip_refine : float
        Passed to :func:`hsrdyna.soil.strip.strip_nodes` (1: its default rule).
    """

    k_min: float = 1e-6
    k_fine: float = 6.0
    k_max: float = 12.0
    fine_panel: float = 0.05
    coarse_panel: float = 0.5
    soil_per_decade: float = 12.0
    soil_per_decade_layered: float = 48.0
    soil_per_decade_low: float = 3.0
    strip_refine: float = 1.0

    def refined(self, factor: float) -> WavenumberGrid:
        """Every resolution multiplied by ``factor`` (ranges unchanged)."""
        return dataclasses.replace(
            self,
            fine_panel=self.fine_panel / factor,
            coarse_panel=self.coarse_panel / factor,
            soil_per_decade=self.soil_per_decade * factor,
            soil_per_decade_layered=self.soil_per_decade_layered * factor,
            soil_per_decade_low=self.soil_per_decade_low * factor,
            strip_refine=self.strip_refine * factor,
        )

    def soil_wavenumbers(self, layered: bool = True) -> np.ndarray:
        """The log-spaced wavenumbers where the strip stiffness is computed [1/m]."""
        per_decade = self.soil_per_decade_layered if layered else self.soil_per_decade
        lo, mid, hi = math.log10(self.k_min), -2.0, math.log10(self.k_max * 1.001)
        n_lo = max(2, int(math.ceil((mid - lo) * self.soil_per_decade_low)) + 1)
        n_hi = max(2, int(math.ceil((hi - mid) * per_decade)) + 1)
        low = np.logspace(lo - 0.01, mid, n_lo)
        return np.concatenate([low[:-1], np.logspace(mid, hi, n_hi)])

    def transform_nodes(self, xi_extent: float) -> tuple[np.ndarray, np.ndarray]:
        """Gauss-Legendre nodes and weights of ``int_{k_min}^{k_max} dk`` [1/m].

        ``xi_extent`` is the largest ``|xi|`` [m] the transform is evaluated at.
        """
        fine = min(self.fine_panel, 3.0 / max(xi_extent, 1e-9))
        coarse = self.coarse_panel
        n_geo = max(1, int(math.ceil(math.log2(fine / self.k_min))))
        geo = self.k_min * (fine / self.k_min) ** np.linspace(0.0, 1.0, n_geo + 1)
        n_fine = max(1, int(math.ceil((self.k_fine - fine) / fine)))
        uni1 = np.linspace(fine, self.k_fine, n_fine + 1)
        n_coarse = max(1, int(math.ceil((self.k_max - self.k_fine) / coarse)))
        uni2 = np.linspace(self.k_fine, self.k_max, n_coarse + 1)
        edges = np.concatenate([geo, uni1[1:], uni2[1:]])
        x, w = np.polynomial.legendre.leggauss(8)
        half = 0.5 * np.diff(edges)
        mid = 0.5 * (edges[1:] + edges[:-1])
        return (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel()


def is_homogeneous(soil: Any) -> bool:
    """True for a soil that says it is one homogeneous half-space (``is_homogeneous``);
    anything else is treated as layered (the denser wavenumber grid)."""
    return bool(getattr(soil, "is_homogeneous", False))


_NODE_CACHE: dict[tuple[Any, ...], tuple[np.ndarray, np.ndarray]] = {}


def cached_strip_nodes(
    ks: tuple[float, ...], width: float, refine: float
) -> tuple[np.ndarray, np.ndarray]:
    key = (ks, width, refine)
    if key not in _NODE_CACHE:
        if len(_NODE_CACHE) > 8:
            _NODE_CACHE.clear()
        _NODE_CACHE[key] = strip_nodes(np.asarray(ks), width, refine)
    return _NODE_CACHE[key]
