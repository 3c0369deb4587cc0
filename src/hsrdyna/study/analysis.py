"""Analysis of a study: the headline numbers read from the table and the base case.

Resonant speeds per wavelength, the wheel-on-track resonance estimated from a case's free
vibration, the step where the rough zone ends, and the choice of the base case (the grid case
nearest to the paper's V = 200 km/h, λ = 1 m, a = 0.5 mm).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from hsrdyna.config.params import StudyParams
from hsrdyna.study.cases import Case
from hsrdyna.units import kmh_to_m_per_s

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

__all__ = [
    "BASE_CASE",
    "nearest",
    "values_at",
    "base_case",
    "wheel_track_frequency",
    "resonant_speeds",
    "rough_zone_step_mm",
]


def nearest(values: Iterable[float], target: float) -> float:
    """The value of ``values`` closest to ``target`` (ties: the smaller)."""
    vals = sorted({float(v) for v in values})
    if not vals:
        raise ValueError("no values")
    return min(vals, key=lambda v: (abs(v - target), v))


#: The paper's base case (Fig. 4): V = 200 km/h, λ = 1 m, a = 0.5 mm.
BASE_CASE = Case(200.0, 1.0, 0.5)


def base_case(study: StudyParams, target: Case = BASE_CASE) -> Case:
    """The grid case nearest to ``target`` axis by axis (the base case itself if in the grid).

    Parameters
    ----------
    study : StudyParams
        The ``study`` section (``cfg.study``).
    target : Case
        The case wanted.
    """
    return Case(
        nearest(study.speeds_kmh, target.speed_kmh),
        nearest(study.wavelengths_m, target.wavelength_m),
        nearest(study.amplitudes_mm, target.amplitude_mm),
    )


def values_at(da: xr.DataArray, dim: str, label, nearest: bool = False) -> np.ndarray:
    """``da.sel({dim: label}).values`` (``method="nearest"`` with ``nearest``), selected with
    numpy on the coordinate's pandas index, as xarray does (``get_loc``, ``get_indexer``):
    the same values, without the Variables xarray builds for the result (whose first build
    imports ``dask.array`` when dask is installed, about 0.4 s of a figure or summary job).

    Raises
    ------
    KeyError
        When ``label`` is not on ``dim`` (without ``nearest``).
    """
    import pandas as pd

    index = pd.Index(np.asarray(da[dim].values))
    if nearest:
        k = int(index.get_indexer([label], method="nearest")[0])
    else:
        k = index.get_loc(label)
        if not isinstance(k, int | np.integer):
            raise KeyError(f"{dim} = {label!r} is not one value of the coordinate")
    return np.take(np.asarray(da.values), int(k), axis=da.get_axis_num(dim))


def wheel_track_frequency(
    ds: xr.Dataset, wheel: int = 1, band_hz: tuple[float, float] = (20.0, 300.0)
) -> float | None:
    """Estimate the wheel-on-track resonance [Hz] from a case's free vibration.

    After the wheels of the front bogie have left the rough zone, the leading wheel vibrates
    freely on the rail; the peak of the amplitude spectrum of its contact force within
    ``band_hz`` (above the car body and bogie modes) is the damped wheel-on-track natural
    frequency.

    Parameters
    ----------
    ds : xarray.Dataset
        A case (layout of :func:`hsrdyna.simulate`).
    wheel : int
        Wheel whose force is analysed (1 or 2: a front-bogie wheel).
    band_hz : (float, float)
        Frequency band searched [Hz].

    Returns
    -------
    float or None
        The frequency [Hz], or None when the free-vibration record is too short.
    """
    from hsrdyna.config.yamlio import read_yaml

    if "rough_zone_end_m" in ds.attrs:  # the zone the case ran (hsrdyna.outputs.dataset)
        rough_end = float(ds.attrs["rough_zone_end_m"])
    else:
        cfg = read_yaml(ds.attrs["config"])
        rough_end = float(cfg["irregularity"]["rough_start"]) + float(
            cfg["irregularity"]["rough_length"]
        )
    offsets = np.asarray(ds["wheel_offset"].values, dtype=float)
    speed = kmh_to_m_per_s(float(ds.attrs["speed_kmh"]))
    t = np.asarray(ds["time"].values, dtype=float)
    # both wheels of the front bogie 1 m past the rough zone
    t_free = (rough_end + 1.0 - min(offsets[0], offsets[1])) / speed
    sel = t >= t_free
    if sel.sum() < 32:
        return None
    f = np.asarray(values_at(ds["contact_force"], "wheel", wheel), dtype=float)[sel]
    dt = float(np.median(np.diff(t[sel])))
    f = f - f.mean()
    n = int(2 ** math.ceil(math.log2(16 * f.size)))
    spec = np.abs(np.fft.rfft(f * np.hanning(f.size), n))
    freq = np.fft.rfftfreq(n, dt)
    band = (freq >= band_hz[0]) & (freq <= band_hz[1])
    if not band.any() or spec[band].max() <= 0:
        return None
    return float(freq[band][np.argmax(spec[band])])


def resonant_speeds(df: pd.DataFrame, amplitude_mm: float = 0.5, wheel: int = 1) -> pd.DataFrame:
    """Speed of the largest DAF for each wavelength.

    Parameters
    ----------
    df : pandas.DataFrame
        The study table (:func:`daf_table`).
    amplitude_mm : float
        Amplitude [mm] (the nearest in the table is used).
    wheel : int
        Wheel (1 = front).

    Returns
    -------
    pandas.DataFrame
        Columns ``wavelength_m, amplitude_mm, resonant_speed_kmh, max_daf, at_range_edge``;
        the speed is the grid point of the largest DAF (no interpolation), and
        ``at_range_edge`` says the maximum lies at the lowest or highest speed of the grid
        (the true resonance may be outside it).
    """
    import pandas as pd

    a = nearest(df["amplitude_mm"], amplitude_mm)
    sub = df[(df["amplitude_mm"] == a) & (df["wheel"] == wheel)]
    vmin, vmax = df["speed_kmh"].min(), df["speed_kmh"].max()
    rows = []
    for lam, grp in sub.groupby("wavelength_m", sort=True):
        best = grp.loc[grp["daf"].idxmax()]
        v = float(best["speed_kmh"])
        rows.append(
            {
                "wavelength_m": float(lam),
                "amplitude_mm": a,
                "resonant_speed_kmh": v,
                "max_daf": float(best["daf"]),
                "at_range_edge": bool(len(grp) > 1 and v in (vmin, vmax)),
            }
        )
    return pd.DataFrame(rows)


def rough_zone_step_mm(rough_length_m: float, wavelength_m: float, amplitude_mm: float) -> float:
    """Height of the step [mm] where the sinusoidal rough zone ends.

    ``eta`` is ``a sin(2π (x - x_r0)/λ)`` inside the zone and zero after it, so unless the
    zone holds a whole number of wavelengths the rail surface jumps by
    ``a |sin(2π L_r/λ)|`` at ``x_r0 + L_r``; the wheels hit that step.
    """
    return abs(amplitude_mm * math.sin(2.0 * math.pi * rough_length_m / wavelength_m))
