"""Steady response of an infinite track on the layered soil to loads moving at constant speed.

The model, per rail (each rail carries half of the track mass and of the soil strip):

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

Numerics (:class:`WavenumberGrid`; convergence in ``docs/critical_speed.md`` and
``tests/test_critical_speed.py``):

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

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize_scalar

from hsrdyna.physics.track import rail_dynamic_stiffness
from hsrdyna.soil.strip import Flexibility, strip_nodes, strip_stiffness_on_nodes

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

#: sleepers and ballast of both rails smeared over the sleeper spacing: (2 125.5 + 2 531.4) / 0.6
DEFAULT_TRACK_MASS_PER_LENGTH = 2190.3
#: width of the strip through which the track loads the soil [m]
DEFAULT_TRACK_WIDTH = 3.0
#: the default soil: one homogeneous half-space
DEFAULT_SOIL_LAYERS: tuple[dict[str, float | None], ...] = (
    {
        "thickness": None,
        "shear_wave_speed": 250.0,
        "compression_wave_speed": 500.0,
        "density": 1900.0,
        "damping_ratio": 0.03,
    },
)

#: a rail's dynamic stiffness per unit length ``R(k, omega)`` [N/m^2] (force per length that
#: holds the rail at a unit displacement ``exp(i (k x + omega t))``), broadcasting
RailStiffness = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class EulerBernoulliRail:
    """Euler-Bernoulli rail: ``R(k, omega) = EI k^4 - m omega^2`` [N/m^2].

    Attributes
    ----------
    bending_stiffness : float
        EI [N m^2].
    mass_per_length : float
        m [kg/m].
    """

    bending_stiffness: float
    mass_per_length: float

    def __call__(self, wavenumber: np.ndarray, angular_frequency: np.ndarray) -> np.ndarray:
        """Dynamic stiffness [N/m^2] at wavenumber [1/m] and angular frequency [rad/s]."""
        k = np.asarray(wavenumber, dtype=float)
        w = np.asarray(angular_frequency, dtype=float)
        return self.bending_stiffness * k**4 - self.mass_per_length * w**2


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


def _finite_positive(name: str, value: Any, *, allow_zero: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = float("nan")
    ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok or isinstance(value, bool):
        what = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} = {value!r}: must be a finite number {what}")
    return v


@dataclass(frozen=True)
class TrackOnSoil:
    """An infinite straight track on the soil (per rail; the track is symmetric).

    Attributes
    ----------
    bending_stiffness : float
        Rail EI [N m^2].
    rail_mass_per_length : float
        Rail m [kg/m].
    foundation_stiffness, foundation_damping : float
        Kelvin layer per rail, ``k_f`` [N/m^2] and ``c_f`` [N s/m^2].
    track_mass_per_length : float
        Smeared mass of sleepers and ballast of **both** rails [kg/m] (each rail carries half).
    track_width : float
        Width b of the strip that loads the soil [m].
    soil : object
        The soil (:class:`hsrdyna.soil.layers.Soil`, or what ``flexibility`` takes).
    rail_stiffness : callable, optional
        ``R(k, omega)`` [N/m^2] replacing the Euler-Bernoulli rail built from
        ``bending_stiffness`` and ``rail_mass_per_length`` (e.g. a Timoshenko rail).
    flexibility : callable, optional
        The soil's surface flexibility ``H(soil, k_r, omega)``; default the package's
        :func:`hsrdyna.soil.flexibility.surface_flexibility`.
    grid : WavenumberGrid
        Discretisation of the wavenumber integrals.
    """

    bending_stiffness: float
    rail_mass_per_length: float
    foundation_stiffness: float
    foundation_damping: float
    track_mass_per_length: float
    track_width: float
    soil: Any
    rail_stiffness: RailStiffness | None = None
    flexibility: Flexibility | None = None
    grid: WavenumberGrid = WavenumberGrid()

    def __post_init__(self) -> None:
        for name in ("bending_stiffness", "rail_mass_per_length", "foundation_stiffness"):
            _finite_positive(name, getattr(self, name))
        for name in ("foundation_damping", "track_mass_per_length"):
            _finite_positive(name, getattr(self, name), allow_zero=True)
        _finite_positive("track_width", self.track_width)
        layers = getattr(self.soil, "layers", ())
        for i, layer in enumerate(layers if isinstance(layers, tuple | list) else ()):
            beta = getattr(layer, "damping_ratio", None)
            if beta is not None and not beta > 0:
                raise ValueError(
                    f"soil.layers[{i}].damping_ratio = {beta!r}: the moving-load solution needs "
                    "a damped soil (> 0): an undamped layer has real poles in the wavenumber "
                    "integrals once a load is faster than its waves"
                )

    @classmethod
    def from_config(
        cls,
        cfg: Any,
        *,
        soil: Any = None,
        track_mass_per_length: float | None = None,
        track_width: float | None = None,
        rail_stiffness: RailStiffness | None = None,
        flexibility: Flexibility | None = None,
        grid: WavenumberGrid | None = None,
    ) -> TrackOnSoil:
        """The track of a configuration (``track.rail``, ``track.foundation``) on a soil.

        Parameters
        ----------
        cfg : hsrdyna.config.Config
        soil : Soil, list of layer dicts or None
            None: the configuration's ``soil.layers``; a list of dicts is passed to
            :meth:`hsrdyna.soil.layers.Soil.from_config`.
        track_mass_per_length, track_width : float, optional
            [kg/m] (both rails) and [m]; None: the configuration's ``soil`` values.
        rail_stiffness, flexibility, grid
            As the attributes.
        """
        rail, fnd = cfg.track.rail, cfg.track.foundation
        own = getattr(cfg, "soil", None)
        if soil is None and own is not None:
            soil = own
        if track_mass_per_length is None:
            track_mass_per_length = (
                DEFAULT_TRACK_MASS_PER_LENGTH if own is None else own.track_mass_per_length
            )
        if track_width is None:
            track_width = DEFAULT_TRACK_WIDTH if own is None else own.track_width
        return cls(
            bending_stiffness=float(rail.bending_stiffness),
            rail_mass_per_length=float(rail.mass_per_length),
            foundation_stiffness=float(fnd.stiffness),
            foundation_damping=float(fnd.damping),
            track_mass_per_length=float(track_mass_per_length),
            track_width=float(track_width),
            soil=_as_soil(soil) if flexibility is None else soil,
            rail_stiffness=rail_stiffness or rail_dynamic_stiffness(rail),
            flexibility=flexibility,
            grid=WavenumberGrid() if grid is None else grid,
        )

    def rail(self, wavenumber: np.ndarray, angular_frequency: np.ndarray) -> np.ndarray:
        """The rail's dynamic stiffness ``R(k, omega)`` [N/m^2]."""
        if self.rail_stiffness is not None:
            return np.asarray(self.rail_stiffness(wavenumber, angular_frequency))
        return EulerBernoulliRail(self.bending_stiffness, self.rail_mass_per_length)(
            wavenumber, angular_frequency
        )


