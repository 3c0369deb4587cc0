"""Figures of ground-borne vibration at receivers: one case, and a study's levels.

Command line (one case file)::

    hsrdyna receivers-figure CASE.nc --output docs/figures/ground_vibration

writes ``ground_vibration.png`` and ``.pdf``: the receivers' velocity histories, their
one-third-octave band levels (dB re 1e-9 m/s) and ``receiver_vdb`` against the distance from
the centreline with the criterion line (``ground.criterion_vdb``).

``hsrdyna receivers-figure --study receivers.csv --output F`` draws a study's table
(:func:`hsrdyna.study.receivers.receiver_table`): ``receiver_vdb`` against distance, one line
per speed, with the criterion.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import xarray as xr
from matplotlib.figure import Figure

from hsrdyna.plot.save import save_figure

__all__ = ["receivers_figure", "receiver_study_figure", "write_receivers_figure", "main"]


def receivers_figure(ds: xr.Dataset) -> Figure:
    """Velocity histories, band levels and level against distance of a case with receivers."""
    fig = Figure(figsize=(13, 4), layout="tight")
    ax1, ax2, ax3 = fig.subplots(1, 3, width_ratios=[1.4, 1, 0.8])
    y = ds.receiver_y.values
    t = ds.receiver_time.values
    for i in range(y.size):
        ax1.plot(t, 1e3 * ds.receiver_velocity.values[:, i], lw=0.5, label=f"y = {y[i]:g} m")
    ax1.set_xlabel("time [s]")
    ax1.set_ylabel("vertical velocity [mm/s] (up)")
    ax1.legend(fontsize=8)
    cars = int(ds.attrs.get("cars", 1))
    ax1.set_title(
        f"{cars}-car train at {ds.attrs['speed_kmh']:g} km/h: surface velocity at x = "
        f"{ds.receiver_x.values[0]:g} m",
        fontsize=9,
    )
    fc = ds.band.values
    for i in range(y.size):
        lev = ds.receiver_velocity_band_level.values[:, i]
        ax2.semilogx(fc, lev, marker=".", lw=0.8, label=f"y = {y[i]:g} m")
    ax2.set_xlabel("one-third-octave band centre [Hz]")
    ax2.set_ylabel("velocity level [dB re 1e-9 m/s]")
    ax2.set_title("band levels of the whole record", fontsize=9)
    ax2.grid(True, which="both", lw=0.3)
    crit = float(ds.attrs["ground_criterion_vdb"])
    ax3.semilogx(y, ds.receiver_vdb.values, "o-", label="receiver_vdb")
    ax3.axhline(crit, color="r", ls="--", label=f"criterion {crit:g} VdB")
    ax3.set_xlabel("distance from the centreline y [m]")
    ax3.set_ylabel("level [VdB re 2.54e-8 m/s]")
    ax3.set_title("running RMS (1 s) maximum", fontsize=9)
    ax3.grid(True, which="both", lw=0.3)
    ax3.legend(fontsize=8)
    return fig


def receiver_study_figure(table, criterion_vdb: float | None = None) -> Figure:
    """``receiver_vdb`` against the distance ``receiver_y``, one line per ``speed_kmh``.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per case and receiver with ``speed_kmh``, ``receiver_y``, ``receiver_vdb``
        and ``criterion_vdb`` (:func:`hsrdyna.study.receivers.receiver_table`).
    criterion_vdb : float, optional
        The criterion line (default: the table's).
    """
    fig = Figure(figsize=(6, 4.2), layout="tight")
    ax = fig.subplots()
    if criterion_vdb is None:
        criterion_vdb = float(table["criterion_vdb"].iloc[0])
    for v, g in table.groupby("speed_kmh"):
        g = g.groupby("receiver_y", as_index=False)["receiver_vdb"].max()
        ax.semilogx(g["receiver_y"], g["receiver_vdb"], "o-", label=f"{v:g} km/h")
    ax.axhline(criterion_vdb, color="r", ls="--", label=f"criterion {criterion_vdb:g} VdB")
    ax.set_xlabel("distance from the centreline y [m]")
    ax.set_ylabel("receiver_vdb [VdB re 2.54e-8 m/s]")
    ax.set_title("ground vibration against distance and speed (max over cases)", fontsize=9)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    return fig


def write_receivers_figure(
    case: str | Path | None, study: str | Path | None, output: Path
) -> list[Path]:
    """Draw a case file's receivers (``case``) or a study's receivers table (``study``) into
    ``output`` ``.png`` and ``.pdf``; returns the files written.

    Raises
    ------
    hsrdyna.errors.ConfigError
        Neither or both given, or a case file without receivers.
    """
    from hsrdyna.errors import ConfigError

    if (case is None) == (study is None):
        raise ConfigError("give a case file with receivers or --study TABLE (one of them)")
    output.parent.mkdir(parents=True, exist_ok=True)
    files = [output.with_suffix(s) for s in (".png", ".pdf")]
    if study is not None:
        import pandas as pd

        path = Path(study)
        if not path.is_file():
            raise ConfigError(f"--study {study}: no such file (a study's receivers.csv/.parquet)")
        tab = pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)
        return save_figure(receiver_study_figure(tab), files)
    if not Path(case).is_file():
        raise ConfigError(f"case file {case}: no such file")
    with xr.open_dataset(case) as ds:
        ds = ds.load()
    if "receiver_vdb" not in ds:
        raise ConfigError(f"case file {case} has no receivers (ground.receivers)")
    return save_figure(receivers_figure(ds), files)


def main(argv: list[str]) -> list[Path]:
    """``[CASE] [--study TABLE] --output STEM`` as ``hsrdyna receivers-figure`` (for the
    workflow's script)."""
    p = argparse.ArgumentParser(prog="hsrdyna receivers-figure")
    p.add_argument("case", nargs="?")
    p.add_argument("--study")
    p.add_argument("--output", required=True)
    args = p.parse_args(argv)
    return write_receivers_figure(args.case, args.study, Path(args.output))
