"""The study table: the per-wheel DAF of every case file, as Parquet and CSV.

One row per case and wheel (:data:`DAF_COLUMNS`, units in the names). The Parquet file carries
the units and descriptions as field metadata and, as file metadata, the hsrdyna version, the
physics configuration the cases were computed with (the ``config`` text every case file
records) and the study grid, so that a table traces back to its study.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..fileio import atomic_write
from .cases import AXES, Case

if TYPE_CHECKING:
    import pandas as pd

    from ..config import Config

__all__ = [
    "DAF_COLUMNS",
    "daf_table",
    "write_daf_table",
    "read_daf_table",
    "read_table_metadata",
    "make_table",
]

#: Columns of the study table and their units.
DAF_COLUMNS: dict[str, str] = {
    "speed_kmh": "km/h",
    "wavelength_m": "m",
    "amplitude_mm": "mm",
    "wheel": "1",
    "daf": "1",
    "max_contact_force_N": "N",
    "min_contact_force_N": "N",
    "static_wheel_load_N": "N",
    "contact_loss": "1",
}

_DAF_DESCRIPTIONS: dict[str, str] = {
    "speed_kmh": "train speed",
    "wavelength_m": "irregularity wavelength",
    "amplitude_mm": "irregularity amplitude",
    "wheel": "wheel number (1 = leading wheel of the front bogie, 4 = trailing rear wheel)",
    "daf": "dynamic amplification factor max_t f(t) / P0",
    "max_contact_force_N": "maximum wheel-rail contact force over the run",
    "min_contact_force_N": "minimum wheel-rail contact force over the run",
    "static_wheel_load_N": "static wheel load P0",
    "contact_loss": "the wheel lost contact with the rail at least once",
}

_PACKING_ATTRS = ("scale_factor", "add_offset", "missing_value", "_Unsigned")


def _needs_decoding(attrs: Mapping[str, Any]) -> bool:
    """Whether CF decoding would change a variable's raw values (a NaN fill value does not)."""
    if any(a in attrs for a in _PACKING_ATTRS):
        return True
    fill = attrs.get("_FillValue")
    return fill is not None and not np.all(np.isnan(np.asarray(fill, dtype=float)))


def _read_variables(path: str | Path, names: Sequence[str]) -> tuple[dict, dict]:
    """Values of a few (small) variables and the global attributes of a case file.

    A case file is NetCDF-4, i.e. HDF5 with each variable a dataset at the root. Reading those
    few datasets with h5py takes about 2 ms, ten times less than opening the file with
    h5netcdf or xarray (which build every variable and index every coordinate). Other
    formats, and variables whose values CF decoding would change, go through xarray.
    """
    try:
        import h5py

        with h5py.File(path, "r") as f:
            if all(n in f for n in names) and not any(_needs_decoding(f[n].attrs) for n in names):
                return (
                    {n: np.asarray(f[n][()]) for n in names},
                    # netCDF4 stores a number attribute as a 1-element array
                    {k: np.asarray(f.attrs[k]).reshape(-1)[0] for k in AXES},
                )
    except (ImportError, OSError):
        pass
    import xarray as xr

    with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:
        return (
            {n: np.asarray(ds[n].values) for n in names},
            {k: ds.attrs[k] for k in AXES},
        )


def daf_table(paths: Iterable[str | Path]) -> pd.DataFrame:
    """The study table: one row per case and wheel.

    Parameters
    ----------
    paths : iterable of path
        Case files.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`DAF_COLUMNS`, sorted by speed, wavelength, amplitude, wheel; the units
        are in ``df.attrs["units"]``.
    """
    import pandas as pd

    per_wheel = ["daf", "max_contact_force", "min_contact_force", "static_wheel_load"]
    frames = []
    for path in paths:
        values, attrs = _read_variables(path, [*per_wheel, "contact_loss", "wheel"])
        case = Case(*(float(attrs[axis]) for axis in AXES))
        columns = {
            f"{name}_N" if name != "daf" else name: values[name].astype(np.float64)
            for name in per_wheel
        }
        frames.append(
            pd.DataFrame(
                {
                    "speed_kmh": case.speed_kmh,
                    "wavelength_m": case.wavelength_m,
                    "amplitude_mm": case.amplitude_mm,
                    "wheel": values["wheel"].astype(np.int64),
                    **columns,
                    "contact_loss": values["contact_loss"].astype(bool),
                }
            )
        )
    if frames:
        df = pd.concat(frames, ignore_index=True)
    else:
        df = pd.DataFrame({name: pd.Series(dtype="float64") for name in DAF_COLUMNS})
        df["wheel"] = df["wheel"].astype("int64")
        df["contact_loss"] = df["contact_loss"].astype(bool)
    df = df.sort_values(["speed_kmh", "wavelength_m", "amplitude_mm", "wheel"])
    df = df.reset_index(drop=True)[list(DAF_COLUMNS)]
    df.attrs["units"] = dict(DAF_COLUMNS)
    return df


