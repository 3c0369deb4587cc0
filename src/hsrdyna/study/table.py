"""The study table: the per-wheel DAF of every case file, as Parquet and CSV.

One row per case and wheel (:data:`DAF_COLUMNS`, units in the names). A study with extra axes
(``study.axes``) has one more column per axis, first, named by :func:`axis_column`: the dotted
key, with the unit of the key appended when the key's name does not already end in it
(``vehicle.wheelset_mass_kg``, ``track.foundation.stiffness_N_per_m2``; a key without a unit,
such as a seed, is its own name). The Parquet file carries the units and descriptions as field
metadata and, as file metadata, the hsrdyna version, the physics configuration the cases were
computed with (the ``config`` text every case file records) and the study grid, so that a
table traces back to its study.

Before reading, the table step checks that every case file belongs to the study
(:func:`hsrdyna.study.membership.check_case_file`): a file computed with other physics, or a
damaged one, is refused by name and nothing is written, so the old table stays.

The values of a case file come from the record its solver job kept of it
(:mod:`hsrdyna.study.rows`) while the file is still the one written then, else from the file.
"""

from __future__ import annotations

import json
import logging
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hsrdyna.fileio import atomic_write, remove_stale_temporaries
from hsrdyna.study.cases import AXES, Case, parse_case_path
from hsrdyna.study.membership import CaseFileError, check_case_file, expected_config_text
from hsrdyna.study.rows import read_rows

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

    from hsrdyna.config.loader import Config

__all__ = [
    "DAF_COLUMNS",
    "SINUSOID_COLUMNS",
    "axis_column",
    "case_coordinates",
    "daf_table",
    "write_daf_table",
    "read_daf_table",
    "read_table_metadata",
    "make_table",
]

log = logging.getLogger(__name__)

#: Columns of a sinusoidal study only (a study of another irregularity kind has neither).
SINUSOID_COLUMNS: tuple[str, str] = ("wavelength_m", "amplitude_mm")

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


_UNIT_IN_BRACKETS = re.compile(r"\[([^\]]+)\]")


def _key_description(key: str) -> str:
    from hsrdyna.config.loader import schema, split_key

    node: Mapping[str, Any] = schema()
    for part in split_key(key):
        node = node.get("items", {}) if isinstance(part, int) else node.get("properties", {})
        node = node if isinstance(part, int) else node.get(part, {})
    return str(node.get("description", "")).strip()


def _unit_token(unit: str) -> str:
    """A unit as part of a column name: ``N s/m^2`` -> ``N_s_per_m2``."""
    text = unit.replace("^", "").replace("/", " per ").replace(".", "_")
    return "_".join(text.split())


def axis_column(key: str) -> tuple[str, str]:
    """The table column of an extra axis and its unit.

    The unit is the one in brackets in the key's schema description (``[kg]``). The column
    is the dotted key with ``_<unit>`` appended (``/`` -> ``_per_``, ``^`` dropped), unless the
    key already ends in it or has no unit (or unit ``1``).

    Returns
    -------
    (column, unit)
        E.g. ``("vehicle.wheelset_mass_kg", "kg")``; ``("irregularity.random.seed", "")``.
    """
    m = _UNIT_IN_BRACKETS.search(_key_description(key))
    unit = m.group(1).strip() if m else ""
    if not unit or unit == "1":
        return key, unit
    token = _unit_token(unit)
    return (key if key.endswith("_" + token) else f"{key}_{token}"), unit


def _axis_columns(keys: Iterable[str]) -> dict[str, tuple[str, str]]:
    return {key: axis_column(key) for key in keys}


