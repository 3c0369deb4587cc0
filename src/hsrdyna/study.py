"""The parametric study: grid, case files, batches, the DAF table, the summary, repro check.

The study is the grid ``study.speeds_kmh x study.wavelengths_m x study.amplitudes_mm`` of the
configuration. Every grid point ("case") is one call of :func:`hsrdyna.simulate` and one NetCDF
file whose path states its parameters readably::

    results/cases/speed_kmh~200/wavelength_m~1.0/amplitude_mm~0.5.nc

Everything the Snakemake workflow does is a function here (or in :mod:`hsrdyna.figures`) and an
``hsrdyna`` subcommand, so the pipeline can be run, debugged and tested without Snakemake.

Batching
--------
A solver job costs about 1 s of process start and imports, so the workflow solves several cases
per job. A batch is **one speed** and a chunk of at most ``study.batch_size`` of the sorted
``(wavelength, amplitude)`` pairs. Batch membership depends only on the wavelengths and
amplitudes, never on the list of speeds: adding a speed adds new batches and leaves every
existing batch (and its files) untouched. See ``docs/workflow.md``.

Units follow the axis names: speeds in km/h, wavelengths in m, amplitudes in mm; everything in
the case files is SI.
"""

from __future__ import annotations

import argparse
import logging
import math
import re
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

    from .config import Config

__all__ = [
    "AXES",
    "PHYSICS_SECTIONS",
    "WILDCARD_CONSTRAINTS",
    "CASE_PATTERN",
    "DAF_COLUMNS",
    "Case",
    "ReproError",
    "format_value",
    "case_path",
    "parse_case_path",
    "study_grid",
    "pair_chunks",
    "chunk_cases",
    "physics_config",
    "config_from_physics",
    "run_cases",
    "open_case",
    "daf_table",
    "write_daf_table",
    "read_daf_table",
    "nearest",
    "base_case",
    "wheel_track_frequency",
    "resonant_speeds",
    "summary_markdown",
    "rough_zone_step_mm",
    "repro_cases",
    "compare_datasets",
    "repro_check",
    "register_cli",
]

log = logging.getLogger(__name__)

#: The study axes, in the order they appear in a case path (units in the names).
AXES: tuple[str, str, str] = ("speed_kmh", "wavelength_m", "amplitude_mm")

#: Config sections a single case depends on (``study`` is deliberately absent: the grid does
#: not change the physics of a case, so editing it must not rerun existing cases).
PHYSICS_SECTIONS: tuple[str, ...] = (
    "vehicle",
    "track",
    "contact",
    "irregularity",
    "scenario",
    "solver",
    "output",
)

_NUMBER = r"[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?"
#: Snakemake wildcard constraints of the case path (plain decimal numbers, no ``/``).
WILDCARD_CONSTRAINTS: dict[str, str] = {axis: _NUMBER for axis in AXES}

#: Case path relative to the results directory, with one ``{axis}`` field per study axis.
CASE_PATTERN = (
    "cases/speed_kmh~{speed_kmh}/wavelength_m~{wavelength_m}/amplitude_mm~{amplitude_mm}.nc"
)

#: Columns of the study table (MODEL.md section 6) and their units.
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


class ReproError(RuntimeError):
    """A recomputed case differs from the study's file (names the case and the variable)."""


# --------------------------------------------------------------------------------------------
# Cases and their paths
@dataclass(frozen=True, order=True)
class Case:
    """One grid point of the study.

    Attributes
    ----------
    speed_kmh : float
        Train speed [km/h].
    wavelength_m : float
        Irregularity wavelength [m].
    amplitude_mm : float
        Irregularity amplitude [mm].
    """

    speed_kmh: float
    wavelength_m: float
    amplitude_mm: float

    @property
    def wildcards(self) -> dict[str, str]:
        """The formatted axis values, as they appear in the case path."""
        return {axis: format_value(axis, getattr(self, axis)) for axis in AXES}

    @property
    def kwargs(self) -> dict[str, float]:
        """Keyword arguments of :func:`hsrdyna.simulate` for this case."""
        return {axis: float(getattr(self, axis)) for axis in AXES}

    def path(self, results: str | Path = "results") -> Path:
        """Path of the case file under the results directory ``results``."""
        return Path(results) / CASE_PATTERN.format(**self.wildcards)

    def label(self) -> str:
        """Human-readable label, e.g. ``V = 200 km/h, λ = 1.0 m, a = 0.5 mm``."""
        w = self.wildcards
        return f"V = {w['speed_kmh']} km/h, λ = {w['wavelength_m']} m, a = {w['amplitude_mm']} mm"


