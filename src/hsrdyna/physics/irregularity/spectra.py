"""Track-irregularity spectra: one-sided vertical-profile PSDs ``G(Omega)`` [m^2/(rad/m)].

Conventions (fixed; peers disagree on them, so every function states them):

* ``Omega = 2 pi / lambda`` [rad/m] is the spatial *angular* frequency (wavenumber), not the
  spatial frequency ``f = 1 / lambda`` [cycle/m].
* ``G`` is **one-sided** (defined for ``Omega > 0`` only) and normalised so that the variance of
  the profile [m^2] is ``sigma^2 = integral of G(Omega) dOmega`` over the band.
* A PSD per cycle/m follows from ``S(f) = 2 pi G(2 pi f)`` [m^2/(cycle/m)] (since
  ``G dOmega = S df``); a two-sided PSD is half the one-sided one on ``-inf..inf``.

The spectra:

* FRA class ``c`` (1 worst ... 6 best): ``G = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2))``
  with ``k = 0.25``, ``Omega_c = 0.8245 rad/m`` and ``A_v`` [m^2 rad/m] per class (Lei & Noda,
  J. Sound Vib. 258(1), 2002). These describe **conventional-speed** track and are far rougher
  than a high-speed line (sigma = 9.2 mm for class 4 and 5.7 mm for class 5 over 1-50 m).
* German high-speed spectrum, low / high interference:
  ``G = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))`` with
  ``Omega_c = 0.8246 rad/m``, ``Omega_r = 0.0206 rad/m``, ``A_v = 4.032e-7 / 10.80e-7 m rad``
  (sigma = 1.58 / 2.58 mm over 1-50 m).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from hsrdyna.errors import ConfigError

__all__ = [
    "FRA_K",
    "FRA_OMEGA_C",
    "FRA_A_V",
    "GERMAN_OMEGA_C",
    "GERMAN_OMEGA_R",
    "GERMAN_A_V",
    "SPECTRA",
    "FRASpectrum",
    "GermanSpectrum",
    "Spectrum",
    "spectrum_from_key",
    "estimate_psd",
]

FRA_K = 0.25
"""Dimensionless factor k of the FRA spectra."""
FRA_OMEGA_C = 0.8245
"""Corner wavenumber Omega_c of the FRA spectra [rad/m]."""
FRA_A_V = {1: 1.2107e-4, 2: 1.0181e-4, 3: 0.6816e-4, 4: 0.5376e-4, 5: 0.2095e-4, 6: 0.0339e-4}
"""Roughness constant A_v of FRA classes 1 (worst) ... 6 (best) [m^2 rad/m]."""
GERMAN_OMEGA_C = 0.8246
"""Corner wavenumber Omega_c of the German high-speed spectrum [rad/m]."""
GERMAN_OMEGA_R = 0.0206
"""Low corner wavenumber Omega_r of the German high-speed spectrum [rad/m]."""
GERMAN_A_V = {"low": 4.032e-7, "high": 10.80e-7}
"""Roughness constant A_v of the German spectrum at low / high interference [m rad]."""
SPECTRA = ("german", "fra")
"""The spectrum names of ``irregularity.random.spectrum``."""


@dataclass(frozen=True)
class FRASpectrum:
    """FRA class spectrum ``G(Omega)`` [m^2/(rad/m)] (one-sided, Omega [rad/m]).

    ``G = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2))``. Conventional-speed track: far
    rougher than a high-speed line.

    Attributes
    ----------
    track_class : int
        FRA class 1 (worst) ... 6 (best).
    """

    track_class: int

    def __post_init__(self) -> None:
        c = self.track_class
        if isinstance(c, bool) or not isinstance(c, numbers.Integral) or int(c) not in FRA_A_V:
            raise ConfigError(
                f"irregularity.random.track_class = {c!r}: must be one of 1, 2, 3, 4, 5, 6 "
                "for spectrum 'fra' (1 worst ... 6 best)"
            )

    @property
    def a_v(self) -> float:
        """A_v [m^2 rad/m]."""
        return FRA_A_V[int(self.track_class)]

    @property
    def label(self) -> str:
        """Short name for tables and figures."""
        return f"FRA class {int(self.track_class)}"

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        """G(Omega) [m^2/(rad/m)] at Omega [rad/m] (> 0)."""
        om2 = np.asarray(omega, dtype=float) ** 2
        return FRA_K * self.a_v * FRA_OMEGA_C**2 / (om2 * (om2 + FRA_OMEGA_C**2))

    def variance(self, omega_min: float, omega_max: float) -> float:
        """Exact ``integral G dOmega`` over [omega_min, omega_max] [rad/m] -> sigma^2 [m^2]."""

        def primitive(om: float) -> float:
            # G = k A_v (1/Omega^2 - 1/(Omega^2 + Omega_c^2))
            return FRA_K * self.a_v * (-1.0 / om - math.atan(om / FRA_OMEGA_C) / FRA_OMEGA_C)

        return primitive(omega_max) - primitive(omega_min)


@dataclass(frozen=True)
class GermanSpectrum:
    """German high-speed spectrum ``G(Omega)`` [m^2/(rad/m)] (one-sided, Omega [rad/m]).

    ``G = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))``.

    Attributes
    ----------
    level : str
        ``"low"`` or ``"high"`` interference.
    """

    level: str

    def __post_init__(self) -> None:
        if not isinstance(self.level, str) or self.level not in GERMAN_A_V:
            raise ConfigError(
                f"irregularity.random.level = {self.level!r}: must be 'low' or 'high' "
                "for spectrum 'german'"
            )

    @property
    def a_v(self) -> float:
        """A_v [m rad]."""
        return GERMAN_A_V[self.level]

    @property
    def label(self) -> str:
        """Short name for tables and figures."""
        return f"German {self.level} interference"

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        """G(Omega) [m^2/(rad/m)] at Omega [rad/m]."""
        om2 = np.asarray(omega, dtype=float) ** 2
        return (
            self.a_v * GERMAN_OMEGA_C**2 / ((om2 + GERMAN_OMEGA_R**2) * (om2 + GERMAN_OMEGA_C**2))
        )

    def variance(self, omega_min: float, omega_max: float) -> float:
        """Exact ``integral G dOmega`` over [omega_min, omega_max] [rad/m] -> sigma^2 [m^2]."""
        wc, wr = GERMAN_OMEGA_C, GERMAN_OMEGA_R
        factor = self.a_v * wc**2 / (wc**2 - wr**2)

        def primitive(om: float) -> float:
            return factor * (math.atan(om / wr) / wr - math.atan(om / wc) / wc)

        return primitive(omega_max) - primitive(omega_min)


Spectrum = FRASpectrum | GermanSpectrum
"""Any spectrum: a callable G(Omega) [m^2/(rad/m)] with ``variance`` and ``label``."""


def spectrum_from_key(
    spectrum: str, level: str | None = "low", track_class: int | None = None
) -> Spectrum:
    """The spectrum named by ``irregularity.random.{spectrum, level, track_class}``.

    Parameters
    ----------
    spectrum : str
        ``"german"`` (then ``level`` is used and ``track_class`` must be None) or ``"fra"``
        (then ``track_class`` 1..6 is used and ``level`` is ignored).
    level : str or None
        ``"low"`` or ``"high"`` interference (German spectrum).
    track_class : int or None
        FRA class 1 (worst) ... 6 (best).

    Returns
    -------
    FRASpectrum or GermanSpectrum
        A callable G(Omega) [m^2/(rad/m)] of Omega [rad/m], one-sided.

    Raises
    ------
    hsrdyna.errors.ConfigError
        An unknown spectrum, level or class, naming the key and the allowed values.
    """
    if spectrum == "german":
        if track_class is not None:
            raise ConfigError(
                f"irregularity.random.track_class = {track_class!r}: must be null for "
                "spectrum 'german' (the German spectrum has a level, 'low' or 'high')"
            )
        return GermanSpectrum(level)  # type: ignore[arg-type]
    if spectrum == "fra":
        if track_class is None:
            raise ConfigError(
                "irregularity.random.track_class = None: spectrum 'fra' needs a class, "
                "one of 1, 2, 3, 4, 5, 6 (1 worst ... 6 best)"
            )
        return FRASpectrum(track_class)
    raise ConfigError(
        f"irregularity.random.spectrum = {spectrum!r}: must be one of "
        + ", ".join(repr(s) for s in SPECTRA)
    )


def estimate_psd(
    eta: np.ndarray, spacing: float, segment_length: float = 512.0
) -> tuple[np.ndarray, np.ndarray]:
    """Welch estimate of a sampled profile in the units of the spectra.

    ``scipy.signal.welch`` (Hann segments, half overlap, ``scaling="density"``) gives the
    one-sided ``S(f)`` [m^2/(cycle/m)] of ``f`` [cycle/m]; this returns
    ``(Omega = 2 pi f [rad/m], G = S / (2 pi) [m^2/(rad/m)])``, comparable with G(Omega).

    Parameters
    ----------
    eta : (n,) array
        Profile [m] at uniform spacing.
    spacing : float
        Sample spacing [m].
    segment_length : float
        Welch segment length [m] (frequency resolution 2 pi / segment_length rad/m); shortened
        to the profile's length if longer.
    """
    from scipy.signal import welch

    eta = np.asarray(eta, dtype=float)
    if eta.ndim != 1 or eta.size < 8:
        raise ValueError(f"eta must be 1-D with at least 8 samples (got shape {eta.shape})")
    if not (math.isfinite(spacing) and spacing > 0):
        raise ValueError(f"spacing = {spacing!r} m: must be a finite number > 0")
    nperseg = int(min(eta.size, max(8, round(segment_length / spacing))))
    f, s_f = welch(eta, fs=1.0 / spacing, nperseg=nperseg)
    return 2 * np.pi * f, s_f / (2 * np.pi)