def _provenance(df: pd.DataFrame, cfg: Config | None) -> dict[bytes, bytes]:
    """File metadata of the Parquet table: version, physics config and grid of the study."""
    import hsrdyna

    from ..results import case_config_yaml

    meta = {
        b"hsrdyna": b"study table, one row per case and wheel",
        b"hsrdyna_version": hsrdyna.__version__.encode(),
        b"study_grid": json.dumps(
            {
                "speeds_kmh": sorted({float(v) for v in df["speed_kmh"]}),
                "wavelengths_m": sorted({float(v) for v in df["wavelength_m"]}),
                "amplitudes_mm": sorted({float(v) for v in df["amplitude_mm"]}),
            }
        ).encode(),
    }
    if cfg is not None:
        # the same text as each case file's ``config`` attribute: what every case depends on
        meta[b"config"] = case_config_yaml(cfg).encode()
    return meta


def write_daf_table(
    df: pd.DataFrame,
    parquet: str | Path | None = None,
    csv: str | Path | None = None,
    cfg: Config | None = None,
) -> None:
    """Write the study table as Parquet (units as field metadata) and/or CSV.

    Both files are written atomically (:func:`hsrdyna.fileio.atomic_write`), so a reader never
    sees half a table.

    Parameters
    ----------
    df : pandas.DataFrame
        The table (:func:`daf_table`).
    parquet, csv : path, optional
        Files to write.
    cfg : Config, optional
        The study's configuration; its physics sections are stored in the Parquet metadata
        (key ``config``), beside ``hsrdyna_version`` and ``study_grid`` (JSON).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    if parquet is not None:
        table = pa.Table.from_pandas(df, preserve_index=False)
        fields = [
            f.with_metadata(
                {
                    "units": DAF_COLUMNS.get(f.name, ""),
                    "long_name": _DAF_DESCRIPTIONS.get(f.name, ""),
                }
            )
            for f in table.schema
        ]
        meta = dict(table.schema.metadata or {})
        meta.update(_provenance(df, cfg))
        table = pa.Table.from_arrays(table.columns, schema=pa.schema(fields, metadata=meta))
        atomic_write(parquet, lambda tmp: pq.write_table(table, tmp))
    if csv is not None:
        atomic_write(csv, lambda tmp: df.to_csv(tmp, index=False, float_format="%.10g"))


def read_table_metadata(path: str | Path) -> dict[str, str]:
    """The provenance metadata of a Parquet study table (``hsrdyna_version``, ``config``,
    ``study_grid``), as text."""
    import pyarrow.parquet as pq

    meta = pq.read_schema(path).metadata or {}
    keys = (b"hsrdyna", b"hsrdyna_version", b"config", b"study_grid")
    return {k.decode(): meta[k].decode() for k in keys if k in meta}


def make_table(
    case_paths: Sequence[str | Path],
    parquet: str | Path,
    csv: str | Path,
    cfg: Config | None = None,
) -> pd.DataFrame:
    """The "table" step: read the case files and write the study table (Parquet and CSV).

    Returns
    -------
    pandas.DataFrame
        The table written.
    """
    df = daf_table(case_paths)
    write_daf_table(df, parquet, csv, cfg)
    return df


def read_daf_table(path: str | Path) -> pd.DataFrame:
    """Read the study table written by :func:`write_daf_table` (Parquet or CSV)."""
    import pandas as pd

    path = Path(path)
    if path.suffix == ".csv":
        df = pd.read_csv(path)
        dtypes = {name: "float64" for name in DAF_COLUMNS}
        dtypes.update(wheel="int64", contact_loss="bool")
        df = df.astype(dtypes)
    else:
        df = pd.read_parquet(path)
    df.attrs["units"] = dict(DAF_COLUMNS)
    return df
