"""The cases of a study: grid points, their file paths, batches, and what a case depends on.

The study is the grid ``study.speeds_kmh x study.wavelengths_m x study.amplitudes_mm`` of the
configuration. Every grid point ("case") is one call of :func:`hsrdyna.simulate` and one NetCDF
file whose path states its parameters readably (:data:`CASE_PATTERN`)::

    results/cases/speed_kmh~200/wavelength_m~1.0/amplitude_mm~0.5.nc

Batching
--------
A solver job costs about 1 s of process start and imports, so the workflow solves several cases
per job. A batch is **one speed** and a chunk of at most ``study.batch_size`` of the sorted
``(wavelength, amplitude)`` pairs. Batch membership depends only on the wavelengths and
amplitudes, never on the list of speeds: adding a speed adds new batches and leaves every
existing batch (and its files) untouched.

What a case depends on
----------------------
:data:`PHYSICS_SECTIONS`, and nothing else: :func:`physics_config` is what a solver job
receives (Snakemake ``params``) and what every case file records; :func:`config_from_physics`
turns it back into the :class:`~hsrdyna.config.Config` the runner solves with.

Units follow the axis names: speeds in km/h, wavelengths in m, amplitudes in mm.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..config import Config, ConfigError, StudyParams, config_from_dict

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "AXES",
    "PHYSICS_SECTIONS",
    "WILDCARD_CONSTRAINTS",
    "CASE_PATTERN",
    "Case",
    "format_value",
    "case_path",
    "parse_case_path",
    "study_grid",
    "pair_chunks",
    "chunk_cases",
    "physics_config",
    "config_from_physics",
    "case_steps",
    "open_case",
]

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
    "train",
)

_NUMBER = r"[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?"
#: Snakemake wildcard constraints of the case path (plain decimal numbers, no ``/``).
WILDCARD_CONSTRAINTS: dict[str, str] = {axis: _NUMBER for axis in AXES}

#: Case path relative to the results directory, with one ``{axis}`` field per study axis.
CASE_PATTERN = (
    "cases/speed_kmh~{speed_kmh}/wavelength_m~{wavelength_m}/amplitude_mm~{amplitude_mm}.nc"
)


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


def _axis_values(values: Sequence[float], key: str) -> list[float]:
    out = sorted({float(v) for v in values})
    if not out:
        raise ValueError(f"study.{key} is empty")
    return out


def study_grid(study: StudyParams) -> list[Case]:
    """All cases of the study grid, sorted by speed, wavelength, amplitude.

    Parameters
    ----------
    study : StudyParams
        The ``study`` section (``cfg.study``). Duplicated axis values count once.
    """
    return [
        Case(v, lam, a)
        for v in _axis_values(study.speeds_kmh, "speeds_kmh")
        for lam in _axis_values(study.wavelengths_m, "wavelengths_m")
        for a in _axis_values(study.amplitudes_mm, "amplitudes_mm")
    ]


def pair_chunks(study: StudyParams) -> list[list[tuple[float, float]]]:
    """The ``(wavelength_m, amplitude_mm)`` chunks that, with one speed each, form the batches.

    The sorted pairs are cut into chunks of at most ``study.batch_size``. A solver batch is
    ``(speed, chunk)``: it never spans two speeds, so adding a speed never changes an existing
    batch.
    """
    size = int(study.batch_size)
    if size < 1:
        raise ValueError(f"study.batch_size = {size}: must be >= 1")
    pairs = [
        (lam, a)
        for lam in _axis_values(study.wavelengths_m, "wavelengths_m")
        for a in _axis_values(study.amplitudes_mm, "amplitudes_mm")
    ]
    return [pairs[i : i + size] for i in range(0, len(pairs), size)]


def chunk_cases(speed_kmh: float, chunk: Sequence[tuple[float, float]]) -> list[Case]:
    """The cases of batch ``(speed_kmh, chunk)``."""
    return [Case(float(speed_kmh), float(lam), float(a)) for lam, a in chunk]


def physics_config(cfg: Config) -> dict[str, Any]:
    """The config sections one case depends on (:data:`PHYSICS_SECTIONS`), as plain data.

    This is what a solver job receives as Snakemake ``params``: a changed physical value
    reruns every case, a changed ``study`` section reruns none of the existing ones.
    """
    data = cfg.to_dict()
    return {name: data[name] for name in PHYSICS_SECTIONS}


def config_from_physics(physics: Mapping[str, Any]) -> Config:
    """A validated :class:`~hsrdyna.config.Config` from :func:`physics_config` data.

    The ``study`` section takes its defaults (a case does not depend on it).

    Raises
    ------
    hsrdyna.ConfigError
        If a section is missing or a value is invalid.
    """
    missing = [name for name in PHYSICS_SECTIONS if name not in physics]
    extra = sorted(set(physics) - set(PHYSICS_SECTIONS))
    if missing or extra:
        raise ConfigError(
            f"physics config: sections must be exactly {', '.join(PHYSICS_SECTIONS)} "
            f"(missing: {', '.join(missing) or 'none'}; extra: {', '.join(extra) or 'none'})"
        )
    return config_from_dict(physics)


def case_steps(cfg: Config, case: Case) -> int:
    """Newmark steps of one case, as the solver will run it (:func:`hsrdyna.model.run_length`).

    Cheap (no matrices are built), for planning job resources.
    """
    from ..model import run_length

    return run_length(cfg, case.speed_kmh, case.wavelength_m, case.amplitude_mm)[1]


def open_case(path: str | Path) -> xr.Dataset:
    """Open a case file with xarray and load it into memory (the file is closed again)."""
    import xarray as xr

    with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:
        return ds.load()