def _as_soil(soil: Any) -> Any:
    from hsrdyna.soil.layers import Soil

    if soil is None:
        return Soil.from_config([dict(d) for d in DEFAULT_SOIL_LAYERS])
    if isinstance(soil, Soil):
        return soil
    if hasattr(soil, "layers"):  # the config's SoilParams
        return Soil.from_config(soil)
    if isinstance(soil, Sequence) and not isinstance(soil, str | bytes):
        return Soil.from_config([dict(d) for d in soil])
    raise ValueError(
        f"soil = {soil!r:.80}: expected a hsrdyna.soil.layers.Soil, a list of layer dicts "
        "(thickness, shear_wave_speed, compression_wave_speed, density, damping_ratio) or None"
    )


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
        ks = g.soil_wavenumbers(layered=not _is_homogeneous(track.soil))
        ky, wy = _cached_strip_nodes(tuple(ks), track.track_width, g.strip_refine)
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


def _is_homogeneous(soil: Any) -> bool:
    """True for a soil that says it is one homogeneous half-space (``is_homogeneous``);
    anything else is treated as layered (the denser wavenumber grid)."""
    return bool(getattr(soil, "is_homogeneous", False))


_NODE_CACHE: dict[tuple[Any, ...], tuple[np.ndarray, np.ndarray]] = {}


def _cached_strip_nodes(
    ks: tuple[float, ...], width: float, refine: float
) -> tuple[np.ndarray, np.ndarray]:
    key = (ks, width, refine)
    if key not in _NODE_CACHE:
        if len(_NODE_CACHE) > 8:
            _NODE_CACHE.clear()
        _NODE_CACHE[key] = strip_nodes(np.asarray(ks), width, refine)
    return _NODE_CACHE[key]


def track_dynamic_stiffness(
    track: TrackOnSoil,
    wavenumber: np.ndarray,
    angular_frequency: np.ndarray,
    strip: np.ndarray,
) -> np.ndarray:
    """``D(k, omega)`` [N/m^2]: the force per length on one rail per unit rail displacement.

    ``D = R + k_f* Z / (k_f* + Z)`` with ``k_f* = k_f + i omega c_f`` and
    ``Z = K / 2 - (M / 2) omega^2`` (``K`` the strip stiffness ``strip``, ``M`` the track mass
    of both rails); downward positive, ``exp(+i omega t)``.
    """
    w = np.asarray(angular_frequency, dtype=float)
    kf = track.foundation_stiffness + 1j * w * track.foundation_damping
    Z = 0.5 * np.asarray(strip) - 0.5 * track.track_mass_per_length * w**2
    return track.rail(wavenumber, w) + kf * Z / (kf + Z)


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
