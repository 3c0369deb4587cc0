"""Figure of a train passing an observation point: the ground force history and its
one-third-octave band levels (re 1 N), from a case file.

Command line::

    hsrdyna pass-figure CASE.nc --point 150 --output docs/figures/ice3_pass

writes ``ice3_pass.png`` and ``.pdf`` and the band levels as ``ice3_pass_bands.csv``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from hsrdyna.outputs.octave import spectra_dataset
from hsrdyna.plot.save import save_figure

__all__ = ["pass_figure", "write_pass_figure"]


def pass_figure(ds: xr.Dataset, point: float, bands: xr.Dataset | None = None) -> Figure:
    """Ground force at the observation point nearest ``point`` [m]: history (kN) and band
    levels (dB re 1 N)."""
    k = int(np.argmin(np.abs(ds.point.values - point)))
    x = float(ds.point.values[k])
    bands = spectra_dataset(ds) if bands is None else bands
    g = ds.ground_force.isel(point=k)
    fig = Figure(figsize=(11, 4), layout="tight")
    ax1, ax2 = fig.subplots(1, 2, width_ratios=[1.4, 1])
    ax1.plot(ds.time.values, g.values / 1e3, lw=0.6)
    ax1.set_xlabel("time [s]")
    ax1.set_ylabel("ground force [kN]")
    cars = int(ds.attrs.get("cars", 1))
    ax1.set_title(
        f"{cars}-car train at {ds.attrs['speed_kmh']:g} km/h: force into the ground at "
        f"x = {x:g} m (bay {0.6:g} m)",
        fontsize=9,
    )
    lev = bands.ground_force_level.isel(point=k).values
    fc = bands.band.values
    ax2.bar(np.arange(fc.size), np.where(np.isfinite(lev), lev, 0.0), width=0.8)
    ticks = np.arange(0, fc.size, 3)
    ax2.set_xticks(ticks, [f"{fc[i]:.3g}" for i in ticks], rotation=45)
    ax2.set_xlabel("one-third-octave band centre [Hz] (IEC 61260-1, base 10)")
    ax2.set_ylabel("level [dB re 1 N]")
    ax2.set_title("band levels of the dynamic part (mean removed)", fontsize=9)
    finite = lev[np.isfinite(lev)]
    if finite.size:
        ax2.set_ylim(finite.min() - 10, finite.max() + 5)
    return fig


def write_pass_figure(case: Path, point: float, output: Path) -> list[Path]:
    """Draw the pass-by figure of case file ``case`` at observation point ``point`` [m] into
    ``output`` ``.png`` and ``.pdf``, and write its band levels to ``<output>_bands.csv``
    (band centre [Hz], ground force level [dB re 1 N]). Returns the files written."""
    with xr.open_dataset(case) as ds:
        ds = ds.load()
    bands = spectra_dataset(ds)
    figures = [output.with_suffix(s) for s in (".png", ".pdf")]
    save_figure(pass_figure(ds, point, bands), figures)
    k = int(np.argmin(np.abs(ds.point.values - point)))
    table = np.column_stack([bands.band.values, bands.ground_force_level.isel(point=k).values])
    csv = output.parent / f"{output.name}_bands.csv"
    header = "band_centre_Hz,ground_force_level_dB_re_1N"
    np.savetxt(csv, table, delimiter=",", header=header, comments="", fmt="%.6g")
    return [*figures, csv]
