"""The Markdown summary of a study: the headline numbers (``results/summary.md``)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hsrdyna.fileio import atomic_write
from hsrdyna.markdown import markdown_table
from hsrdyna.study.analysis import (
    nearest,
    resonant_speeds,
    rough_zone_step_mm,
    wheel_track_frequency,
)
from hsrdyna.study.cases import open_case
from hsrdyna.study.table import read_daf_table
from hsrdyna.units import kmh_to_m_per_s, m_per_s_to_kmh

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

    from hsrdyna.config import Config

__all__ = ["summary_markdown", "write_summary"]


def _pct(new: float, old: float) -> str:
    return f"{100.0 * (new / old - 1.0):+.1f} %" if old else "n/a"


def summary_markdown(
    df: pd.DataFrame, base_ds: xr.Dataset | None = None, frequency_hz: float | None = None
) -> str:
    """The headline numbers of a study as Markdown (``results/summary.md``).

    Parameters
    ----------
    df : pandas.DataFrame
        The study table.
    base_ds : xarray.Dataset, optional
        The base case file; the wheel-on-track resonance is estimated from it
        (:func:`wheel_track_frequency`) unless ``frequency_hz`` is given.
    frequency_hz : float, optional
        Wheel-on-track resonance to use for ``f·λ`` [Hz].
    """
    speeds = sorted(df["speed_kmh"].unique())
    lams = sorted(df["wavelength_m"].unique())
    amps = sorted(df["amplitude_mm"].unique())
    n_cases = len(df[["speed_kmh", "wavelength_m", "amplitude_mm"]].drop_duplicates())
    lines = [
        "# hsrdyna study summary",
        "",
        f"Grid: {len(speeds)} speeds ({speeds[0]:g} to {speeds[-1]:g} km/h) x "
        f"{len(lams)} wavelengths ({', '.join(f'{v:g}' for v in lams)} m) x "
        f"{len(amps)} amplitudes ({', '.join(f'{v:g}' for v in amps)} mm) = {n_cases} cases.",
        "DAF = max_t f(t) / P0 over the whole run; wheel 1 = front, wheel 4 = rear.",
        "",
        "## Effect of the amplitude at 200 km/h, λ = 1 m",
        "",
    ]
    v0 = nearest(speeds, 200.0)
    lam0 = nearest(lams, 1.0)
    a_lo, a_hi = nearest(amps, 0.5), nearest(amps, 1.0)
    note = []
    if (v0, lam0, a_lo, a_hi) != (200.0, 1.0, 0.5, 1.0):
        note = [
            f"(not all of 200 km/h, λ = 1 m, a = 0.5 and 1.0 mm are in this grid: nearest "
            f"V = {v0:g} km/h, λ = {lam0:g} m, a = {a_lo:g} and {a_hi:g} mm)",
            "",
        ]
    lines += note
    sel = df[(df["speed_kmh"] == v0) & (df["wavelength_m"] == lam0)]
    rows = []
    for wheel in sorted(sel["wheel"].unique()):
        w = sel[sel["wheel"] == wheel]
        d_lo = float(w.loc[w["amplitude_mm"] == a_lo, "daf"].iloc[0])
        d_hi = float(w.loc[w["amplitude_mm"] == a_hi, "daf"].iloc[0])
        rows.append([wheel, f"{d_lo:.3f}", f"{d_hi:.3f}", _pct(d_hi, d_lo)])
    header = ["wheel", f"DAF, a = {a_lo:g} mm", f"DAF, a = {a_hi:g} mm", "relative increase"]
    lines += markdown_table(header, rows).split("\n")
    lines += ["", "The paper reports +43 % for the front wheel (a = 0.5 mm -> 1.0 mm).", ""]

    source = "stated"
    if frequency_hz is None and base_ds is not None:
        frequency_hz = wheel_track_frequency(base_ds)
        if frequency_hz is not None:
            source = (
                f"estimated from the free vibration of wheel 1 after the rough zone, case "
                f"V = {float(base_ds.attrs['speed_kmh']):g} km/h, "
                f"λ = {float(base_ds.attrs['wavelength_m']):g} m, "
                f"a = {float(base_ds.attrs['amplitude_mm']):g} mm"
            )
    if frequency_hz is None:
        frequency_hz = 55.0
        source = "stated default, about 55 Hz: no estimate from the data"
    res = resonant_speeds(df, amplitude_mm=0.5, wheel=1)
    a_res = float(res["amplitude_mm"].iloc[0]) if len(res) else 0.5
    lines += [
        f"## Resonant speeds (front wheel, a = {a_res:g} mm)",
        "",
        f"Wheel-on-track resonance f = {frequency_hz:.1f} Hz ({source}).",
        "",
    ]
    rows = [
        [
            f"{row.wavelength_m:g}",
            f"{row.resonant_speed_kmh:g}" + (" (range edge)" if row.at_range_edge else ""),
            f"{row.max_daf:.3f}",
            f"{m_per_s_to_kmh(frequency_hz * row.wavelength_m):.0f}",
            f"{kmh_to_m_per_s(row.resonant_speed_kmh) / row.wavelength_m:.1f}",
        ]
        for row in res.itertuples()
    ]
    header = ["λ [m]", "speed of max DAF [km/h]", "max DAF", "f·λ [km/h]"]
    lines += markdown_table([*header, "V/λ at max DAF [Hz]"], rows).split("\n")
    spacing = np.diff(speeds)
    if spacing.size:
        lines += ["", f"Speeds are grid points (spacing {spacing.min():g} km/h), not interpolated."]
    if base_ds is not None:
        lines += _step_note(base_ds, lams, a_res)
    return "\n".join(lines) + "\n"


def _step_note(base_ds: xr.Dataset, lams: Sequence[float], amplitude_mm: float) -> list[str]:
    from hsrdyna.config.yamlio import read_yaml

    irregularity = read_yaml(base_ds.attrs["config"])["irregularity"]
    if irregularity.get("end_at_zero_crossing", False):
        return []  # each case's zone ends at a zero of the sine: no step
    rough_length = float(irregularity["rough_length"])
    steps = [
        (lam, rough_zone_step_mm(rough_length, lam, amplitude_mm))
        for lam in lams
        if rough_zone_step_mm(rough_length, lam, amplitude_mm) > 1e-6 * max(amplitude_mm, 1e-12)
    ]
    if not steps:
        return []
    listed = ", ".join(f"λ = {lam:g} m: {h:.3f} mm" for lam, h in steps)
    return [
        "",
        f"Note: the rough zone (L_r = {rough_length:g} m) is not a whole number of wavelengths "
        f"for every λ, so the irregularity ends with a step (a = {amplitude_mm:g} mm; "
        f"{listed}). The impact on that step can dominate the DAF of those wavelengths.",
    ]


def write_summary(
    table: str | Path,
    base: str | Path,
    output: str | Path,
    cfg: Config | None = None,
    critical: str | Path | None = None,
) -> str:
    """The "summary" step: write the summary of the study table ``table`` and the base case
    file ``base`` to ``output`` (atomically); returns the text. With the study's ``cfg``, the
    critical speed of each of its soils is added beside its highest speed
    (:mod:`hsrdyna.study.critical`); ``critical``: those rows as
    :func:`~hsrdyna.study.critical.write_critical_speeds` wrote them, instead of computing
    them (the workflow computes them in a job of their own, beside the solver jobs)."""
    text = summary_markdown(read_daf_table(table), open_case(base))
    if cfg is not None or critical is not None:
        from hsrdyna.study.critical import (
            critical_speed_lines,
            critical_speed_rows,
            read_critical_speeds,
        )

        rows = read_critical_speeds(critical) if critical is not None else critical_speed_rows(cfg)
        text += "\n" + "\n".join(critical_speed_lines(rows)) + "\n"
    atomic_write(output, lambda tmp: tmp.write_text(text, encoding="utf-8"))
    return text