def format_value(axis: str, value: float) -> str:
    """Canonical text of a study-axis value in a path.

    Speeds that are whole numbers are written without decimals (``200``); wavelengths and
    amplitudes always carry a decimal point (``1.0``, ``0.25``). The text reads back with
    ``float()`` to the same value (shortest round-trip representation).

    Parameters
    ----------
    axis : str
        One of :data:`AXES`.
    value : float
        The value in the axis' unit (km/h, m or mm).
    """
    if axis not in AXES:
        raise ValueError(f"unknown study axis {axis!r}; known: {', '.join(AXES)}")
    x = float(value)
    if not math.isfinite(x) or x < 0:
        raise ValueError(f"{axis} = {value!r}: must be a finite number >= 0")
    text = repr(x)
    if axis == "speed_kmh" and text.endswith(".0"):
        text = text[:-2]
    return text


def case_path(
    speed_kmh: float, wavelength_m: float, amplitude_mm: float, results: str | Path = "results"
) -> Path:
    """Path of the case file of one grid point (see :data:`CASE_PATTERN`)."""
    return Case(float(speed_kmh), float(wavelength_m), float(amplitude_mm)).path(results)


_PATH_RX = re.compile(
    r"speed_kmh~(?P<speed_kmh>[^/]+)/wavelength_m~(?P<wavelength_m>[^/]+)/"
    r"amplitude_mm~(?P<amplitude_mm>[^/]+)\.nc$"
)


def parse_case_path(path: str | Path) -> Case:
    """The :class:`Case` encoded in a case file path.

    Raises
    ------
    ValueError
        If the path does not follow :data:`CASE_PATTERN` or a value is not in its canonical
        form (so that one case can never have two file names).
    """
    text = Path(path).as_posix()
    m = _PATH_RX.search(text)
    if m is None:
        raise ValueError(
            f"{path}: not a case path (expected .../{CASE_PATTERN.removeprefix('cases/')})"
        )
    values = {}
    for axis in AXES:
        raw = m.group(axis)
        try:
            value = float(raw)
        except ValueError:
            raise ValueError(f"{path}: {axis} = {raw!r} is not a number") from None
        if format_value(axis, value) != raw:
            raise ValueError(
                f"{path}: {axis} = {raw!r} is not canonical; the case file is named "
                f"{axis}~{format_value(axis, value)}"
            )
        values[axis] = value
    return Case(**values)


def _study_section(study: Any) -> Mapping[str, Any]:
    """The ``study`` section as a mapping, from a Config, a StudyParams or a (config) dict."""
    if hasattr(study, "study"):  # a Config
        study = study.study
    if hasattr(study, "speeds_kmh"):  # a StudyParams
        return {
            "speeds_kmh": study.speeds_kmh,
            "wavelengths_m": study.wavelengths_m,
            "amplitudes_mm": study.amplitudes_mm,
            "batch_size": study.batch_size,
            "repro_sample": study.repro_sample,
        }
    if isinstance(study, Mapping) and "study" in study:
        study = study["study"]
    if not isinstance(study, Mapping):
        raise TypeError(f"expected a Config, StudyParams or study mapping, got {type(study)}")
    return study


def _axis_values(study: Mapping[str, Any], key: str) -> list[float]:
    values = sorted({float(v) for v in study[key]})
    if not values:
        raise ValueError(f"study.{key} is empty")
    return values


def study_grid(study: Any) -> list[Case]:
    """All cases of the study grid, sorted by speed, wavelength, amplitude.

    Parameters
    ----------
    study : Config, StudyParams or mapping
        The configuration (or its ``study`` section). Duplicated axis values count once.
    """
    s = _study_section(study)
    return [
        Case(v, lam, a)
        for v in _axis_values(s, "speeds_kmh")
        for lam in _axis_values(s, "wavelengths_m")
        for a in _axis_values(s, "amplitudes_mm")
    ]


