"""Figures 3-6 of the paper from case files and the study table.

- Figure 3 (:func:`rail_displacement_figure`): rail displacement at the contact point of
  wheel 1 vs time, and its amplitude spectrum (one case, the base case V = 200 km/h,
  λ = 1 m, a = 0.5 mm).
- Figure 4 (:func:`contact_force_figure`): contact force of wheel 1 vs time, and the deformed
  rail at t = 0.55 s (same case).
- Figure 5 (:func:`daf_by_wavelength_figure`): DAF vs speed for each wavelength λ at
  a = 0.5 mm, front (wheel 1) and rear (wheel 4) panels.
- Figure 6 (:func:`daf_by_amplitude_figure`): DAF vs speed for each amplitude a at λ = 1 m,
  front and rear panels.

``figure3`` ... ``figure6`` are the same functions under the paper's numbers.

Every function returns a :class:`matplotlib.figure.Figure` (no pyplot state, no display
needed); :func:`hsrdyna.plot.save.save_figure` writes PNG and PDF without timestamps in
their metadata.
Plots show displacements in mm and forces in kN; the data stay SI.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hsrdyna.plot.save import save_figure
from hsrdyna.study.analysis import nearest, values_at
from hsrdyna.study.cases import open_case
from hsrdyna.study.layout import FIGURE_FORMATS, FIGURE_NAMES
from hsrdyna.study.table import read_daf_table
from hsrdyna.units import kmh_to_m_per_s

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr
    from matplotlib.figure import Figure

    from hsrdyna.config.loader import Config

__all__ = [
    "FIGURE_NAMES",
    "FIGURE_SOURCES",
    "amplitude_spectrum",
    "contact_force_figure",
    "daf_by_amplitude_figure",
    "daf_by_wavelength_figure",
    "figure3",
    "figure4",
    "figure5",
    "figure6",
    "figure_options",
    "draw_figure",
    "rail_displacement_figure",
    "save_figure",
    "study_figures",
]

#: What each figure is drawn from: ``"case"`` (the base case file) or ``"table"`` (the study
#: table).
FIGURE_SOURCES: dict[int, str] = {3: "case", 4: "case", 5: "table", 6: "table"}

_WHEEL_PANELS: tuple[tuple[int, str], ...] = ((1, "front wheel (1)"), (4, "rear wheel (4)"))


def _case_title(ds: xr.Dataset) -> str:
    return (
        f"V = {float(ds.attrs['speed_kmh']):g} km/h, λ = {float(ds.attrs['wavelength_m']):g} m, "
        f"a = {float(ds.attrs['amplitude_mm']):g} mm"
    )


def amplitude_spectrum(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum of a uniformly sampled signal.

    The mean is removed first (the static deflection would otherwise dominate). A sinusoid of
    amplitude ``A`` that fills the record shows a peak of height ``A``.

    Parameters
    ----------
    t : array
        Sample times [s], uniformly spaced.
    y : array
        Signal (any unit; the spectrum has the same unit).

    Returns
    -------
    frequency : array
        [Hz].
    amplitude : array
        Same unit as ``y``.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.size < 2 or t.shape != y.shape:
        raise ValueError("need at least two samples and matching t, y")
    dt = np.diff(t)
    if np.ptp(dt) > 1e-6 * dt.mean():
        raise ValueError("the spectrum needs uniformly spaced samples")
    amp = np.abs(np.fft.rfft(y - y.mean())) * 2.0 / y.size
    amp[0] /= 2.0
    return np.fft.rfftfreq(y.size, dt.mean()), amp


def rail_displacement_figure(ds: xr.Dataset, max_frequency_hz: float | None = None) -> Figure:
    """Figure 3: rail displacement at wheel 1 vs time and its amplitude spectrum.

    Parameters
    ----------
    ds : xarray.Dataset
        One case (layout of :func:`hsrdyna.simulate`).
    max_frequency_hz : float, optional
        Upper end of the spectrum axis [Hz]; default four times the excitation frequency V/λ
        (at least 200 Hz).
    """
    t = np.asarray(ds["time"].values, dtype=float)
    r = np.asarray(values_at(ds["rail_displacement_at_wheel"], "wheel", 1), dtype=float)
    freq, amp = amplitude_spectrum(t, r)
    f_exc = kmh_to_m_per_s(float(ds.attrs["speed_kmh"])) / float(ds.attrs["wavelength_m"])
    fmax = max_frequency_hz or max(200.0, 4.0 * f_exc)

    fig = _figure(figsize=(7.0, 6.0), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1)
    ax1.plot(t, r * 1e3, lw=0.8, color="C0", label="wheel 1 contact point")
    ax1.set_xlabel("time t [s]")
    ax1.set_ylabel("rail displacement [mm]")
    fig.suptitle(_case_title(ds))
    ax1.set_title("(a) rail displacement at the contact point of wheel 1")
    ax1.legend(loc="lower right")
    ax1.grid(alpha=0.3)
    keep = freq <= fmax
    ax2.plot(freq[keep], amp[keep] * 1e3, lw=0.8, color="C0")
    ax2.axvline(f_exc, color="C3", ls="--", lw=0.8, label=f"V/λ = {f_exc:.1f} Hz")
    ax2.set_xlabel("frequency [Hz]")
    ax2.set_ylabel("amplitude [mm]")
    ax2.set_title("(b) amplitude spectrum (mean removed)")
    ax2.legend(loc="upper right")
    ax2.grid(alpha=0.3)
    return fig


def contact_force_figure(ds: xr.Dataset, snapshot_time: float = 0.55) -> Figure:
    """Figure 4: contact force of wheel 1 vs time and the deformed rail at ``snapshot_time``.

    Panel (b) draws the rail where the computational window covers it at that instant. The
    snapshot grid spans ``window_length`` centred on the car, but the window moves in steps
    of ``solver.reinjection_interval`` and so lags the car by up to that distance: the
    snapshot points ahead of the window's front hold NaN in the case file (the rail there is
    not computed: it enters the window at rest). The panel leaves them out, its x limits are
    the covered part, and its title states that range.

    Parameters
    ----------
    ds : xarray.Dataset
        One case.
    snapshot_time : float
        Time of the rail snapshot [s]; the nearest stored snapshot is drawn and its time
        stated in the panel title.
    """
    t = np.asarray(ds["time"].values, dtype=float)
    f1 = np.asarray(values_at(ds["contact_force"], "wheel", 1), dtype=float)
    p0 = float(values_at(ds["static_wheel_load"], "wheel", 1))

    fig = _figure(figsize=(7.0, 6.0), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1)
    ax1.plot(t, f1 * 1e-3, lw=0.8, color="C0", label="f_w1(t)")
    ax1.axhline(p0 * 1e-3, color="k", ls="--", lw=0.8, label=f"static load P0 = {p0 * 1e-3:.1f} kN")
    ax1.set_xlabel("time t [s]")
    ax1.set_ylabel("contact force [kN]")
    fig.suptitle(_case_title(ds))
    ax1.set_title("(a) contact force of wheel 1")
    ax1.legend(loc="upper right")
    ax1.grid(alpha=0.3)

    # ds["rail_deflection_snapshot"].sel(snapshot_time=..., method="nearest"), in numpy
    ts, x, w = (
        values_at(ds[name], "snapshot_time", snapshot_time, nearest=True)
        for name in ("snapshot_time", "snapshot_x", "rail_deflection_snapshot")
    )
    ts = float(ts)
    x, w = _window_part(x, w)
    ax2.plot(x, w * 1e3, lw=1.0, color="C0", label="rail deflection")
    ax2.set_xlim(x[0], x[-1])
    offsets = np.asarray(ds["wheel_offset"].values, dtype=float)
    x_wheels = kmh_to_m_per_s(float(ds.attrs["speed_kmh"])) * ts + offsets
    for i, xw in enumerate(x_wheels, start=1):
        ax2.axvline(xw, color="C1", ls=":", lw=0.8, label="wheel positions" if i == 1 else None)
    ax2.set_xlabel("track position x [m]")
    ax2.set_ylabel("rail deflection [mm]")
    ax2.set_title(
        f"(b) deformed rail at t = {ts:g} s, where the computational window covers it "
        f"\n(x = {x[0]:.2f} to {x[-1]:.2f} m; the window lags the car by up to "
        "one re-injection interval)",
        fontsize="medium",
    )
    ax2.legend(loc="lower right")
    ax2.grid(alpha=0.3)
    return fig


def _window_part(x: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The part of a rail snapshot the computational window covered: the finite points.

    Parameters
    ----------
    x : array
        Track positions of the snapshot points [m], increasing.
    w : array
        Rail deflection at those points [m]; NaN where the window did not reach.

    Returns
    -------
    x, w : arrays
        The points from the first to the last finite value (a gap inside would be an error).

    Raises
    ------
    ValueError
        If no point is finite, or NaN lies between finite points.
    """
    x = np.asarray(x, dtype=float)
    w = np.asarray(w, dtype=float)
    finite = np.flatnonzero(np.isfinite(w))
    if finite.size == 0:
        raise ValueError("the rail snapshot holds no finite value")
    first, last = finite[0], finite[-1]
    if finite.size != last - first + 1:
        raise ValueError("the rail snapshot has a gap inside the computational window")
    return x[first : last + 1], w[first : last + 1]