def case_coordinates(ds: xr.Dataset) -> xr.Dataset:
    """Add a case file's axis values as scalar coordinates (``preprocess`` of
    :func:`xarray.open_mfdataset`).

    The case is read from the file's path (``ds.encoding["source"]``): the paper's axes
    ``speed_kmh``, ``wavelength_m``, ``amplitude_mm`` and every extra axis, named by
    :func:`axis_column`, each with its ``units``. Then::

        xr.open_mfdataset(paths, combine="nested", concat_dim="case",
                          preprocess=hsrdyna.study.case_coordinates)

    gives every variable a ``case`` dimension and the axis values as coordinates on it.
    """
    case = parse_case_path(ds.encoding["source"])
    coords = {
        "speed_kmh": ((), case.speed_kmh, {"units": "km/h", "long_name": "train speed"}),
    }
    if case.sinusoidal:
        coords["wavelength_m"] = ((), case.wavelength_m, {"units": "m", "long_name": "wavelength"})
        coords["amplitude_mm"] = ((), case.amplitude_mm, {"units": "mm", "long_name": "amplitude"})
    for key, value in case.settings:
        column, unit = axis_column(key)
        coords[column] = ((), value, {"units": unit or "1", "long_name": key})
    return ds.assign_coords(coords)


def _read_variables(
    path: str | Path, names: Sequence[str], config: bool = False
) -> tuple[dict, dict, str | None]:
    """Values of a few (small) variables and the global attributes of a case file; with
    ``config`` also its ``config`` attribute (None: not read, or not NetCDF-4).

    A case file is NetCDF-4, i.e. HDF5 with each variable a dataset at the root. Reading those
    few datasets with h5py takes about 2 ms, ten times less than opening the file with
    h5netcdf or xarray (which build every variable and index every coordinate). Other
    formats, and variables whose values CF decoding would change, go through xarray.
    """
    try:
        import h5py

        with h5py.File(path, "r") as f:
            datasets = [f.get(n) for n in names]
            if all(d is not None for d in datasets) and not any(
                _needs_decoding(d.attrs) for d in datasets
            ):
                text = f.attrs.get("config") if config and "daf" in f else None
                text = text.decode() if isinstance(text, bytes) else text
                return (
                    {n: np.asarray(d[()]) for n, d in zip(names, datasets, strict=True)},
                    # netCDF4 stores a number attribute as a 1-element array
                    {k: np.asarray(f.attrs[k]).reshape(-1)[0] for k in AXES if k in f.attrs},
                    text if isinstance(text, str) else None,  # else: read by the check
                )
    except (ImportError, OSError):
        pass
    import xarray as xr

    with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:
        return (
            {n: np.asarray(ds[n].values) for n in names},
            {k: ds.attrs[k] for k in AXES if k in ds.attrs},
            None,
        )


def _case_of(path: str | Path, attrs: Mapping[str, Any]) -> Case:
    """The case of a file: from its path (a case path), else from its attributes."""
    try:
        case = parse_case_path(path)
    except ValueError:
        return Case(*(float(attrs[axis]) if axis in attrs else None for axis in AXES))
    for axis in AXES:
        if (float(attrs[axis]) if axis in attrs else None) != getattr(case, axis):
            raise CaseFileError(
                f"case file {path}: attribute {axis} = {attrs[axis]} does not match its path; "
                "delete it and run again to recompute it"
            )
    return case


def daf_table(paths: Iterable[str | Path]) -> pd.DataFrame:
    """The study table: one row per case and wheel.

    Parameters
    ----------
    paths : iterable of path
        Case files.

    Returns
    -------
    pandas.DataFrame
        One column per extra axis (:func:`axis_column`), then :data:`DAF_COLUMNS`, sorted by
        the axis columns and the wheel; the units are in ``df.attrs["units"]``.

    Raises
    ------
    hsrdyna.study.CaseFileError
        Naming a file that cannot be read, and how to recover.
    """
    import pandas as pd

    paths = list(paths)
    kept = read_rows(paths)
    return _table(pd, [(path, kept.get(str(path)) or _read_case(path)) for path in paths])


#: the per-wheel variables of the table
_PER_WHEEL = ("daf", "max_contact_force", "min_contact_force", "static_wheel_load")


def _read_case(path: str | Path, config: bool = False) -> tuple[dict, dict, str | None]:
    """:func:`_read_variables` of the table's variables; an unreadable file is a
    :class:`CaseFileError` naming it."""
    try:
        return _read_variables(path, [*_PER_WHEEL, "contact_loss", "wheel"], config)
    except CaseFileError:
        raise
    except Exception as exc:  # noqa: BLE001 - any reader error means a damaged file
        raise CaseFileError(
            f"case file {path} cannot be read ({type(exc).__name__}: {str(exc)[:120]}); "
            "delete it and run again to recompute it"
        ) from None


