"""The DAF statistics over random tracks of a study with a seed axis, and their summary.

A study whose ``study.axes`` holds ``irregularity.random.seed`` repeats every other
combination of axis values over independent random tracks (one per seed). This module
tabulates, per combination of the other axes (the speed and any extra axis: spectrum, level,
class, ...) and per wheel, the number of tracks ``n``, the mean and standard deviation of the
DAF and its 95 % and 99.7 % quantiles over the seeds (:func:`hsrdyna.outputs.daf.daf_statistics`),
written as ``results/NAME/daf_stats.parquet`` and ``.csv`` (:func:`make_stats`), and sets the
simulated 99.7 % quantile beside Eisenmann's dynamic factor in ``results/NAME/summary.md``
(:func:`write_stats_summary`).

Eisenmann's factor is ``1 + t phi (1 + (V - 60)/140)`` with ``t = 3`` (99.7 %), ``phi`` = 0.1 /
0.2 / 0.3 for very good / good / poor track, V in km/h; it is stated for V <= 200 km/h and
capped there (:func:`hsrdyna.outputs.daf.eisenmann_factor`). The spectra map to a quality by
their standard deviation over 1-50 m (:func:`eisenmann_quality`): German low interference
(1.6 mm) very good, German high (2.6 mm) and FRA class 6 (about 2.3 mm) good, FRA classes 1-5
(5.7 mm and more) poor - and rougher than any track the formula was fitted to.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hsrdyna.fileio import atomic_write
from hsrdyna.markdown import markdown_table
from hsrdyna.outputs.daf import EISENMANN_V_MAX_KMH, TRACK_QUALITY, daf_statistics, eisenmann_factor
from hsrdyna.study.cases import SEED_AXIS
from hsrdyna.study.table import axis_column, read_daf_table, write_frame

if TYPE_CHECKING:
    import pandas as pd

    from hsrdyna.config.loader import Config

__all__ = [
    "STATS_UNITS",
    "paper_study_reason",
    "axis_figure_keys",
    "seed_column",
    "stats_groups",
    "seed_statistics",
    "write_stats",
    "read_stats",
    "make_stats",
    "eisenmann_quality",
    "stats_summary_markdown",
    "write_stats_summary",
]

#: Units of the statistics columns (besides the axis columns of the study table).
STATS_UNITS: dict[str, str] = {
    "n": "1",
    "daf_mean": "1",
    "daf_std": "1",
    "daf_q95": "1",
    "daf_q99_7": "1",
    "daf_min": "1",
    "daf_max": "1",
}

_STATS_DESCRIPTIONS: dict[str, str] = {
    "n": "number of random tracks (seeds)",
    "daf_mean": "mean DAF over the seeds",
    "daf_std": "sample standard deviation of the DAF over the seeds (ddof = 1)",
    "daf_q95": "95 % quantile of the DAF over the seeds (numpy linear method)",
    "daf_q99_7": "99.7 % quantile of the DAF over the seeds (numpy linear method)",
    "daf_min": "smallest DAF over the seeds",
    "daf_max": "largest DAF over the seeds",
}


def paper_study_reason(cfg: Config) -> str:
    """Why Figures 3-6 and the paper's summary do not apply to a study ("" if they do).

    They are drawn for the paper's study only: a sinusoid (``irregularity.kind:
    sinusoidal``) over speed x wavelength x amplitude, without ``study.axes``.
    """
    why = []
    if cfg.study.axes:
        why.append(f"study.axes is set ({', '.join(sorted(cfg.study.axes))})")
    if cfg.irregularity.kind != "sinusoidal":
        why.append(f"irregularity.kind is {cfg.irregularity.kind} (no wavelength, no amplitude)")
    if not why:
        return ""
    extra = (
        "; the seed statistics, their figure and the summary beside Eisenmann's factor are made"
        if SEED_AXIS in cfg.study.axes
        else "; the table has one column per axis, and summary.md gives the largest DAF of "
        "each combination of the axes"
    )
    return (
        "hsrdyna: "
        + " and ".join(why)
        + ": Figures 3-6 and the summary of headline numbers (drawn for the paper's speed x "
        "wavelength x amplitude study of a sinusoid) are skipped" + extra
    )


def axis_figure_keys(cfg: Config) -> list[str]:
    """The extra axes that get a figure of the DAF against them: every axis of numbers
    (not the seed, whose values name tracks, not a quantity) with at least two values."""
    from hsrdyna.study.cases import study_axes

    keys = []
    for key, values in study_axes(cfg).items():
        numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
        if key != SEED_AXIS and numeric and len(values) > 1:
            keys.append(key)
    return keys


def seed_column() -> str:
    """The study-table column of the seed axis."""
    return axis_column(SEED_AXIS)[0]


def stats_groups(table: pd.DataFrame) -> list[str]:
    """The columns the statistics are grouped by: every axis column but the seed, the speed,
    and the wavelength and amplitude if the table has them (``wheel`` is added by
    :func:`hsrdyna.outputs.daf.daf_statistics`)."""
    seed = seed_column()
    axes = [c for c in table.attrs.get("axes", {}) if c != seed]
    if not table.attrs.get("axes"):
        # a table read from CSV has no axis metadata: the columns before speed_kmh
        axes = [c for c in table.columns[: list(table.columns).index("speed_kmh")] if c != seed]
    paper = [c for c in ("speed_kmh", "wavelength_m", "amplitude_mm") if c in table.columns]
    return [*axes, *paper]


def seed_statistics(table: pd.DataFrame) -> pd.DataFrame:
    """DAF statistics over the seeds, per combination of the other axes and per wheel.

    Parameters
    ----------
    table : DataFrame
        The study table (:func:`hsrdyna.study.daf_table`) of a study with a seed axis.

    Returns
    -------
    DataFrame
        The grouping columns (:func:`stats_groups`), ``wheel``, then ``n``, ``daf_mean``,
        ``daf_std``, ``daf_q95``, ``daf_q99_7``, ``daf_min``, ``daf_max`` (all [1]).

    Raises
    ------
    ValueError
        If the table has no seed column, or a track appears twice.
    """
    seed = seed_column()
    if seed not in table.columns:
        raise ValueError(
            f"the study table has no column {seed!r}: the study has no seed axis "
            f"(study.axes.{SEED_AXIS})"
        )
    by = stats_groups(table)
    out = daf_statistics(table, over=seed, by=by)
    units = dict(table.attrs.get("units", {}))
    out.attrs["units"] = {
        **{c: units.get(c, "1") for c in [*by, "wheel"]},
        **STATS_UNITS,
    }
    out.attrs["axes"] = {c: k for c, k in table.attrs.get("axes", {}).items() if c != seed}
    return out


def _metadata(stats: pd.DataFrame, cfg: Config | None) -> dict[bytes, bytes]:
    import hsrdyna
    from hsrdyna.outputs.caseconfig import case_config_yaml

    meta = {
        b"hsrdyna": b"DAF statistics over random tracks (seeds), one row per combination "
        b"of the other axes and wheel",
        b"hsrdyna_version": hsrdyna.__version__.encode(),
        b"over": SEED_AXIS.encode(),
        b"quantile_method": b"numpy.quantile method='linear' (Hyndman & Fan 7)",
    }
    if cfg is not None:
        meta[b"config"] = case_config_yaml(cfg).encode()
        meta[b"study"] = json.dumps(cfg.to_dict()["study"], sort_keys=True).encode()
    return meta


def write_stats(
    stats: pd.DataFrame,
    parquet: str | Path | None = None,
    csv: str | Path | None = None,
    cfg: Config | None = None,
) -> None:
    """Write the statistics as Parquet (units as field metadata; as file metadata the
    hsrdyna version, the physics config ``config`` and the ``study`` section as JSON) and/or
    CSV, each atomically."""
    units = stats.attrs.get("units", {})
    axes = stats.attrs.get("axes", {})
    write_frame(
        stats,
        parquet,
        csv,
        field_metadata=lambda name: {
            "units": units.get(name, ""),
            "long_name": _STATS_DESCRIPTIONS.get(name) or axes.get(name, name),
        },
        metadata=lambda: _metadata(stats, cfg),
    )


def read_stats(path: str | Path) -> pd.DataFrame:
    """Read the statistics written by :func:`write_stats` (Parquet), units in
    ``df.attrs["units"]``."""
    import pandas as pd
    import pyarrow.parquet as pq

    df = pd.read_parquet(path)
    schema = pq.read_schema(path)
    df.attrs["units"] = {f.name: (f.metadata or {}).get(b"units", b"").decode() for f in schema}
    df.attrs["axes"] = {
        f.name: (f.metadata or {}).get(b"long_name", b"").decode() for f in schema if "." in f.name
    }
    return df


def make_stats(
    table: str | Path, parquet: str | Path, csv: str | Path, cfg: Config | None = None
) -> pd.DataFrame:
    """The "seed statistics" step: read the study table, write ``daf_stats.parquet`` and
    ``.csv`` (:func:`seed_statistics`, :func:`write_stats`).

    Returns
    -------
    pandas.DataFrame
        The statistics written.
    """
    stats = seed_statistics(read_daf_table(table))
    write_stats(stats, parquet, csv, cfg)
    return stats


def eisenmann_quality(irregularity: Mapping[str, Any]) -> str:
    """Eisenmann's track quality that matches a random spectrum, by its roughness.

    Parameters
    ----------
    irregularity : mapping
        The ``irregularity.random`` values of the case (``spectrum``, ``level``,
        ``track_class``).

    Returns
    -------
    str
        ``"very_good"`` for German low interference (standard deviation 1.6 mm over
        1-50 m), ``"good"`` for German high interference (2.6 mm) and FRA class 6 (about
        2.3 mm), ``"poor"`` for FRA classes 1-5 (5.7 mm and more: conventional-speed track,
        rougher than the "poor" track of the formula).
    """
    spectrum = str(irregularity.get("spectrum"))
    if spectrum == "german":
        return "very_good" if str(irregularity.get("level")) == "low" else "good"
    return "good" if int(irregularity.get("track_class") or 0) >= 6 else "poor"


def _spectrum_of(cfg: Config, row: Mapping[str, Any]) -> dict[str, Any]:
    values = dict(cfg.to_dict()["irregularity"]["random"])
    for key in ("spectrum", "level", "track_class"):
        column = f"irregularity.random.{key}"
        if column in row:
            values[key] = row[column]
    return values


def _text(value: Any) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))  # a class or a seed read back through a float Series
    return str(value)


def _combo_label(row: Mapping[str, Any], columns: list[str]) -> str:
    return ", ".join(f"{c.split('.')[-1]} = {_text(row[c])}" for c in columns) or "all cases"


def stats_summary_markdown(
    stats: pd.DataFrame, cfg: Config, speeds_kmh: tuple[float, ...] = (100, 200, 300, 400)
) -> str:
    """The summary of a seed study: the simulated 99.7 % quantile of the DAF beside
    Eisenmann's factor for the matching track quality (:func:`eisenmann_quality`), at a few
    speeds (the study's speeds nearest to ``speeds_kmh``), for the worst wheel."""
    from hsrdyna.study.analysis import nearest

    combos = [c for c in stats_groups(stats) if c not in ("speed_kmh",)]
    speeds = sorted({nearest(stats["speed_kmh"], v) for v in speeds_kmh})
    worst = stats.groupby([*combos, "speed_kmh"], sort=True, dropna=False).agg(
        n=("n", "min"), daf_q99_7=("daf_q99_7", "max"), daf_mean=("daf_mean", "max")
    )
    worst = worst.reset_index()
    n_tracks = int(stats["n"].min())
    lines = [
        "# hsrdyna random-track study: DAF statistics beside Eisenmann's factor",
        "",
        f"{n_tracks} random tracks (seeds) per case; quantiles by numpy's linear method "
        f"(with {n_tracks} tracks the 99.7 % quantile is close to the largest DAF and biased "
        "low). Worst wheel of each case. Eisenmann: 1 + 3 phi (1 + (V - 60)/140) [1], phi = "
        + " / ".join(f"{v:g}" for v in TRACK_QUALITY.values())
        + " for very good / good / poor track, stated for V <= 200 km/h; above it the "
        "speed term is capped at 200 km/h (outside the formula's range).",
        "",
        "Spectrum to quality: German low -> very good, German high and FRA 6 -> good, "
        "FRA 1-5 -> poor (the FRA classes 1-5 describe conventional-speed track, far rougher "
        "than a high-speed line).",
        "",
    ]
    rows = []
    for _, row in worst[worst["speed_kmh"].isin(speeds)].iterrows():
        quality = eisenmann_quality(_spectrum_of(cfg, row))
        phi = TRACK_QUALITY[quality]
        e = eisenmann_factor(float(row["speed_kmh"]), quality)
        rows.append(
            [
                _combo_label(row, combos),
                f"{row['speed_kmh']:g}",
                f"{row['daf_mean']:.3f}",
                f"{row['daf_q99_7']:.3f}",
                f"{e:.3f} ({phi:g})",
                f"{row['daf_q99_7'] / e:.2f}",
            ]
        )
    header = ["case", "V [km/h]", "mean DAF", "99.7 % DAF", "Eisenmann (phi)", "ratio"]
    lines += markdown_table(header, rows, align="lrrrrr").split("\n")
    high = worst[worst["speed_kmh"] > EISENMANN_V_MAX_KMH]
    lines += ["", "## Where and why they part", ""]
    for _, group in worst.groupby(combos, sort=True, dropna=False) if combos else [(0, worst)]:
        first = group.iloc[0]
        quality = eisenmann_quality(_spectrum_of(cfg, first))
        e = eisenmann_factor(group["speed_kmh"].to_numpy(float), quality)
        above = group["speed_kmh"][group["daf_q99_7"].to_numpy() > e]
        where = (
            "above Eisenmann's factor at " + ", ".join(f"{v:g}" for v in above) + " km/h"
            if len(above)
            else "below Eisenmann's factor at every speed"
        )
        lines.append(
            f"- {_combo_label(first, combos)} (phi = {TRACK_QUALITY[quality]:g}): the "
            f"simulated 99.7 % DAF is {where}."
        )
    if not high.empty:
        lines.append(
            f"- Above {EISENMANN_V_MAX_KMH:g} km/h ({len(high['speed_kmh'].unique())} speeds "
            "of this study) the formula is outside its stated range: the capped value is a "
            "practitioners' convention, not a prediction."
        )
    lines += [
        "",
        "Why: Eisenmann's factor is an empirical envelope of wheel forces measured on "
        "conventional ballasted track at speeds up to 200 km/h; it grows linearly with speed "
        "and knows the track only through phi, and it covers more than the profile (rail "
        "defects, wheel out-of-roundness, the variety of vehicles and supports). The "
        "simulation has one vehicle on one profile: its DAF follows how much of the "
        "profile's spectrum falls near the wheel-on-track resonance at each speed "
        "(wavelength = V / f), so it grows faster than linearly on rough track, and once the "
        "wheel loses contact the DAF measures the impact that follows, which the formula "
        "does not describe.",
    ]
    return "\n".join(lines) + "\n"


def write_stats_summary(stats: str | Path, summary: str | Path, cfg: Config) -> str:
    """The "summary" step of a seed study: write ``summary.md`` from ``daf_stats.parquet``.

    Returns
    -------
    str
        The Markdown written.
    """
    from hsrdyna.study.critical import critical_speed_lines, critical_speed_rows

    text = stats_summary_markdown(read_stats(stats), cfg)
    text += "\n" + "\n".join(critical_speed_lines(critical_speed_rows(cfg))) + "\n"
    atomic_write(summary, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    return text
