"""Statistics of the DAF over random tracks, and Eisenmann's dynamic factor beside them.

Two pure functions for the study's seed axis and its figure:

* :func:`daf_statistics` — per combination of the other axes and per wheel: the number of
  tracks ``n``, the mean and the standard deviation of the DAF [1] and its 95 % and 99.7 %
  quantiles over the values of one column (the seed);
* :func:`eisenmann_factor` — the practitioners' estimate ``1 + t phi (1 + (V - 60)/140)``
  (Eisenmann's dynamic factor; ``t = 3`` for 99.7 %, ``phi`` 0.1 / 0.2 / 0.3 for very good /
  good / poor track, V in km/h).

**Quantile method.** ``numpy.quantile(..., method="linear")`` (numpy's default, Hyndman &
Fan's definition 7): the sorted sample ``x_(1) <= ... <= x_(n)`` is interpolated linearly at
the rank ``1 + p (n - 1)``. For ``n = 20`` tracks the 95 % quantile lies at rank 19.05 (5 % of
the way from the second largest to the largest DAF) and the 99.7 % quantile at rank 19.943,
i.e. almost the largest of the 20: a 99.7 % quantile of 20 samples cannot be extrapolated
beyond the sample, so it estimates the 99.7 % quantile of the population only roughly (it is
biased low; 20 tracks give the 95 % quantile to about one standard deviation of the DAF).
Quote the number of tracks next to it.

**Eisenmann above 200 km/h.** The formula was fitted to measurements up to 200 km/h and is
stated for V <= 200 km/h; below 60 km/h the speed term is 1. hsrdyna caps the speed term at
V = 200 km/h by default (the factor is then constant above 200 km/h, as it is commonly
applied at high speed: ``1 + t phi * 2``); ``cap=False`` extrapolates the straight line
instead, for comparison. Either way, above 200 km/h it is outside the range the formula was
derived for: say so next to any figure that shows it there.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

__all__ = [
    "QUANTILES",
    "QUANTILE_METHOD",
    "TRACK_QUALITY",
    "EISENMANN_T_99_7",
    "EISENMANN_V_MIN_KMH",
    "EISENMANN_V_MAX_KMH",
    "daf_statistics",
    "eisenmann_factor",
]

#: quantile column name -> probability
QUANTILES: dict[str, float] = {"q95": 0.95, "q99_7": 0.997}
#: numpy's quantile method used (its default, Hyndman & Fan definition 7)
QUANTILE_METHOD = "linear"
#: Eisenmann's track-quality factor phi [1]
TRACK_QUALITY: dict[str, float] = {"very_good": 0.1, "good": 0.2, "poor": 0.3}
#: Eisenmann's t for a 99.7 % statistical certainty (t = 1: 68.3 %, t = 2: 95.5 %)
EISENMANN_T_99_7 = 3.0
#: below this speed [km/h] the speed term of Eisenmann's factor is 1
EISENMANN_V_MIN_KMH = 60.0
#: the formula is stated up to this speed [km/h]; the speed term is capped here by default
EISENMANN_V_MAX_KMH = 200.0


def daf_statistics(table: pd.DataFrame, over: str, by: Sequence[str]) -> pd.DataFrame:
    """DAF statistics over the values of column ``over``, per combination of ``by`` and wheel.

    Parameters
    ----------
    table : DataFrame
        One row per case and wheel, with the columns ``daf`` [1], ``wheel``, ``over`` and
        every column of ``by`` (e.g. the study table ``daf.parquet``).
    over : str
        The column the statistics run over (the seed, e.g. ``"irregularity.random.seed"``).
    by : list of str
        The other axes (e.g. ``["speed_kmh", "irregularity.random.spectrum"]``); ``wheel`` is
        added if absent.

    Returns
    -------
    DataFrame
        One row per combination of ``by`` and ``wheel`` (sorted by them), with ``n`` (the
        number of distinct values of ``over``), ``daf_mean``, ``daf_std`` (sample standard
        deviation, ``ddof = 1``; NaN for n = 1), ``daf_q95`` and ``daf_q99_7`` (quantiles by
        :data:`QUANTILE_METHOD`, see the module), ``daf_min`` and ``daf_max``, all [1].

    Raises
    ------
    ValueError
        A column is missing, ``over`` is also in ``by``, or a combination has the same value
        of ``over`` twice (the statistics would count a track twice).
    """
    keys = [*by] + ([] if "wheel" in by else ["wheel"])
    if over in keys:
        raise ValueError(f"daf_statistics: column {over!r} is both 'over' and in 'by'")
    missing = [c for c in (*keys, over, "daf") if c not in table.columns]
    if missing:
        raise ValueError(
            f"daf_statistics: the table lacks the column(s) {missing}; it has {list(table.columns)}"
        )
    dup = table.duplicated([*keys, over])
    if dup.any():
        row = table[dup].iloc[0]
        raise ValueError(
            f"daf_statistics: {over} = {row[over]!r} appears twice for "
            + ", ".join(f"{k} = {row[k]!r}" for k in keys)
        )
    rows = []
    for values, group in table.groupby(keys, sort=True, dropna=False):
        daf = group["daf"].to_numpy(dtype=float)
        values = values if isinstance(values, tuple) else (values,)
        row = dict(zip(keys, values, strict=True))
        row["n"] = int(daf.size)
        row["daf_mean"] = float(np.mean(daf))
        row["daf_std"] = float(np.std(daf, ddof=1)) if daf.size > 1 else float("nan")
        for name, p in QUANTILES.items():
            row[f"daf_{name}"] = float(np.quantile(daf, p, method=QUANTILE_METHOD))
        row["daf_min"] = float(daf.min())
        row["daf_max"] = float(daf.max())
        rows.append(row)
    columns = [*keys, "n", "daf_mean", "daf_std", "daf_q95", "daf_q99_7", "daf_min", "daf_max"]
    return pd.DataFrame(rows, columns=columns)


def eisenmann_factor(
    speed_kmh: float | np.ndarray,
    track_quality: str | float,
    t: float = EISENMANN_T_99_7,
    cap: bool = True,
) -> float | np.ndarray:
    """Eisenmann's dynamic factor ``1 + t phi s(V)`` [1], ``s = 1 + (V - 60)/140``.

    Parameters
    ----------
    speed_kmh : float or array
        Train speed V [km/h], >= 0.
    track_quality : str or float
        ``"very_good"``, ``"good"``, ``"poor"`` (phi = 0.1, 0.2, 0.3), or phi itself.
    t : float
        Multiple of the standard deviation: 3 for 99.7 % (the default), 2 for 95.5 %, 1 for
        68.3 % (normally distributed wheel forces).
    cap : bool
        Cap the speed term at V = 200 km/h (default; the formula is stated for V <= 200
        km/h); False extrapolates the line above 200 km/h.

    Returns
    -------
    float or ndarray
        The factor (a float for a scalar speed). The speed term is 1 for V < 60 km/h.

    Raises
    ------
    ValueError
        An unknown track quality, or a negative or non-finite speed.
    """
    if isinstance(track_quality, str):
        if track_quality not in TRACK_QUALITY:
            raise ValueError(
                f"track_quality = {track_quality!r}: must be one of "
                + ", ".join(repr(k) for k in TRACK_QUALITY)
                + " or a number phi"
            )
        phi = TRACK_QUALITY[track_quality]
    else:
        phi = float(track_quality)
        if not (np.isfinite(phi) and phi >= 0):
            raise ValueError(f"track_quality = {track_quality!r}: phi must be finite and >= 0")
    v = np.asarray(speed_kmh, dtype=float)
    if not np.all(np.isfinite(v)) or np.any(v < 0):
        raise ValueError(f"speed_kmh = {speed_kmh!r}: must be finite and >= 0 [km/h]")
    v_eff = np.maximum(v, EISENMANN_V_MIN_KMH)
    if cap:
        v_eff = np.minimum(v_eff, EISENMANN_V_MAX_KMH)
    factor = 1.0 + t * phi * (1.0 + (v_eff - EISENMANN_V_MIN_KMH) / 140.0)
    return float(factor) if np.ndim(factor) == 0 else factor