def _table(pd, read: list[tuple[str | Path, tuple[dict, dict, str | None]]]) -> pd.DataFrame:
    """:func:`daf_table` of the files read: one DataFrame built from whole columns."""
    columns: dict[str, list] = {}
    extra: dict[str, tuple[str, str]] = {}
    cases = []
    for path, (_values, attrs, _) in read:
        case = _case_of(path, attrs)
        cases.append(case)
        for key, _ in case.settings:
            extra.setdefault(key, axis_column(key))
    same_axes = len({tuple(k for k, _ in c.settings) for c in cases}) <= 1
    frames = []
    for case, (_, (values, _, _)) in zip(cases, read, strict=True):
        n = values["wheel"].size
        frame = {
            **{extra[key][0]: [value] * n for key, value in case.settings},
            "speed_kmh": np.full(n, case.speed_kmh, dtype=np.float64),
            "wavelength_m": np.full(
                n, np.nan if case.wavelength_m is None else case.wavelength_m, dtype=np.float64
            ),
            "amplitude_mm": np.full(
                n, np.nan if case.amplitude_mm is None else case.amplitude_mm, dtype=np.float64
            ),
            "wheel": values["wheel"].astype(np.int64),
            **{
                f"{name}_N" if name != "daf" else name: values[name].astype(np.float64)
                for name in _PER_WHEEL
            },
            "contact_loss": values["contact_loss"].astype(bool),
        }
        if same_axes:
            for name, value in frame.items():
                columns.setdefault(name, []).append(value)
        else:  # files of different axes: pandas aligns the columns (NaN where one is missing)
            frames.append(pd.DataFrame(frame))
    if same_axes and columns:
        axis_names = [column for column, _ in extra.values()]
        frames = [
            pd.DataFrame(
                {
                    name: (
                        [x for part in parts for x in part]
                        if name in axis_names
                        else np.concatenate(parts)
                    )
                    for name, parts in columns.items()
                }
            )
        ]
    axis_cols = [column for column, _ in extra.values()]
    order = [*axis_cols, *DAF_COLUMNS]
    if frames:
        df = pd.concat(frames, ignore_index=True)
    else:
        df = pd.DataFrame({name: pd.Series(dtype="float64") for name in DAF_COLUMNS})
        df["wheel"] = df["wheel"].astype("int64")
        df["contact_loss"] = df["contact_loss"].astype(bool)
    df = df.sort_values([*axis_cols, "speed_kmh", "wavelength_m", "amplitude_mm", "wheel"])
    if frames and df["wavelength_m"].isna().all():
        # no sinusoidal case: no wavelength and amplitude columns (they would be all NaN)
        order = [c for c in order if c not in SINUSOID_COLUMNS]
    df = df.reset_index(drop=True)[order]
    units = {**{c: u or "1" for c, u in extra.values()}, **DAF_COLUMNS}
    df.attrs["units"] = {c: units[c] for c in df.columns}
    df.attrs["axes"] = {column: key for key, (column, _) in extra.items()}
    return df