def pair_chunks(study: Any) -> list[list[tuple[float, float]]]:
    """The ``(wavelength_m, amplitude_mm)`` chunks that, with one speed each, form the batches.

    The sorted pairs are cut into chunks of at most ``study.batch_size``. A solver batch is
    ``(speed, chunk)``: it never spans two speeds, so adding a speed never changes an existing
    batch.
    """
    s = _study_section(study)
    size = int(s.get("batch_size", 16))
    if size < 1:
        raise ValueError(f"study.batch_size = {size}: must be >= 1")
    pairs = [
        (lam, a)
        for lam in _axis_values(s, "wavelengths_m")
        for a in _axis_values(s, "amplitudes_mm")
    ]
    return [pairs[i : i + size] for i in range(0, len(pairs), size)]


def chunk_cases(speed_kmh: float, chunk: Sequence[tuple[float, float]]) -> list[Case]:
    """The cases of batch ``(speed_kmh, chunk)``."""
    return [Case(float(speed_kmh), float(lam), float(a)) for lam, a in chunk]


# --------------------------------------------------------------------------------------------
# Config subtrees and running cases
def physics_config(config: Any) -> dict[str, Any]:
    """The config sections one case depends on (:data:`PHYSICS_SECTIONS`), as a plain dict.

    This is what a solver job receives as Snakemake ``params``: a changed physical value
    reruns every case, a changed ``study`` section reruns none of the existing ones.
    """
    data = config.to_dict() if hasattr(config, "to_dict") else dict(config)
    missing = [name for name in PHYSICS_SECTIONS if name not in data]
    if missing:
        raise KeyError(f"config lacks section(s) {', '.join(missing)}")
    return {name: _plain(data[name]) for name in PHYSICS_SECTIONS}


def _plain(obj: Any) -> Any:
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    return obj


def config_from_physics(physics: Mapping[str, Any]) -> Config:
    """A validated :class:`hsrdyna.Config` from the physics sections (study takes defaults)."""
    from .config import config_from_dict

    return config_from_dict(_plain(physics))


def run_cases(
    config: Any,
    cases: Iterable[Case],
    paths: Iterable[str | Path] | None = None,
    results: str | Path = "results",
    skip_existing: bool = False,
) -> list[Path]:
    """Solve cases one after the other and write one NetCDF file per case.

    Each file is written atomically (:func:`hsrdyna.results.write_netcdf`: temporary file and
    rename), so an interrupted batch leaves only complete files behind.

    Parameters
    ----------
    config : Config or mapping
        The configuration, or just its physics sections (:func:`physics_config`).
    cases : iterable of Case
        What to solve, in this order.
    paths : iterable of path, optional
        Output file of each case; default ``case.path(results)``.
    results : path
        Results directory for the default paths.
    skip_existing : bool
        Leave cases whose file already exists alone (the CLI's ``--missing``).

    Returns
    -------
    list of Path
        The files written.
    """
    import hsrdyna

    from .results import write_netcdf

    cfg = config if hasattr(config, "to_dict") else config_from_physics(config)
    cases = list(cases)
    out_paths = [Path(p) for p in paths] if paths is not None else [c.path(results) for c in cases]
    if len(out_paths) != len(cases):
        raise ValueError(f"{len(cases)} cases but {len(out_paths)} output paths")
    written = []
    for i, (case, path) in enumerate(zip(cases, out_paths, strict=True), start=1):
        if skip_existing and path.exists():
            log.info("[%d/%d] %s: %s exists, skipped", i, len(cases), case.label(), path)
            continue
        start = time.perf_counter()
        ds = hsrdyna.simulate(cfg, **case.kwargs)
        path.parent.mkdir(parents=True, exist_ok=True)
        write_netcdf(ds, path)
        daf = ", ".join(f"{float(x):.4f}" for x in np.asarray(ds["daf"].values))
        log.info(
            "[%d/%d] %s: DAF %s, %.2f s -> %s",
            i,
            len(cases),
            case.label(),
            daf,
            time.perf_counter() - start,
            path,
        )
        written.append(path)
    return written


def open_case(path: str | Path) -> xr.Dataset:
    """Open a case file with xarray and load it into memory (the file is closed again)."""
    import xarray as xr

    with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:
        return ds.load()


