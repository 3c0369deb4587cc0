"""Stationary random rail profile from a track spectrum: the generator of the contract.

The algorithm is part of the interface (the same seed gives the same track in any
implementation that follows it):

* band ``[Omega_min, Omega_max] = [2 pi / lambda_max, 2 pi / lambda_min]`` [rad/m];
* ``N`` harmonics at the midpoints ``Omega_k = Omega_min + (k - 1/2) dOmega``,
  ``dOmega = (Omega_max - Omega_min) / N``, ``k = 1 ... N``;
* amplitudes ``A_k = sqrt(2 G(Omega_k) dOmega)`` [m] (G one-sided, m^2/(rad/m));
* phases ``phi = numpy.random.default_rng(seed).uniform(0, 2 pi, N)`` in ``k`` order;
* ``eta(x) = w(x) sum_k A_k cos(Omega_k (x - x_s) + phi_k)`` [m] on ``[x_s, x_s + L]``, zero
  outside, with the raised-cosine taper ``w = (1 - cos(pi s / T)) / 2`` over the first and last
  ``T`` metres (``s`` the distance from the nearer end) and ``w = 1`` in between.

The variance of the untapered sum (over the phases, and over a full beat length
``2 pi / dOmega`` of one realisation) is ``sum_k A_k^2 / 2``, the midpoint rule of
``integral G dOmega`` over the band.

Evaluation. The solver samples the profile at every wheel at every time step, so the harmonic
sum is not evaluated there directly (``N`` cosines per point). It is computed once, exactly, on
a uniform grid of spacing ``h`` (default ``lambda_min / 32``) together with its exact slope, by
blocks of grid points as matrix products (``cos(a + b) = cos a cos b - sin a sin b``: ``O(N)``
cosines per block instead of per point, memory bounded by the block size), and evaluated by
cubic Hermite interpolation (C1, exact at the nodes). The interpolation error is bounded by
``h^4 / 384 * max|eta''''| <= h^4 / 384 * sum_k A_k Omega_k^4`` (see
:attr:`RandomProfile.interpolation_error_bound`); the taper is applied exactly. The grid costs
``16 / h`` bytes per metre (0.5 MB per km at h = 1/32 m). :meth:`RandomProfile.exact` evaluates
the sum directly (in chunks of points) for checks.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from hsrdyna.errors import ConfigError
from hsrdyna.physics.irregularity.checks import finite_number, integer_at_least, positive_number
from hsrdyna.physics.irregularity.spectra import Spectrum, spectrum_from_key

__all__ = [
    "RandomProfile",
    "GRID_POINTS_PER_MIN_WAVELENGTH",
    "harmonic_band",
    "harmonic_sum_on_grid",
    "check_wavelength_resolved",
    "MIN_ELEMENTS_PER_WAVELENGTH",
    "random_profile_from_mapping",
]

GRID_POINTS_PER_MIN_WAVELENGTH = 32
"""Default interpolation grid: ``h = wavelength_min / 32`` (error bound ~1e-6 of sigma)."""

KEY = "irregularity.random"
MIN_ELEMENTS_PER_WAVELENGTH = 4
"""The shortest generated wavelength must span at least this many fine rail elements."""
_BLOCK = 256  # grid points per block of the matrix evaluation
_CHUNK_ELEMENTS = 1 << 21  # bounded temporary arrays (16 MB of float64)


def harmonic_band(
    wavelength_min: float, wavelength_max: float, harmonics: int
) -> tuple[np.ndarray, float]:
    """Midpoint harmonics of the band: ``(Omega_k [rad/m], dOmega [rad/m])``, k = 1..N."""
    om_min = 2 * math.pi / wavelength_max
    om_max = 2 * math.pi / wavelength_min
    d_om = (om_max - om_min) / harmonics
    k = np.arange(1, harmonics + 1, dtype=float)
    return om_min + (k - 0.5) * d_om, d_om


def harmonic_sum_on_grid(
    amplitudes: np.ndarray,
    omegas: np.ndarray,
    phases: np.ndarray,
    spacing: float,
    count: int,
    derivative: bool = False,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """``sum_k A_k cos(Omega_k s_j + phi_k)`` [m] at ``s_j = j * spacing``, j = 0..count-1.

    Exact up to rounding: grid points are taken in blocks of ``B`` points starting at ``S_b``;
    ``cos(Omega (S_b + m h) + phi) = cos(Omega S_b + phi) cos(Omega m h)
    - sin(Omega S_b + phi) sin(Omega m h)``, so each block is a matrix product and only
    ``N (B + count / B)`` cosines are evaluated. Memory is bounded by the chunk size.

    Parameters
    ----------
    amplitudes, omegas, phases : (N,) arrays
        A_k [m], Omega_k [rad/m], phi_k [rad].
    spacing : float
        Grid spacing h [m].
    count : int
        Number of grid points.
    derivative : bool
        Also return the slope ``d/ds`` [m/m].
    """
    a = np.asarray(amplitudes, dtype=float)
    om = np.asarray(omegas, dtype=float)
    ph = np.asarray(phases, dtype=float)
    n_blocks = -(-count // _BLOCK)
    m = np.arange(_BLOCK, dtype=float) * spacing
    cos_m = np.cos(np.outer(m, om))  # (B, N)
    sin_m = np.sin(np.outer(m, om))
    values = np.empty(n_blocks * _BLOCK)
    slopes = np.empty(n_blocks * _BLOCK) if derivative else None
    rows = max(1, _CHUNK_ELEMENTS // om.size)
    for b0 in range(0, n_blocks, rows):
        b1 = min(n_blocks, b0 + rows)
        start = np.arange(b0, b1, dtype=float) * (_BLOCK * spacing)
        arg = np.outer(start, om) + ph  # (nb, N)
        c = np.cos(arg) * a
        s = np.sin(arg) * a
        sl = slice(b0 * _BLOCK, b1 * _BLOCK)
        values[sl] = (c @ cos_m.T - s @ sin_m.T).ravel()
        if slopes is not None:
            slopes[sl] = (-(s * om) @ cos_m.T - (c * om) @ sin_m.T).ravel()
    if slopes is None:
        return values[:count]
    return values[:count], slopes[:count]


def _check_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or int(seed) < 0:
        raise ConfigError(
            f"{KEY}.seed = {seed!r}: must be a non-negative integer (not a float or a bool)"
        )
    return int(seed)


#: points per block of :meth:`RandomProfile.__call__` (16 k points: 128 kB an array)
EVAL_BLOCK = 16384


@dataclass(frozen=True)
class RandomProfile:
    """A random rail profile ``eta(x)`` [m] by the contract's generator (see the module).

    Attributes
    ----------
    spectrum : FRASpectrum or GermanSpectrum
        One-sided G(Omega) [m^2/(rad/m)] of Omega [rad/m].
    seed : int
        Seed of ``numpy.random.default_rng`` (non-negative integer).
    start : float
        x_s [m], where the zone starts.
    length : float
        L [m] of the zone.
    taper : float
        T [m] of the raised-cosine taper at both ends (0 <= 2 T <= L).
    wavelength_min, wavelength_max : float
        Band limits lambda_min < lambda_max [m].
    harmonics : int
        N, the number of harmonics (>= 1).
    grid_spacing : float or None
        Interpolation grid h [m]; None: ``wavelength_min / 32``.
    """

    spectrum: Spectrum
    seed: int = 0
    start: float = 20.0
    length: float = 100.0
    taper: float = 5.0
    wavelength_min: float = 1.0
    wavelength_max: float = 50.0
    harmonics: int = 2000
    grid_spacing: float | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not (callable(self.spectrum) and hasattr(self.spectrum, "variance")):
            raise ConfigError(
                f"{KEY}.spectrum = {self.spectrum!r}: must be a spectrum object "
                "(FRASpectrum, GermanSpectrum; see spectrum_from_key)"
            )
        _check_seed(self.seed)
        finite_number(f"{KEY}.start", self.start, "m")
        length = positive_number(f"{KEY}.length", self.length, "m")
        lo = positive_number(f"{KEY}.wavelength_min", self.wavelength_min, "m")
        hi = positive_number(f"{KEY}.wavelength_max", self.wavelength_max, "m")
        if not lo < hi:
            raise ConfigError(
                f"{KEY}.wavelength_min = {self.wavelength_min!r} m: must be smaller than "
                f"{KEY}.wavelength_max = {self.wavelength_max!r} m"
            )
        integer_at_least(f"{KEY}.harmonics", self.harmonics, 1)
        taper = finite_number(f"{KEY}.taper", self.taper, "m")
        if not (taper >= 0 and 2 * taper <= length):
            raise ConfigError(
                f"{KEY}.taper = {self.taper!r} m: must be >= 0 and at most half of "
                f"{KEY}.length = {self.length!r} m (the taper acts at both ends)"
            )
        if self.grid_spacing is not None:
            h = positive_number("grid_spacing", self.grid_spacing, "m")
            if h > lo / 4:
                raise ConfigError(
                    f"grid_spacing = {h!r} m: must be at most wavelength_min / 4 = {lo / 4:g} m"
                )

    # --- the harmonics -------------------------------------------------------------------
    @cached_property
    def wavenumbers(self) -> np.ndarray:
        """Omega_k [rad/m], k = 1..N (midpoints of the band)."""
        return harmonic_band(self.wavelength_min, self.wavelength_max, self.harmonics)[0]

    @property
    def wavenumber_step(self) -> float:
        """dOmega [rad/m]."""
        om_min, om_max = self.band
        return (om_max - om_min) / int(self.harmonics)

    @cached_property
    def amplitudes(self) -> np.ndarray:
        """A_k = sqrt(2 G(Omega_k) dOmega) [m]."""
        om, d_om = harmonic_band(self.wavelength_min, self.wavelength_max, self.harmonics)
        return np.sqrt(2 * self.spectrum(om) * d_om)

    @cached_property
    def phases(self) -> np.ndarray:
        """phi_k [rad] = ``numpy.random.default_rng(seed).uniform(0, 2 pi, N)``."""
        return np.random.default_rng(int(self.seed)).uniform(0, 2 * np.pi, int(self.harmonics))

    @property
    def band(self) -> tuple[float, float]:
        """(Omega_min, Omega_max) [rad/m]."""
        return (2 * math.pi / self.wavelength_max, 2 * math.pi / self.wavelength_min)

    @property
    def band_variance(self) -> float:
        """Target variance ``integral G dOmega`` over the band [m^2] (closed form)."""
        return self.spectrum.variance(*self.band)

    @property
    def harmonic_variance(self) -> float:
        """Variance of the untapered sum, ``sum_k A_k^2 / 2`` [m^2]."""
        return float(np.sum(self.amplitudes**2) / 2)

    @property
    def extent(self) -> tuple[float, float]:
        """[x_s, x_s + L] [m]; eta is zero outside."""
        return (float(self.start), float(self.start) + float(self.length))

    # --- evaluation ----------------------------------------------------------------------
    @property
    def spacing(self) -> float:
        """Interpolation grid spacing h [m]."""
        if self.grid_spacing is not None:
            return float(self.grid_spacing)
        return float(self.wavelength_min) / GRID_POINTS_PER_MIN_WAVELENGTH

    @cached_property
    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """Exact harmonic sum and its slope at ``s_j = j h`` covering [0, L]: ([m], [m/m])."""
        count = math.ceil(float(self.length) / self.spacing - 1e-9) + 1
        return harmonic_sum_on_grid(
            self.amplitudes, self.wavenumbers, self.phases, self.spacing, count, derivative=True
        )

    @property
    def interpolation_error_bound(self) -> float:
        """Bound [m] of |interpolated - exact| harmonic sum: ``h^4/384 sum_k A_k Omega_k^4``."""
        return self.spacing**4 / 384 * float(np.sum(self.amplitudes * self.wavenumbers**4))

    def taper_weight(self, s: np.ndarray) -> np.ndarray:
        """w(s) of the raised-cosine taper, s [m] from the zone start (1 in the middle)."""
        s = np.asarray(s, dtype=float)
        t = float(self.taper)
        if t == 0:
            return np.ones_like(s)
        d = np.minimum(s, float(self.length) - s)
        w = np.ones_like(d)
        ramp = d < t  # the cosine only where it is needed (the same values)
        if ramp.any():
            w[ramp] = 0.5 * (1 - np.cos(np.pi * np.clip(d[ramp], 0, t) / t))
        return w

    def untapered(self, x: np.ndarray) -> np.ndarray:
        """The harmonic sum at x [m] (cubic Hermite on the grid), zero outside the zone."""
        x = np.asarray(x, dtype=float)
        s = x - float(self.start)
        inside = (s >= 0) & (s <= float(self.length))
        values, slopes = self.grid
        h = self.spacing
        sc = np.clip(s, 0, float(self.length))
        j = np.minimum((sc / h).astype(np.intp), values.size - 2)
        t = sc / h - j
        t2 = t * t
        t3 = t2 * t
        p = (
            (2 * t3 - 3 * t2 + 1) * values[j]
            + (t3 - 2 * t2 + t) * h * slopes[j]
            + (-2 * t3 + 3 * t2) * values[j + 1]
            + (t3 - t2) * h * slopes[j + 1]
        )
        return np.where(inside, p, 0.0)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """eta(x) [m] at track positions x [m] (any shape); zero outside the zone.

        Evaluated in blocks of :data:`EVAL_BLOCK` points, so that the temporaries of the
        element-wise formula stay in the core's cache (the same operations on each point:
        the same values, about twice as fast on a long run's chunk). The time integration
        evaluates its chunks with the compiled loop of :mod:`hsrdyna.kernels.profile` instead
        (:func:`hsrdyna.solver.chunks.irregularity_chunk`, from :meth:`hermite_arguments`):
        the same operations, the same values."""
        x = np.asarray(x, dtype=float)
        flat = x.ravel()
        if flat.size <= EVAL_BLOCK:
            return self.untapered(x) * self.taper_weight(x - float(self.start))
        out = np.empty(flat.size)
        for i in range(0, flat.size, EVAL_BLOCK):
            xb = flat[i : i + EVAL_BLOCK]
            out[i : i + EVAL_BLOCK] = self.untapered(xb) * self.taper_weight(xb - float(self.start))
        return out.reshape(x.shape)

    def hermite_arguments(self) -> tuple[np.ndarray, np.ndarray, float, float, float, float]:
        """What a compiled evaluation of :meth:`__call__` needs: the grid's values [m] and
        slopes [m/m], its spacing, the zone's start and length and the taper [m]."""
        values, slopes = self.grid
        return (
            values,
            slopes,
            float(self.spacing),
            float(self.start),
            float(self.length),
            float(self.taper),
        )

    def exact(self, x: np.ndarray, taper: bool = True) -> np.ndarray:
        """eta(x) [m] by the direct sum over the harmonics (chunked: bounded memory; slow)."""
        x = np.asarray(x, dtype=float)
        s = (x - float(self.start)).ravel()
        out = np.empty(s.size)
        rows = max(1, _CHUNK_ELEMENTS // int(self.harmonics))
        for i in range(0, s.size, rows):
            arg = np.outer(s[i : i + rows], self.wavenumbers) + self.phases
            out[i : i + rows] = np.cos(arg) @ self.amplitudes
        out = out.reshape(x.shape)
        s = s.reshape(x.shape)
        if taper:
            out = out * self.taper_weight(s)
        return np.where((s >= 0) & (s <= float(self.length)), out, 0.0)


def check_wavelength_resolved(wavelength_min: float, fine_element_size: float) -> None:
    """Refuse a band whose shortest wavelength spans fewer than 4 fine rail elements.

    Parameters
    ----------
    wavelength_min : float
        lambda_min [m] of ``irregularity.random``.
    fine_element_size : float
        ``track.mesh.fine_element_size`` [m].
    """
    limit = MIN_ELEMENTS_PER_WAVELENGTH * float(fine_element_size)
    if float(wavelength_min) < limit:
        raise ConfigError(
            f"{KEY}.wavelength_min = {wavelength_min!r} m: shorter than "
            f"{MIN_ELEMENTS_PER_WAVELENGTH} fine elements (4 x track.mesh.fine_element_size = "
            f"{limit:g} m); raise it to >= {limit:g} m or refine the mesh"
        )


def random_profile_from_mapping(params: dict, grid_spacing: float | None = None) -> RandomProfile:
    """A :class:`RandomProfile` from the ``irregularity.random`` mapping of the config.

    Keys: ``spectrum, level, track_class, wavelength_min, wavelength_max, harmonics, seed,
    start, length, taper`` (lengths in m), as in the configuration.
    """
    known = {
        "spectrum",
        "level",
        "track_class",
        "wavelength_min",
        "wavelength_max",
        "harmonics",
        "seed",
        "start",
        "length",
        "taper",
    }
    unknown = sorted(set(params) - known)
    if unknown:
        raise ConfigError(
            f"{KEY}: unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(known))}"
        )
    p = dict(params)
    spectrum = spectrum_from_key(
        p.pop("spectrum", "german"), p.pop("level", "low"), p.pop("track_class", None)
    )
    return RandomProfile(spectrum=spectrum, grid_spacing=grid_spacing, **p)