def _provenance(df: pd.DataFrame, cfg: Config | None) -> dict[bytes, bytes]:
    """File metadata of the Parquet table: version, physics config and grid of the study."""
    import hsrdyna
    from hsrdyna.outputs.caseconfig import case_config_yaml

    meta = {
        b"hsrdyna": b"study table, one row per case and wheel",
        b"hsrdyna_version": hsrdyna.__version__.encode(),
        b"study_grid": json.dumps(
            {
                "speeds_kmh": sorted({float(v) for v in df["speed_kmh"]}),
                **{
                    name: sorted({float(v) for v in df[column].dropna()})
                    for name, column in (
                        ("wavelengths_m", "wavelength_m"),
                        ("amplitudes_mm", "amplitude_mm"),
                    )
                    if column in df.columns
                },
                **{
                    key: sorted({v.item() if hasattr(v, "item") else v for v in df[column]})
                    for column, key in df.attrs.get("axes", {}).items()
                },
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
    units = df.attrs.get("units", DAF_COLUMNS)
    axes = df.attrs.get("axes", {})
    write_frame(
        df,
        parquet,
        csv,
        field_metadata=lambda name: {
            "units": units.get(name, ""),
            "long_name": _DAF_DESCRIPTIONS.get(name) or axes.get(name, ""),
        },
        metadata=(lambda: _provenance(df, cfg)) if parquet is not None else None,
    )


def write_frame(
    df: pd.DataFrame,
    parquet: str | Path | None,
    csv: str | Path | None,
    field_metadata: Callable[[str], dict[str, str]],
    metadata: Callable[[], dict[bytes, bytes]] | None = None,
) -> None:
    """Write a table as Parquet (per-column metadata from ``field_metadata(name)``, file
    metadata from ``metadata()``) and/or CSV (10 significant digits), each atomically
    (:func:`hsrdyna.fileio.atomic_write`): the one writer of the study's tables."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    if parquet is not None:
        table = pa.Table.from_pandas(df, preserve_index=False)
        fields = [f.with_metadata(field_metadata(f.name)) for f in table.schema]
        meta = dict(table.schema.metadata or {})
        if metadata is not None:
            meta.update(metadata())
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

    With ``cfg``, every file is first checked to belong to the study
    (:func:`~hsrdyna.study.membership.check_case_file`: readable and computed with the case's
    physics under ``cfg``), and the temporaries of killed writes left in the case folders are
    removed (:func:`hsrdyna.fileio.remove_stale_temporaries`; the step runs when no solver
    does). Nothing is written unless every file is good, so the old table stays.

    Returns
    -------
    pandas.DataFrame
        The table written.

    Raises
    ------
    hsrdyna.study.CaseFileError
        Naming the first bad file and how to recover.
    """
    import pandas as pd

    read = []
    expected: dict[tuple, str] = {}
    # the values the solver jobs kept of the files they wrote, for each file still as written
    # (hsrdyna.study.rows); the others are opened, once for the check and the table (2 ms)
    kept = read_rows(case_paths)
    for path in case_paths:
        got = kept.get(str(path))
        values, attrs, text = got or _read_case(path, config=cfg is not None)
        if cfg is not None:
            case = parse_case_path(path)
            want = expected.get(case.settings)
            if want is None:
                want = expected[case.settings] = expected_config_text(cfg, case)
            check_case_file(path, cfg, case, want, text=text)
        read.append((path, (values, attrs, text)))
    log.info(
        "%d of %d case files read from the records of their solver jobs, %d opened",
        len(kept),
        len(read),
        len(read) - len(kept),
    )
    if cfg is not None:
        for folder in {_cases_folder(Path(p)) for p in case_paths}:
            remove_stale_temporaries(folder)
    df = _table(pd, read)
    write_daf_table(df, parquet, csv, cfg)
    return df


def _cases_folder(path: Path) -> Path:
    """The ``cases`` folder above a case file (its parent if there is none)."""
    for parent in path.parents:
        if parent.name == "cases":
            return parent
    return path.parent


def read_daf_table(path: str | Path) -> pd.DataFrame:
    """Read the study table written by :func:`write_daf_table` (Parquet or CSV)."""
    import pandas as pd

    path = Path(path)
    if path.suffix == ".csv":
        df = pd.read_csv(path)
        dtypes = {name: "float64" for name in DAF_COLUMNS if name in df.columns}
        dtypes.update(wheel="int64", contact_loss="bool")
        df = df.astype(dtypes)
        df.attrs["units"] = {k: v for k, v in DAF_COLUMNS.items() if k in df.columns}
    else:
        import pyarrow.parquet as pq

        df = pd.read_parquet(path)
        fields = pq.read_schema(path)
        df.attrs["units"] = {f.name: (f.metadata or {}).get(b"units", b"").decode() for f in fields}
    return df