# --------------------------------------------------------------------------------------------
# The DAF table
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
    """The study table: one row per case and wheel (MODEL.md section 6).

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


def write_daf_table(
    df: pd.DataFrame, parquet: str | Path | None = None, csv: str | Path | None = None
) -> None:
    """Write the study table as Parquet (units as field metadata) and/or CSV.

    Both files are written to a temporary name and renamed, so a reader never sees half a
    table.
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
        meta[b"hsrdyna"] = b"study table, one row per case and wheel (MODEL.md section 6)"
        table = pa.Table.from_arrays(table.columns, schema=pa.schema(fields, metadata=meta))
        _atomic(Path(parquet), lambda tmp: pq.write_table(table, tmp))
    if csv is not None:
        _atomic(Path(csv), lambda tmp: df.to_csv(tmp, index=False, float_format="%.10g"))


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


def _atomic(path: Path, write: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        write(tmp)
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


# --------------------------------------------------------------------------------------------
# Headline numbers
def nearest(values: Iterable[float], target: float) -> float:
    """The value of ``values`` closest to ``target`` (ties: the smaller)."""
    vals = sorted({float(v) for v in values})
    if not vals:
        raise ValueError("no values")
    return min(vals, key=lambda v: (abs(v - target), v))


#: The paper's base case (MODEL.md section 6, Fig. 4): V = 200 km/h, λ = 1 m, a = 0.5 mm.
BASE_CASE = Case(200.0, 1.0, 0.5)


def base_case(study: Any, target: Case = BASE_CASE) -> Case:
    """The grid case nearest to ``target`` axis by axis (the base case itself if in the grid)."""
    s = _study_section(study)
    return Case(
        nearest(s["speeds_kmh"], target.speed_kmh),
        nearest(s["wavelengths_m"], target.wavelength_m),
        nearest(s["amplitudes_mm"], target.amplitude_mm),
    )


def _wheel_offsets(ds: xr.Dataset) -> np.ndarray:
    """Wheel offsets from the car centre [m] (MODEL.md section 2), from the case file."""
    from .config import read_yaml

    if "wheel_offset" in ds.variables:
        return np.asarray(ds["wheel_offset"].values, dtype=float)

    veh = read_yaml(ds.attrs["config"])["vehicle"]
    lc, lt = float(veh["bogie_half_distance"]), float(veh["wheelbase_half"])
    return np.array([lc + lt, lc - lt, -lc + lt, -lc - lt])


def wheel_track_frequency(
    ds: xr.Dataset, wheel: int = 1, band_hz: tuple[float, float] = (20.0, 300.0)
) -> float | None:
    """Estimate the wheel-on-track resonance [Hz] from a case's free vibration.

    After the wheels of the front bogie have left the rough zone, the leading wheel vibrates
    freely on the rail; the peak of the amplitude spectrum of its contact force within
    ``band_hz`` (above the car body and bogie modes) is the damped wheel-on-track natural
    frequency.

    Parameters
    ----------
    ds : xarray.Dataset
        A case (layout of :func:`hsrdyna.simulate`).
    wheel : int
        Wheel whose force is analysed (1 or 2: a front-bogie wheel).
    band_hz : (float, float)
        Frequency band searched [Hz].

    Returns
    -------
    float or None
        The frequency [Hz], or None when the free-vibration record is too short.
    """
    from .config import read_yaml

    if "rough_zone_end_m" in ds.attrs:  # the zone the case ran (hsrdyna.results)
        rough_end = float(ds.attrs["rough_zone_end_m"])
    else:
        cfg = read_yaml(ds.attrs["config"])
        rough_end = float(cfg["irregularity"]["rough_start"]) + float(
            cfg["irregularity"]["rough_length"]
        )
    offsets = _wheel_offsets(ds)
    speed = float(ds.attrs["speed_kmh"]) / 3.6
    t = np.asarray(ds["time"].values, dtype=float)
    # both wheels of the front bogie 1 m past the rough zone
    t_free = (rough_end + 1.0 - min(offsets[0], offsets[1])) / speed
    sel = t >= t_free
    if sel.sum() < 32:
        return None
    f = np.asarray(ds["contact_force"].sel(wheel=wheel).values, dtype=float)[sel]
    dt = float(np.median(np.diff(t[sel])))
    f = f - f.mean()
    n = int(2 ** math.ceil(math.log2(16 * f.size)))
    spec = np.abs(np.fft.rfft(f * np.hanning(f.size), n))
    freq = np.fft.rfftfreq(n, dt)
    band = (freq >= band_hz[0]) & (freq <= band_hz[1])
    if not band.any() or spec[band].max() <= 0:
        return None
    return float(freq[band][np.argmax(spec[band])])


def resonant_speeds(df: pd.DataFrame, amplitude_mm: float = 0.5, wheel: int = 1) -> pd.DataFrame:
    """Speed of the largest DAF for each wavelength.

    Parameters
    ----------
    df : pandas.DataFrame
        The study table (:func:`daf_table`).
    amplitude_mm : float
        Amplitude [mm] (the nearest in the table is used).
    wheel : int
        Wheel (1 = front).

    Returns
    -------
    pandas.DataFrame
        Columns ``wavelength_m, amplitude_mm, resonant_speed_kmh, max_daf, at_range_edge``;
        the speed is the grid point of the largest DAF (no interpolation), and
        ``at_range_edge`` says the maximum lies at the lowest or highest speed of the grid
        (the true resonance may be outside it).
    """
    import pandas as pd

    a = nearest(df["amplitude_mm"], amplitude_mm)
    sub = df[(df["amplitude_mm"] == a) & (df["wheel"] == wheel)]
    vmin, vmax = df["speed_kmh"].min(), df["speed_kmh"].max()
    rows = []
    for lam, grp in sub.groupby("wavelength_m", sort=True):
        best = grp.loc[grp["daf"].idxmax()]
        v = float(best["speed_kmh"])
        rows.append(
            {
                "wavelength_m": float(lam),
                "amplitude_mm": a,
                "resonant_speed_kmh": v,
                "max_daf": float(best["daf"]),
                "at_range_edge": bool(len(grp) > 1 and v in (vmin, vmax)),
            }
        )
    return pd.DataFrame(rows)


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
    lines += [
        f"| wheel | DAF, a = {a_lo:g} mm | DAF, a = {a_hi:g} mm | relative increase |",
        "|---|---|---|---|",
    ]
    sel = df[(df["speed_kmh"] == v0) & (df["wavelength_m"] == lam0)]
    for wheel in sorted(sel["wheel"].unique()):
        w = sel[sel["wheel"] == wheel]
        d_lo = float(w.loc[w["amplitude_mm"] == a_lo, "daf"].iloc[0])
        d_hi = float(w.loc[w["amplitude_mm"] == a_hi, "daf"].iloc[0])
        lines.append(f"| {wheel} | {d_lo:.3f} | {d_hi:.3f} | {_pct(d_hi, d_lo)} |")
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
        source = "stated (MODEL.md section 8: about 55 Hz), no estimate from the data"
    res = resonant_speeds(df, amplitude_mm=0.5, wheel=1)
    a_res = float(res["amplitude_mm"].iloc[0]) if len(res) else 0.5
    lines += [
        f"## Resonant speeds (front wheel, a = {a_res:g} mm)",
        "",
        f"Wheel-on-track resonance f = {frequency_hz:.1f} Hz ({source}).",
        "",
        "| λ [m] | speed of max DAF [km/h] | max DAF | f·λ [km/h] | V/λ at max DAF [Hz] |",
        "|---|---|---|---|---|",
    ]
    for row in res.itertuples():
        edge = " (range edge)" if row.at_range_edge else ""
        lines.append(
            f"| {row.wavelength_m:g} | {row.resonant_speed_kmh:g}{edge} | {row.max_daf:.3f} | "
            f"{3.6 * frequency_hz * row.wavelength_m:.0f} | "
            f"{row.resonant_speed_kmh / 3.6 / row.wavelength_m:.1f} |"
        )
    spacing = np.diff(speeds)
    if spacing.size:
        lines += ["", f"Speeds are grid points (spacing {spacing.min():g} km/h), not interpolated."]
    if base_ds is not None:
        lines += _step_note(base_ds, lams, a_res)
    return "\n".join(lines) + "\n"


def rough_zone_step_mm(rough_length_m: float, wavelength_m: float, amplitude_mm: float) -> float:
    """Height of the step [mm] where the sinusoidal rough zone ends (MODEL.md eq. 10).

    ``eta`` is ``a sin(2π (x - x_r0)/λ)`` inside the zone and zero after it, so unless the
    zone holds a whole number of wavelengths the rail surface jumps by
    ``a |sin(2π L_r/λ)|`` at ``x_r0 + L_r``; the wheels hit that step.
    """
    return abs(amplitude_mm * math.sin(2.0 * math.pi * rough_length_m / wavelength_m))


def _step_note(base_ds: xr.Dataset, lams: Sequence[float], amplitude_mm: float) -> list[str]:
    from .config import read_yaml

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


# --------------------------------------------------------------------------------------------
# Reproducibility
def repro_cases(study: Any, n: int | None = None) -> list[Case]:
    """The deterministic sample of cases the reproducibility check recomputes.

    ``n`` cases (default ``study.repro_sample``) spread evenly over the sorted grid, first and
    last case included; all cases if ``n`` is at least the grid size.
    """
    grid = study_grid(study)
    if n is None:
        n = int(_study_section(study).get("repro_sample", 4))
    if n >= len(grid):
        return grid
    idx = np.unique(np.round(np.linspace(0, len(grid) - 1, max(n, 1))).astype(int))
    return [grid[i] for i in idx]


def _bits(values: np.ndarray) -> bytes:
    return np.ascontiguousarray(values).tobytes()


def compare_datasets(reference: xr.Dataset, other: xr.Dataset) -> list[str]:
    """Bitwise comparison of every data variable and coordinate of two case datasets.

    Global attributes are ignored (run metadata lives there); dtypes, dimensions, shapes and
    every bit of the values must agree (NaN equals NaN bitwise).

    Returns
    -------
    list of str
        One message per differing variable; empty when identical.
    """
    diffs = []
    names = sorted(set(reference.variables) | set(other.variables))
    for name in names:
        if name not in reference.variables or name not in other.variables:
            where = "recomputed" if name not in other.variables else "study"
            diffs.append(f"{name}: missing from the {where} file")
            continue
        a, b = reference.variables[name], other.variables[name]
        if a.dims != b.dims or a.shape != b.shape or a.dtype != b.dtype:
            diffs.append(
                f"{name}: layout differs: {a.dims} {a.shape} {a.dtype} vs "
                f"{b.dims} {b.shape} {b.dtype}"
            )
            continue
        va, vb = np.asarray(a.values), np.asarray(b.values)
        if _bits(va) != _bits(vb):
            if va.dtype.kind in "fc":
                neq = ~((va == vb) | (np.isnan(va) & np.isnan(vb)))
                worst = np.nanmax(np.abs(va - vb)) if neq.any() else 0.0
                diffs.append(
                    f"{name}: {int(neq.sum())} of {va.size} values differ "
                    f"(max |difference| {worst:.3e})"
                )
            else:
                diffs.append(f"{name}: {int((va != vb).sum())} of {va.size} values differ")
    return diffs


def _timestamp_variables(ds: xr.Dataset) -> list[str]:
    return [n for n, v in ds.variables.items() if np.asarray(v.values).dtype.kind in "Mm"]


def repro_check(pairs: Iterable[tuple[str | Path, str | Path]]) -> list[str]:
    """Compare recomputed case files with the study's, bitwise.

    Parameters
    ----------
    pairs : iterable of (path, path)
        ``(study file, recomputed file)`` per case.

    Returns
    -------
    list of str
        Report lines (one per case).

    Raises
    ------
    ReproError
        Naming every case and variable that differs (after checking all pairs), or a
        variable holding wall-clock timestamps.
    """
    report, failures = [], []
    for study_path, repro_path in pairs:
        ref, new = open_case(study_path), open_case(repro_path)
        diffs = compare_datasets(ref, new)
        stamps = _timestamp_variables(ref)
        if stamps:
            diffs.append(f"holds timestamps in data variable(s) {', '.join(stamps)}")
        if diffs:
            failures += [f"{study_path}: {d}" for d in diffs]
            report.append(f"DIFFERENT {study_path} vs {repro_path}: " + "; ".join(diffs))
        else:
            report.append(
                f"identical {study_path} vs {repro_path} ({len(ref.variables)} variables)"
            )
    if failures:
        raise ReproError(
            "reproducibility check failed:\n  " + "\n  ".join(failures) + "\n" + "\n".join(report)
        )
    return report


# --------------------------------------------------------------------------------------------
# Command line
def _study_config(args: argparse.Namespace) -> Config:
    from .cli import config_from_args

    return config_from_args(args)


def _setup_logging() -> None:
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s: %(message)s")


def _cmd_grid(args: argparse.Namespace) -> int:
    cfg = _study_config(args)
    chunks = pair_chunks(cfg)
    for v in sorted(set(cfg.study.speeds_kmh)):
        for k, chunk in enumerate(chunks):
            for case in chunk_cases(v, chunk):
                status = "done" if case.path(args.results).exists() else "missing"
                print(
                    f"{case.path(args.results)}\tsolve_{k} speed_kmh={format_value('speed_kmh', v)}"
                    f"\t{status}"
                )
    return 0


def _cmd_solve(args: argparse.Namespace) -> int:
    _setup_logging()
    cfg = _study_config(args)
    cases = study_grid(cfg)
    if args.speed_kmh:
        wanted = {float(v) for v in args.speed_kmh}
        cases = [c for c in cases if c.speed_kmh in wanted]
    run_cases(cfg, cases, results=args.results, skip_existing=args.missing)
    return 0


def _grid_paths(cfg: Config, results: str | Path) -> list[Path]:
    paths = [c.path(results) for c in study_grid(cfg)]
    missing = [p for p in paths if not p.exists()]
    if missing:
        from .config import ConfigError

        raise ConfigError(
            f"{len(missing)} of {len(paths)} case files missing under {results} (first: "
            f"{missing[0]}); run `hsrdyna study-solve --missing` or `snakemake` first"
        )
    return paths


def _cmd_table(args: argparse.Namespace) -> int:
    cfg = _study_config(args)
    df = daf_table(_grid_paths(cfg, args.results))
    results = Path(args.results)
    write_daf_table(df, results / "daf.parquet", results / "daf.csv")
    print(f"wrote {results / 'daf.parquet'} and {results / 'daf.csv'} ({len(df)} rows)")
    return 0


def _cmd_summary(args: argparse.Namespace) -> int:
    cfg = _study_config(args)
    results = Path(args.results)
    df = read_daf_table(results / "daf.parquet")
    base = open_case(base_case(cfg).path(results))
    text = summary_markdown(df, base)
    _atomic(results / "summary.md", lambda tmp: tmp.write_text(text))
    print(text, end="")
    return 0


def _cmd_figures(args: argparse.Namespace) -> int:
    from . import figures

    cfg = _study_config(args)
    results = Path(args.results)
    written = figures.study_figures(
        read_daf_table(results / "daf.parquet"),
        open_case(base_case(cfg).path(results)),
        results / "figures",
    )
    for path in written:
        print(path)
    return 0


def _cmd_repro(args: argparse.Namespace) -> int:
    _setup_logging()
    cfg = _study_config(args)
    results = Path(args.results)
    cases = repro_cases(cfg, args.sample)
    repro_dir = results / "repro"
    # reverse order: a case must not depend on what the process solved before it
    run_cases(cfg, cases[::-1], results=repro_dir)
    try:
        lines = repro_check((c.path(results), c.path(repro_dir)) for c in cases)
    except ReproError as exc:
        print(exc)
        return 1
    print("\n".join(lines))
    return 0


def register_cli(subparsers: Any) -> None:
    """Add the study subcommands to the ``hsrdyna`` command line."""
    from .cli import add_config_arguments

    def add(name: str, func: Any, help_: str) -> argparse.ArgumentParser:
        p = subparsers.add_parser(name, help=help_, description=help_)
        add_config_arguments(p)
        p.add_argument(
            "--results", default="results", metavar="DIR", help="results directory (results)"
        )
        p.set_defaults(func=func)
        return p

    add("study-grid", _cmd_grid, "list the study's case files, their batch and whether done")
    p = add("study-solve", _cmd_solve, "solve study cases into one NetCDF file each")
    p.add_argument(
        "--speed-kmh", type=float, action="append", help="only this speed [km/h] (repeatable)"
    )
    p.add_argument("--missing", action="store_true", help="skip cases whose file exists")
    add("study-table", _cmd_table, "build results/daf.parquet and daf.csv from the case files")
    add("study-summary", _cmd_summary, "write results/summary.md from the study table")
    add("figures", _cmd_figures, "draw Figures 3-6 (PNG and PDF) under results/figures/")
    p = add(
        "repro-check",
        _cmd_repro,
        "recompute a sample of cases into results/repro/ and compare them bitwise",
    )
    p.add_argument(
        "--sample", type=int, default=None, help="number of cases (default study.repro_sample)"
    )