def _daf_vs_speed(
    df: pd.DataFrame, fixed: str, fixed_value: float, series: str, label: Any, title: str
) -> Figure:
    value = nearest(df[fixed], fixed_value)
    sub = df[df[fixed] == value]
    fig = _figure(figsize=(10.0, 4.2), layout="constrained")
    axes = fig.subplots(1, 2, sharey=True)
    for ax, (wheel, name) in zip(axes, _WHEEL_PANELS, strict=True):
        w = sub[sub["wheel"] == wheel]
        for k, (s, grp) in enumerate(w.groupby(series, sort=True)):
            grp = grp.sort_values("speed_kmh")
            ax.plot(grp["speed_kmh"], grp["daf"], marker="o", ms=3, color=f"C{k}", label=label(s))
        ax.set_xlabel("speed V [km/h]")
        ax.set_title(f"{name}")
        ax.grid(alpha=0.3)
        ax.legend(title=title.format(value=value), loc="best")
    axes[0].set_ylabel("DAF = max f / P0 [-]")
    return fig


def daf_by_wavelength_figure(df: pd.DataFrame, amplitude_mm: float = 0.5) -> Figure:
    """Figure 5: DAF vs speed for each wavelength λ at amplitude ``amplitude_mm`` [mm].

    ``df`` is the study table (:func:`hsrdyna.study.daf_table`); the amplitude nearest to
    ``amplitude_mm`` in it is used and named in the legend title.
    """
    return _daf_vs_speed(
        df,
        "amplitude_mm",
        amplitude_mm,
        "wavelength_m",
        lambda s: f"λ = {s:g} m",
        "a = {value:g} mm",
    )


