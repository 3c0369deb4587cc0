"""The study's receivers table: one row per case and receiver, beside the DAF table.

``receivers.parquet`` and ``receivers.csv`` in the study's results folder (written by the
workflow rule ``receiver_table``, workflow/rules/aggregate.smk, when the study has
``ground.receivers``). Columns: the extra axes of the case (as in the DAF table), the speed
[km/h], the receiver's ``receiver_x`` and ``receiver_y`` [m], ``receiver_running_rms_max``
[m s-1], ``receiver_vdb`` [VdB], ``receiver_vdb_margin`` [dB], ``receiver_kb_f_max`` [mm s-1]
and ``criterion_vdb`` [VdB]. The distance is a column: every case computes all its
receivers, so a list of receivers at several distances is the study's distance axis.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from hsrdyna.study.table import _case_of, axis_column

__all__ = ["RECEIVER_COLUMNS", "receiver_table", "write_receiver_table"]

RECEIVER_COLUMNS = {
    "speed_kmh": "km h-1",
    "receiver_x": "m",
    "receiver_y": "m",
    "receiver_running_rms_max": "m s-1",
    "receiver_vdb": "dB",
    "receiver_vdb_margin": "dB",
    "receiver_kb_f_max": "mm s-1",
    "criterion_vdb": "dB",
}


def receiver_table(paths: Iterable[str | Path]) -> pd.DataFrame:
    """One row per case and receiver (module docstring); cases without receivers add none."""
    frames = []
    extra: dict[str, tuple[str, str]] = {}
    for path in paths:
        with xr.open_dataset(path) as ds:
            if "receiver_vdb" not in ds:
                continue
            case = _case_of(path, ds.attrs)
            for key, _ in case.settings:
                extra.setdefault(key, axis_column(key))
            n = ds.sizes["receiver"]
            frames.append(
                pd.DataFrame(
                    {
                        **{extra[k][0]: v for k, v in case.settings},
                        "speed_kmh": np.full(n, case.speed_kmh),
                        "receiver_x": ds.receiver_x.values,
                        "receiver_y": ds.receiver_y.values,
                        "receiver_running_rms_max": ds.receiver_running_rms_max.values,
                        "receiver_vdb": ds.receiver_vdb.values,
                        "receiver_vdb_margin": ds.receiver_vdb_margin.values,
                        "receiver_kb_f_max": ds.receiver_kb_f_max.values,
                        "criterion_vdb": np.full(n, float(ds.attrs["ground_criterion_vdb"])),
                    }
                )
            )
    axis_cols = [c for c, _ in extra.values()]
    if not frames:
        return pd.DataFrame({c: pd.Series(dtype="float64") for c in RECEIVER_COLUMNS})
    df = pd.concat(frames, ignore_index=True)
    df = df.sort_values([*axis_cols, "speed_kmh", "receiver_y", "receiver_x"])
    df = df.reset_index(drop=True)[[*axis_cols, *RECEIVER_COLUMNS]]
    df.attrs["units"] = {**{c: u or "1" for c, u in extra.values()}, **RECEIVER_COLUMNS}
    return df


def write_receiver_table(
    paths: Iterable[str | Path], parquet: str | Path, csv: str | Path
) -> pd.DataFrame:
    """Write :func:`receiver_table` as Parquet and CSV; returns it."""
    df = receiver_table(paths)
    df.to_parquet(parquet, index=False)
    df.to_csv(csv, index=False)
    return df
