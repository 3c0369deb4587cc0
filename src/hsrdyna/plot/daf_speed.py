"""Figures of studies with extra axes: the seed statistics against speed, the DAF against any axis.

- :func:`stats_figure`: DAF [1] against speed [km/h] of a study with a seed axis: per
  combination of the other axes (spectrum, level, class, ...) the mean over the seeds (line)
  and the band up to the 95 % and the 99.7 % quantiles (shaded), in two panels: wheel 1 and
  the worst wheel (per speed, the wheel with the largest statistic). Beside them, Eisenmann's
  dynamic factor ``1 + 3 phi (1 + (V - 60)/140)`` for phi = 0.1 / 0.2 / 0.3 (very good / good /
  poor track; stated for V <= 200 km/h, capped there: dotted above 200 km/h).
- :func:`speed_figure`: DAF against speed, one panel per wheel, for any other study (e.g.
  local defects and wheel flats: ``irregularity.kind: none``).
- :func:`axis_figure`: DAF against one extra axis (e.g. ``vehicle.wheelset_mass`` [kg]) for
  a few speeds, wheel 1 and the worst wheel.

Both return a :class:`matplotlib.figure.Figure`; :func:`hsrdyna.plot.save.save_figure` writes it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from hsrdyna.outputs.daf import EISENMANN_V_MAX_KMH, TRACK_QUALITY, eisenmann_factor
from hsrdyna.plot.save import save_figure
from hsrdyna.study.analysis import nearest
from hsrdyna.study.seeds import read_stats, stats_groups
from hsrdyna.study.table import axis_column, read_daf_table

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "stats_figure",
    "draw_stats_figure",
    "axis_figure",
    "draw_axis_figure",
    "speed_figure",
    "draw_speed_figure",
]

_QUALITY_NAMES = {"very_good": "very good", "good": "good", "poor": "poor"}


def _label(values: tuple, columns: Sequence[str]) -> str:
    return ", ".join(f"{c.split('.')[-1]} {v}" for c, v in zip(columns, values, strict=True))


def _eisenmann_lines(ax, speeds: np.ndarray) -> None:
    v = np.linspace(float(speeds.min()), float(speeds.max()), 200)
    for quality, phi in TRACK_QUALITY.items():
        e = eisenmann_factor(v, quality)
        inside = v <= EISENMANN_V_MAX_KMH
        label = f"Eisenmann φ = {phi:g} ({_QUALITY_NAMES[quality]}), t = 3"
        ax.plot(v[inside], e[inside], color="0.4", lw=1.0, ls="--", label=label)
        ax.plot(v[~inside], e[~inside], color="0.4", lw=1.0, ls=":")
        ax.annotate(
            f"φ = {phi:g}", (v[-1], e[-1]), fontsize=7, color="0.3", ha="right", va="bottom"
        )


def stats_figure(stats: pd.DataFrame) -> Figure:
    """DAF statistics over the seeds against speed, with Eisenmann's factor beside them.

    Parameters
    ----------
    stats : DataFrame
        The seed statistics (:func:`hsrdyna.study.seed_statistics`).
    """
    combos = [c for c in stats_groups(stats) if c != "speed_kmh"]
    fig = Figure(figsize=(11, 4.8), layout="constrained")
    axes = fig.subplots(1, 2, sharey=True)
    worst = stats.groupby([*combos, "speed_kmh"], sort=True, dropna=False).agg(
        daf_mean=("daf_mean", "max"), daf_q95=("daf_q95", "max"), daf_q99_7=("daf_q99_7", "max")
    )
    panels = (
        (
            stats[stats["wheel"] == stats["wheel"].min()].set_index([*combos, "speed_kmh"]),
            f"wheel {int(stats['wheel'].min())} (front)",
        ),
        (worst, "worst wheel"),
    )
    n = int(stats["n"].min())
    for ax, (data, title) in zip(axes, panels, strict=True):
        data = data.reset_index()
        groups = data.groupby(combos, sort=True, dropna=False) if combos else [((), data)]
        for k, (values, group) in enumerate(groups):
            values = values if isinstance(values, tuple) else (values,)
            color = f"C{k % 10}"
            v = group["speed_kmh"].to_numpy(float)
            ax.plot(
                v,
                group["daf_mean"],
                color=color,
                lw=1.6,
                marker="o",
                ms=3,
                label=(_label(values, combos) + ": mean") if combos else "mean",
            )
            ax.fill_between(v, group["daf_mean"], group["daf_q95"], color=color, alpha=0.30, lw=0)
            ax.fill_between(v, group["daf_q95"], group["daf_q99_7"], color=color, alpha=0.12, lw=0)
            ax.plot(v, group["daf_q99_7"], color=color, lw=0.8, ls="-.")
        _eisenmann_lines(ax, stats["speed_kmh"].to_numpy(float))
        ax.set_title(title)
        ax.set_xlabel("speed V [km/h]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("DAF = max f / P0 [1]")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right center", fontsize=7)
    fig.suptitle(
        f"DAF over {n} random tracks: mean (line), to the 95 % quantile (dark band), to the "
        "99.7 % quantile (light band, dash-dot)\nEisenmann dashed for V ≤ 200 km/h "
        "(its stated range), dotted above (capped at 200 km/h)",
        fontsize=9,
    )
    return fig


def draw_stats_figure(stats: str | Path, outputs: Sequence[str | Path]) -> list[Path]:
    """The "seed figure" step: draw :func:`stats_figure` from ``daf_stats.parquet``."""
    return save_figure(stats_figure(read_stats(stats)), outputs)


def axis_figure(table: pd.DataFrame, key: str, speeds_kmh: Sequence[float] | None = None) -> Figure:
    """DAF [1] against the extra axis ``key`` for a few speeds: wheel 1 and the worst wheel.

    Parameters
    ----------
    table : DataFrame
        The study table (:func:`hsrdyna.study.daf_table`) of a study with axis ``key``.
    key : str
        The dotted config key of the axis (its column: :func:`hsrdyna.study.axis_column`).
    speeds_kmh : sequence of float, optional
        Speeds to draw (the study's nearest); default: up to five spread over the study's.
    """
    column, unit = axis_column(key)
    if column not in table.columns:
        raise ValueError(f"the study table has no column {column!r} (axis {key})")
    speeds = np.array(sorted(table["speed_kmh"].unique()))
    if speeds_kmh is None:
        pick = speeds[
            np.unique(np.round(np.linspace(0, len(speeds) - 1, min(5, len(speeds))))).astype(int)
        ]
    else:
        pick = sorted({nearest(speeds, v) for v in speeds_kmh})
    others = [c for c in table.attrs.get("axes", {}) if c != column]
    fig = Figure(figsize=(10, 4.2), layout="constrained")
    axes = fig.subplots(1, 2, sharey=True)
    front = int(table["wheel"].min())
    for ax, title in zip(axes, (f"wheel {front} (front)", "worst wheel"), strict=True):
        for k, v in enumerate(pick):
            sub = table[table["speed_kmh"] == v]
            if title.startswith("wheel"):
                sub = sub[sub["wheel"] == front]
            grouped = sub.groupby([column, *others], sort=True)["daf"].max().reset_index()
            for j, (_, g) in enumerate(grouped.groupby(others) if others else [((), grouped)]):
                ax.plot(
                    g[column],
                    g["daf"],
                    marker="o",
                    ms=3,
                    color=f"C{k % 10}",
                    ls=("-", "--", ":", "-.")[j % 4],
                    label=f"{v:g} km/h" if j == 0 else None,
                )
        ax.set_title(title)
        ax.set_xlabel(f"{key} [{unit or '1'}]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("DAF = max f / P0 [1]")
    axes[0].legend(fontsize=8, title="speed")
    if "wavelength_m" in table.columns:
        lam = ", ".join(f"{x:g}" for x in sorted(table["wavelength_m"].unique()))
        amp = ", ".join(f"{x:g}" for x in sorted(table["amplitude_mm"].unique()))
        fig.suptitle(f"DAF against {key}; λ = {lam} m, a = {amp} mm (max over them)", fontsize=9)
    else:
        fig.suptitle(f"DAF against {key} (max over the other axes)", fontsize=9)
    return fig


def draw_axis_figure(
    table: str | Path,
    key: str,
    outputs: Sequence[str | Path],
    speeds_kmh: Sequence[float] | None = None,
) -> list[Path]:
    """The "axis figure" step: draw :func:`axis_figure` from the study table."""
    return save_figure(axis_figure(read_daf_table(table), key, speeds_kmh), outputs)


def speed_figure(table: pd.DataFrame, wheels: Sequence[int] | None = None) -> Figure:
    """DAF [1] against speed [km/h], one panel per wheel, one line per combination of the
    extra axes (and of wavelength and amplitude, if the study has them).

    The figure of a study that is neither the paper's (Figures 5 and 6) nor a seed study
    (:func:`stats_figure`), e.g. a track with local defects and wheel flats.

    Parameters
    ----------
    table : DataFrame
        The study table (:func:`hsrdyna.study.daf_table`).
    wheels : sequence of int, optional
        The wheels to draw (default: all, at most 8).
    """
    wheels = sorted(table["wheel"].unique())[:8] if wheels is None else list(wheels)
    combos = [c for c in table.columns[: list(table.columns).index("wheel")] if c != "speed_kmh"]
    ncol = min(len(wheels), 2)
    nrow = -(-len(wheels) // ncol)
    fig = Figure(figsize=(5.0 * ncol, 3.4 * nrow), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nrow, ncol, sharex=True, sharey=True, squeeze=False)).ravel()
    for ax, wheel in zip(axes, wheels, strict=False):
        sub = table[table["wheel"] == wheel]
        groups = sub.groupby(combos, sort=True) if combos else [((), sub)]
        for k, (values, g) in enumerate(groups):
            values = values if isinstance(values, tuple) else (values,)
            ax.plot(
                g["speed_kmh"],
                g["daf"],
                marker="o",
                ms=3,
                color=f"C{k % 10}",
                label=_label(values, combos) or None,
            )
        ax.set_title(f"wheel {int(wheel)}")
        ax.grid(True, alpha=0.3)
        ax.set_xlabel("speed V [km/h]")
    for ax in axes[len(wheels) :]:
        ax.set_visible(False)
    axes[0].set_ylabel("DAF = max f / P0 [1]")
    if combos:
        axes[0].legend(fontsize=7)
    return fig


def draw_speed_figure(table: str | Path, outputs: Sequence[str | Path]) -> list[Path]:
    """The "speed figure" step: draw :func:`speed_figure` from the study table."""
    return save_figure(speed_figure(read_daf_table(table)), outputs)