def daf_by_amplitude_figure(df: pd.DataFrame, wavelength_m: float = 1.0) -> Figure:
    """Figure 6: DAF vs speed for each amplitude a at wavelength ``wavelength_m`` [m]."""
    return _daf_vs_speed(
        df,
        "wavelength_m",
        wavelength_m,
        "amplitude_mm",
        lambda s: f"a = {s:g} mm",
        "λ = {value:g} m",
    )


def _figure(**kwargs: Any) -> Figure:
    """A new matplotlib Figure (matplotlib is imported here, not with the module: the
    workflow imports this module to build its DAG, and matplotlib costs 0.7 s to import)."""
    from matplotlib.figure import Figure

    return Figure(**kwargs)


_FIGURES: dict[int, Callable[..., Figure]] = {
    3: rail_displacement_figure,
    4: contact_force_figure,
    5: daf_by_wavelength_figure,
    6: daf_by_amplitude_figure,
}
#: the paper's numbers as names (the study's figure files are named so: fig3.png ...)
figure3, figure4, figure5, figure6 = (_FIGURES[n] for n in (3, 4, 5, 6))


def figure_options(number: int, cfg: Config) -> dict[str, float]:
    """The options of figure ``number`` for a study configured by ``cfg``.

    Figure 4 draws the stored rail snapshot nearest to t = 0.55 s (the paper's Fig. 4b),
    Figure 5 the amplitude nearest to 0.5 mm, Figure 6 the wavelength nearest to 1 m.
    """
    if number == 4:
        return {"snapshot_time": nearest(cfg.output.snapshot_times or [0.55], 0.55)}
    if number == 5:
        return {"amplitude_mm": nearest(cfg.study.amplitudes_mm, 0.5)}
    if number == 6:
        return {"wavelength_m": nearest(cfg.study.wavelengths_m, 1.0)}
    if number in _FIGURES:
        return {}
    raise ValueError(f"no figure {number}; the figures are {sorted(_FIGURES)}")


def draw_figure(
    number: int, source: str | Path, outputs: Sequence[str | Path], **options: float
) -> list[Path]:
    """The "figure" step: draw figure ``number`` from its source file and write ``outputs``.

    Parameters
    ----------
    number : int
        3, 4, 5 or 6.
    source : path
        The base case file (Figures 3, 4) or the study table (5, 6): :data:`FIGURE_SOURCES`.
    outputs : sequence of path
        Files to write (format from the suffix).
    **options
        Keyword arguments of the figure function (:func:`figure_options`).
    """
    if number not in _FIGURES:
        raise ValueError(f"no figure {number}; the figures are {sorted(_FIGURES)}")
    data = open_case(source) if FIGURE_SOURCES[number] == "case" else read_daf_table(source)
    return save_figure(_FIGURES[number](data, **options), outputs)


def study_figures(
    table: str | Path,
    base: str | Path,
    outdir: str | Path = "results/figures",
    cfg: Config | None = None,
) -> list[Path]:
    """Draw Figures 3-6 into ``outdir`` (file stems :data:`FIGURE_NAMES`, PNG and PDF).

    Parameters
    ----------
    table : path
        The study table (Parquet or CSV).
    base : path
        The case file of Figures 3 and 4 (the base case).
    outdir : path
        Output directory.
    cfg : Config, optional
        The study's configuration, for :func:`figure_options` (default: the figures' own
        defaults).
    """
    written = []
    for number, stem in FIGURE_NAMES.items():
        source = base if FIGURE_SOURCES[number] == "case" else table
        options = figure_options(number, cfg) if cfg is not None else {}
        outputs = [Path(outdir) / f"{stem}.{ext}" for ext in FIGURE_FORMATS]
        written += draw_figure(number, source, outputs, **options)
    return written
