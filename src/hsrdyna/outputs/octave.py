"""One-third-octave band spectra of time histories (ground force, accelerations).

Band centres are the IEC 61260-1 base-10 exact mid-band frequencies
``f_m = 1000 * 10^(n/10)`` Hz with edges ``f_m * 10^(±1/20)``.

Method: the one-sided power spectral density of the whole record by
:func:`scipy.signal.periodogram` (rectangular window, mean removed by default), integrated
over each band (the bins whose frequency lies in the band, each weighted by its share of
the band). By Parseval the band mean squares then sum to the record's mean square, which a
pass-by (a transient, not a stationary signal) needs: a filter bank
(:func:`scipy.signal.butter` + ``sosfilt``) would need a settling time of several periods of
the lowest band, which a 3 s pass-by does not give below about 3 Hz, and Welch averaging over
shorter segments would lose the low bands altogether. A band narrower than the frequency
resolution ``1 / T`` of the record is not resolved and is returned as NaN.

Levels: ``L = 10 log10(mean square / reference²)`` dB, with the reference 1 N for forces
(:data:`FORCE_REFERENCE`) and 1e-6 m/s² for accelerations (:data:`ACCELERATION_REFERENCE`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy.signal import periodogram

__all__ = [
    "ACCELERATION_REFERENCE",
    "FORCE_REFERENCE",
    "BandSpectrum",
    "band_centres",
    "third_octave_levels",
    "spectra_dataset",
]

FORCE_REFERENCE = 1.0  #: reference of force levels [N]
ACCELERATION_REFERENCE = 1e-6  #: reference of acceleration levels [m/s²]


def band_centres(f_min: float, f_max: float) -> np.ndarray:
    """IEC 61260-1 base-10 exact one-third-octave mid-band frequencies [Hz] whose bands lie
    within [f_min, f_max]."""
    n0 = int(np.ceil(10 * np.log10(f_min / 1000.0) + 0.5 - 1e-9))
    n1 = int(np.floor(10 * np.log10(f_max / 1000.0) - 0.5 + 1e-9))
    return 1000.0 * 10.0 ** (np.arange(n0, n1 + 1) / 10.0)


@dataclass(frozen=True)
class BandSpectrum:
    """One-third-octave band spectrum of one history.

    Attributes
    ----------
    centre, lower, upper : ndarray (n_band,)
        Exact mid-band and edge frequencies [Hz].
    mean_square : ndarray (n_band,)
        Mean square of the history in each band [unit²]; NaN where not resolved.
    level : ndarray (n_band,)
        ``10 log10(mean_square / reference²)`` [dB].
    reference : float
        Reference value of the level, in the history's unit.
    """

    centre: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    mean_square: np.ndarray
    level: np.ndarray
    reference: float


def third_octave_levels(
    y: np.ndarray,
    fs: float,
    reference: float,
    f_min: float = 1.0,
    f_max: float | None = None,
    detrend: str | bool = "constant",
) -> BandSpectrum:
    """One-third-octave band levels of a uniformly sampled history.

    Parameters
    ----------
    y : ndarray (n,)
        The history (any unit).
    fs : float
        Sampling frequency [Hz].
    reference : float
        Reference of the level, in y's unit (1 N, 1e-6 m/s²).
    f_min, f_max : float
        Bands fully inside [f_min, f_max] [Hz]; f_max defaults to 0.8 × the Nyquist
        frequency.
    detrend : {"constant", False}
        Remove the mean first (the static part of a force) or not.
    """
    y = np.asarray(y, dtype=float)
    if f_max is None:
        f_max = 0.8 * fs / 2
    centre = band_centres(f_min, f_max)
    lower, upper = centre * 10 ** (-1 / 20), centre * 10 ** (1 / 20)
    f, p = periodogram(y, fs=fs, window="boxcar", detrend=detrend, scaling="density")
    df = fs / y.size
    # each bin covers [f - df/2, f + df/2]: its share of every band by overlap
    lo_bin, hi_bin = f - df / 2, f + df / 2
    ms = np.empty(centre.size)
    for b in range(centre.size):
        overlap = np.clip(np.minimum(hi_bin, upper[b]) - np.maximum(lo_bin, lower[b]), 0, None)
        ms[b] = np.sum(p * overlap)
    ms[(upper - lower) < df] = np.nan
    with np.errstate(divide="ignore", invalid="ignore"):
        level = 10 * np.log10(ms / reference**2)
    return BandSpectrum(centre, lower, upper, ms, level, reference)


def spectra_dataset(ds: xr.Dataset, f_min: float = 1.0, f_max: float | None = None) -> xr.Dataset:
    """Band levels of a case file's observation histories as a Dataset.

    Variables ``<name>_level(band, ...)`` [dB] for ``ground_force`` (re 1 N),
    ``rail_acceleration_at_point``, ``car_body_acceleration`` and ``bogie_acceleration``
    (re 1e-6 m/s²), whichever the file has, over the stored samples (zeros outside the
    window included: the level is that of the whole record); coordinate ``band`` = exact
    mid-band frequency [Hz].
    """
    t = ds.time.values
    fs = 1.0 / (t[1] - t[0])
    refs = {
        "ground_force": (FORCE_REFERENCE, "1 N"),
        "rail_acceleration_at_point": (ACCELERATION_REFERENCE, "1e-6 m s-2"),
        "car_body_acceleration": (ACCELERATION_REFERENCE, "1e-6 m s-2"),
        "bogie_acceleration": (ACCELERATION_REFERENCE, "1e-6 m s-2"),
    }
    out = {}
    centre = None
    for name, (ref, ref_text) in refs.items():
        if name not in ds:
            continue
        da = ds[name]
        other = [d for d in da.dims if d != "time"][0]
        levels = []
        for k in range(da.sizes[other]):
            sp = third_octave_levels(da.isel({other: k}).values, fs, ref, f_min, f_max)
            levels.append(sp.level)
            centre = sp.centre
        out[f"{name}_level"] = xr.Variable(
            ("band", other),
            np.array(levels).T,
            attrs={
                "units": "dB",
                "long_name": f"one-third-octave band level of {name}",
                "reference_value": ref_text,
                "comment": "10 log10(band mean square / reference^2); periodogram of the "
                "whole record integrated over IEC 61260-1 base-10 bands; NaN "
                "where the band is narrower than 1 / record length",
            },
        )
    coords = {}
    if centre is not None:
        coords["band"] = xr.Variable(
            ("band",),
            centre,
            attrs={"units": "Hz", "long_name": "exact mid-band frequency (IEC 61260-1 base 10)"},
        )
    for c in ("point", "car", "bogie"):
        if c in ds.coords:
            coords[c] = ds[c].variable
    return xr.Dataset(out, coords=coords, attrs={"source": ds.attrs.get("source", "hsrdyna")})
