"""The cases of a study: grid points, their file paths, batches, and what a case depends on.

The study is the grid ``study.speeds_kmh x study.wavelengths_m x study.amplitudes_mm`` of the
configuration, times every extra axis of ``study.axes`` (dotted config keys, each with a list
of values). Every grid point ("case") is one call of :func:`hsrdyna.simulate` with the study
config and the case's axis values applied, and one NetCDF file whose path states every axis
value readably (:func:`Case.path`)::

    results/cases/speed_kmh~200/wavelength_m~1.0/amplitude_mm~0.5.nc
    results/NAME/cases/vehicle.wheelset_mass~1500.0/speed_kmh~200/wavelength_m~1.0/amplitude_mm~0.5.nc

The extra axes come first, sorted by key, each as ``key~value`` with the value as the
resolved config holds it (:func:`format_value`), so the default study keeps its paths.

Batching
--------
A solver job costs about 1.3 s of process start and imports, so the workflow solves several
cases per job, at most ``study.batch_size`` of them. The cases that share the speed and every
extra-axis value outside the ``irregularity`` section (:func:`batch_key`: same speed, mesh,
time step and vehicle; only the excitation differs) stay together in one job, where they run
in one batched kernel; a job holds several such groups. Batches are formed from the cases
whose files are missing (:func:`batches`), so a finished case is never part of a batch again.

What a case depends on
----------------------
:data:`PHYSICS_SECTIONS` of the case's own config (:meth:`Case.config`), and nothing else:
:func:`physics_config` is what every case file records (attribute ``config``) and what
:mod:`hsrdyna.study.membership` compares a file against.

Units follow the axis names: speeds in km/h, wavelengths in m, amplitudes in mm; an extra
axis takes the unit of its config key (config/schema.yaml).
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hsrdyna.config.loader import GROUND_SECTIONS, Config, config_from_dict, physics_dict
from hsrdyna.config.loader import PHYSICS_SECTIONS as CONFIG_PHYSICS_SECTIONS
from hsrdyna.config.params import StudyParams
from hsrdyna.errors import ConfigError

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "AXES",
    "PHYSICS_SECTIONS",
    "WILDCARD_CONSTRAINTS",
    "CASE_PATTERN",
    "SPEED_PATTERN",
    "SEED_AXIS",
    "Case",
    "format_value",
    "parse_value",
    "case_path",
    "parse_case_path",
    "study_axes",
    "study_grid",
    "check_seed_axis",
    "batch_key",
    "batches",
    "pair_chunks",
    "chunk_cases",
    "physics_config",
    "case_physics",
    "config_from_physics",
    "case_steps",
    "check_cases",
    "open_case",
]

#: The paper's study axes, in the order they appear in a case path (units in the names).
AXES: tuple[str, str, str] = ("speed_kmh", "wavelength_m", "amplitude_mm")

#: Config sections a single case depends on (defined once, in :mod:`hsrdyna.config`).
PHYSICS_SECTIONS = CONFIG_PHYSICS_SECTIONS

_NUMBER = r"[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?"
#: Snakemake wildcard constraints of the case path (plain decimal numbers, no ``/``).
WILDCARD_CONSTRAINTS: dict[str, str] = {axis: _NUMBER for axis in AXES}

#: Case path of the paper's axes relative to the results directory (the extra axes of
#: ``study.axes``, if any, are folders ``key~value`` before ``speed_kmh~``).
CASE_PATTERN = (
    "cases/speed_kmh~{speed_kmh}/wavelength_m~{wavelength_m}/amplitude_mm~{amplitude_mm}.nc"
)

#: Case path of an irregularity kind other than sinusoidal (no wavelength, no amplitude): the
#: extra axes, then the speed, e.g. ``cases/irregularity.random.seed~3/speed_kmh~300.nc``.
SPEED_PATTERN = "cases/speed_kmh~{speed_kmh}.nc"

#: The axis of a random profile's seed: its values are independent tracks, and the study
#: tabulates the DAF statistics over them (:mod:`hsrdyna.study.seeds`).
SEED_AXIS = "irregularity.random.seed"

#: Section whose keys only change the excitation of a case; cases that differ only there
#: share a batch (same speed, mesh, time step and vehicle).
EXCITATION_SECTION = "irregularity"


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
    settings : tuple of (str, value)
        The values of the extra axes (``study.axes``): (dotted config key, value) pairs,
        sorted by key; empty for the paper's study.
    """

    speed_kmh: float
    wavelength_m: float | None
    amplitude_mm: float | None
    settings: tuple[tuple[str, Any], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "settings", tuple(sorted(tuple(self.settings))))
        if (self.wavelength_m is None) != (self.amplitude_mm is None):
            raise ValueError(
                "Case: wavelength_m and amplitude_mm are both set (a sinusoidal case) or both "
                "None (any other irregularity kind)"
            )

    @property
    def sinusoidal(self) -> bool:
        """Whether the case is a sinusoid's (it has a wavelength and an amplitude)."""
        return self.wavelength_m is not None

    @property
    def axes(self) -> tuple[str, ...]:
        """The paper's axes this case has: all three for a sinusoid, else the speed only."""
        return AXES if self.sinusoidal else AXES[:1]

    @property
    def wildcards(self) -> dict[str, str]:
        """The formatted paper-axis values, as they appear in the case path."""
        return {axis: format_value(axis, getattr(self, axis)) for axis in self.axes}

    @property
    def values(self) -> dict[str, Any]:
        """Every axis value of the case: the extra axes (dotted keys), then the paper's."""
        return {**dict(self.settings), **{axis: getattr(self, axis) for axis in self.axes}}

    @property
    def kwargs(self) -> dict[str, float]:
        """Keyword arguments of :func:`hsrdyna.simulate` for this case (no wavelength and
        amplitude for an irregularity kind other than sinusoidal)."""
        return {axis: float(getattr(self, axis)) for axis in self.axes}

    @property
    def overrides(self) -> dict[str, Any]:
        """The dotted-key config overrides of the extra axes."""
        return dict(self.settings)

    def config(self, cfg: Config) -> Config:
        """The case's own configuration: ``cfg`` with the extra-axis values applied."""
        return cfg.replace(self.overrides) if self.settings else cfg

    def path(self, results: str | Path = "results") -> Path:
        """Path of the case file under the results directory ``results``."""
        folders = [f"{key}~{format_value(key, value)}" for key, value in self.settings]
        pattern = (CASE_PATTERN if self.sinusoidal else SPEED_PATTERN).format(**self.wildcards)
        return Path(results).joinpath("cases", *folders, pattern.removeprefix("cases/"))

    @property
    def file_label(self) -> str:
        """File-name label of a sinusoidal case, e.g. ``V200_L1_A0.5`` (the verification
        studies' tables and rules)."""
        return f"V{self.speed_kmh:g}_L{self.wavelength_m:g}_A{self.amplitude_mm:g}"

    def label(self) -> str:
        """Human-readable label, e.g. ``V = 200 km/h, λ = 1.0 m, a = 0.5 mm``."""
        w = self.wildcards
        extra = "".join(f", {k} = {format_value(k, v)}" for k, v in self.settings)
        if not self.sinusoidal:
            return f"V = {w['speed_kmh']} km/h" + extra
        return (
            f"V = {w['speed_kmh']} km/h, λ = {w['wavelength_m']} m, a = {w['amplitude_mm']} mm"
            + extra
        )


_TEXT_VALUE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.+-]*$")


def format_value(axis: str, value: Any) -> str:
    """Canonical text of a study-axis value in a path.

    Paper axes: speeds that are whole numbers are written without decimals (``200``);
    wavelengths and amplitudes always carry a decimal point (``1.0``, ``0.25``). Extra axes
    (dotted config keys): floats as their shortest round-trip text (``2003.0``, ``6e+07``),
    integers without a point (``3``), booleans ``true``/``false``, text as it is (letters,
    digits, ``_ . + -``). Every text reads back to the same value (:func:`parse_value`).

    Parameters
    ----------
    axis : str
        One of :data:`AXES` or a dotted config key.
    value : float, int, bool or str
        The value in the axis' unit.
    """
    if axis not in AXES:
        if "." not in axis:
            raise ValueError(f"unknown study axis {axis!r}; known: {', '.join(AXES)}")
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, int):
            return str(value)
        if isinstance(value, float):
            if not math.isfinite(value):
                raise ValueError(f"{axis} = {value!r}: must be a finite number")
            return repr(value)
        if isinstance(value, str) and _TEXT_VALUE.match(value) and value not in _WORDS:
            return value
        raise ValueError(
            f"{axis} = {value!r}: an axis value must be a number, true/false or a word of "
            "letters, digits and _ . + - (it names a folder)"
        )
    x = float(value)
    if not math.isfinite(x) or x < 0:
        raise ValueError(f"{axis} = {value!r}: must be a finite number >= 0")
    text = repr(x)
    if axis == "speed_kmh" and text.endswith(".0"):
        text = text[:-2]
    return text


_WORDS = {"true": True, "false": False}
_INT = re.compile(r"^-?[0-9]+$")


def parse_value(text: str) -> Any:
    """The value an extra-axis text of :func:`format_value` stands for."""
    if text in _WORDS:
        return _WORDS[text]
    if _INT.match(text):
        return int(text)
    try:
        return float(text)
    except ValueError:
        return text


def case_path(
    speed_kmh: float, wavelength_m: float, amplitude_mm: float, results: str | Path = "results"
) -> Path:
    """Path of the case file of one paper grid point (see :data:`CASE_PATTERN`)."""
    return Case(float(speed_kmh), float(wavelength_m), float(amplitude_mm)).path(results)


_PATH_RX = re.compile(
    r"(?:^|/)cases/(?P<settings>(?:[^/~]+~[^/]+/)*)"
    r"speed_kmh~(?P<speed_kmh>[^/]+)(?:/wavelength_m~(?P<wavelength_m>[^/]+)/"
    r"amplitude_mm~(?P<amplitude_mm>[^/]+))?\.nc$"
)


def parse_case_path(path: str | Path) -> Case:
    """The :class:`Case` encoded in a case file path.

    Raises
    ------
    ValueError
        If the path does not follow :meth:`Case.path` or a value is not in its canonical
        form (so that one case can never have two file names).
    """
    text = Path(path).as_posix()
    m = _PATH_RX.search(text)
    if m is None:
        raise ValueError(
            f"{path}: not a case path (expected .../cases/[KEY~VALUE/...]"
            f"{CASE_PATTERN.removeprefix('cases/')} or .../cases/[KEY~VALUE/...]"
            f"{SPEED_PATTERN.removeprefix('cases/')})"
        )
    values: dict[str, Any] = {"wavelength_m": None, "amplitude_mm": None}
    for axis in AXES:
        raw = m.group(axis)
        if raw is None:
            continue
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
    settings = []
    for folder in filter(None, m.group("settings").split("/")):
        key, _, raw = folder.partition("~")
        value = parse_value(raw)
        if format_value(key, value) != raw:
            raise ValueError(f"{path}: {key} = {raw!r} is not canonical")
        settings.append((key, value))
    keys = [k for k, _ in settings]
    if keys != sorted(keys) or len(set(keys)) != len(keys):
        raise ValueError(f"{path}: the axis folders must be sorted by key, each key once")
    return Case(**values, settings=tuple(settings))


def _axis_values(values: Sequence[float], key: str) -> list[float]:
    out = sorted({float(v) for v in values})
    if not out:
        raise ValueError(f"study.{key} is empty")
    return out


def _resolved(cfg: Config, key: str) -> Any:
    from hsrdyna.config.loader import split_key

    node: Any = cfg.to_dict()
    for part in split_key(key):  # a list entry by its index: soil.layers[0].shear_wave_speed
        node = node[part]
    return node


def study_axes(cfg: Config) -> dict[str, list[Any]]:
    """The extra axes of ``study.axes``, each value validated and as the config resolves it.

    Each value is applied to the study config on its own (:meth:`Config.replace`), so a bad
    value is refused with the config's own message naming the key; the value kept is the
    resolved one (``2003`` for a float key becomes ``2003.0``), which names the case folder.

    Raises
    ------
    hsrdyna.ConfigError
        Naming ``study.axes.KEY`` and the value, for an unknown key, a value of the wrong type
        or out of range, or one that cannot name a folder.
    """
    axes: dict[str, list[Any]] = {}
    for key, values in sorted(cfg.study.axes.items()):
        if key.split(".")[0] not in PHYSICS_SECTIONS:
            raise ConfigError(
                f"config key 'study.axes.{key}': an axis must be a key of a physics section "
                f"({', '.join(PHYSICS_SECTIONS)})"
            )
        resolved = []
        for value in values:
            try:
                out = _resolved(cfg.replace({key: value}), key)
                format_value(key, out)
            except (ConfigError, ValueError) as exc:
                raise ConfigError(f"config key 'study.axes.{key}' = {value!r}: {exc}") from None
            if isinstance(out, list | dict) or out is None:
                raise ConfigError(
                    f"config key 'study.axes.{key}' = {value!r}: an axis value must be a "
                    "number, true/false or a word"
                )
            if out not in resolved:
                resolved.append(out)
        axes[key] = sorted(resolved)
    return axes


def _kind_of(cfg: Config, settings: tuple[tuple[str, Any], ...]) -> str:
    """The irregularity kind of the cases with extra-axis values ``settings``."""
    return str(dict(settings).get("irregularity.kind", cfg.irregularity.kind))


def check_seed_axis(cfg: Config, axes: Mapping[str, Sequence[Any]]) -> None:
    """Refuse a seed axis (:data:`SEED_AXIS`) on cases whose profile is not random.

    Raises
    ------
    hsrdyna.ConfigError
        Naming ``study.axes.irregularity.random.seed`` and the kind, if any case of the grid
        has ``irregularity.kind`` other than ``random`` (the seed would change nothing: every
        "track" would be the same).
    """
    if SEED_AXIS not in axes:
        return
    kinds = axes.get("irregularity.kind", [cfg.irregularity.kind])
    other = sorted({str(k) for k in kinds} - {"random"})
    if other:
        raise ConfigError(
            f"config key 'study.axes.{SEED_AXIS}': a seed axis needs irregularity.kind: random "
            f"(the seed names a random track), but the study has irregularity.kind = "
            f"{', '.join(other)}; set irregularity.kind: random or drop the seed axis"
        )


def study_grid(study: Config | StudyParams) -> list[Case]:
    """All cases of the study grid, sorted by extra-axis values, speed, wavelength, amplitude.

    A case whose irregularity kind (``irregularity.kind``, or its axis) is ``sinusoidal`` has
    the paper's three axes; any other kind has no wavelength and no amplitude (both None:
    ``study.wavelengths_m`` and ``study.amplitudes_mm`` are not used), so its grid is the
    extra axes times the speeds.

    Parameters
    ----------
    study : Config or StudyParams
        The configuration (needed when ``study.axes`` is set, to validate and resolve the
        axis values), or its ``study`` section. Duplicated axis values count once.

    Raises
    ------
    hsrdyna.ConfigError
        For a bad axis value (:func:`study_axes`) or a seed axis on a profile that is not
        random (:func:`check_seed_axis`).
    """
    params = study.study if isinstance(study, Config) else study
    if params.axes and not isinstance(study, Config):
        raise TypeError("study_grid: a study with study.axes needs the whole Config")
    _check_grid_size(study, params, dict(params.axes or {}))  # before any axis is resolved
    axes = study_axes(study) if isinstance(study, Config) else {}
    if isinstance(study, Config):
        check_seed_axis(study, axes)
    combos = [tuple(zip(axes, combo, strict=True)) for combo in itertools.product(*axes.values())]
    speeds = _axis_values(params.speeds_kmh, "speeds_kmh")
    out = []
    for settings in combos:
        if isinstance(study, Config) and _kind_of(study, settings) != "sinusoidal":
            out.extend(Case(v, None, None, settings) for v in speeds)
            continue
        out.extend(
            Case(v, lam, a, settings)
            for v in speeds
            for lam in _axis_values(params.wavelengths_m, "wavelengths_m")
            for a in _axis_values(params.amplitudes_mm, "amplitudes_mm")
        )
    return out


#: Most cases one study may hold (each is a file and a job share; at 0.1-1 s a case, 100 000
#: cases are 3-30 hours on 2 cores): a larger grid is refused before it is planned.
MAX_STUDY_CASES = 100_000


def _check_grid_size(study: Config | StudyParams, params: StudyParams, axes: Mapping) -> None:
    """Refuse, from the axis lengths alone (nothing is enumerated or resolved), a grid of
    more than :data:`MAX_STUDY_CASES` cases (repeated values count each time here)."""
    n = len(set(params.speeds_kmh)) * math.prod(len(v) for v in axes.values())
    sinusoid = len(set(params.wavelengths_m)) * len(set(params.amplitudes_mm))
    kinds = axes.get("irregularity.kind")
    kind = study.irregularity.kind if isinstance(study, Config) else "sinusoidal"
    if kinds is not None and "sinusoidal" in kinds or kinds is None and kind == "sinusoidal":
        n *= max(1, sinusoid)  # an upper bound when a kind axis mixes kinds
    if n > MAX_STUDY_CASES:
        sizes = [f"{len(set(params.speeds_kmh))} speeds"]
        if kinds is not None and "sinusoidal" in kinds or kinds is None and kind == "sinusoidal":
            sizes += [
                f"{len(set(params.wavelengths_m))} wavelengths",
                f"{len(set(params.amplitudes_mm))} amplitudes",
            ]
        sizes += [f"{len(v)} values of {k}" for k, v in axes.items()]
        raise ConfigError(
            f"the study grid has {n:,} cases ({' x '.join(sizes)}), more than "
            f"{MAX_STUDY_CASES:,} (one file and job share each); use fewer values, or split "
            "it into several studies (study.name)"
        )


def batch_key(case: Case) -> tuple:
    """What the cases of one kernel group share (kept together in one batch, run in one
    batched kernel call): the speed and every extra-axis value outside the ``irregularity``
    section (so the same mesh, time step and vehicle)."""
    shared = tuple((k, v) for k, v in case.settings if k.split(".")[0] != EXCITATION_SECTION)
    return (shared, case.speed_kmh)


def batches(cases: Iterable[Case], batch_size: int) -> list[list[Case]]:
    """Cut ``cases`` into solver batches of at most ``batch_size`` cases, in grid order.

    The cases of one :func:`batch_key` (one speed: they run together in the batched kernel)
    stay together, cut into pieces of at most ``batch_size``; whole pieces are then packed
    into a batch while they fit, so that one job solves several speeds and its process start
    and imports are paid once. The workflow passes only the cases whose files are missing, so
    a finished case is never recomputed because a neighbour was added, failed or was deleted.
    """
    size = int(batch_size)
    if size < 1:
        raise ValueError(f"study.batch_size = {size}: must be >= 1")
    groups: dict[tuple, list[Case]] = {}
    for case in cases:
        groups.setdefault(batch_key(case), []).append(case)
    out: list[list[Case]] = []
    current: list[Case] = []
    for group in groups.values():
        for piece in (group[i : i + size] for i in range(0, len(group), size)):
            if current and len(current) + len(piece) > size:
                out.append(current)
                current = []
            current = current + piece
    if current:
        out.append(current)
    return out


def pair_chunks(study: StudyParams) -> list[list[tuple[float, float]]]:
    """The ``(wavelength_m, amplitude_mm)`` chunks that, with one speed each, form the pieces
    of the full paper grid that :func:`batches` packs into jobs (when no case is done yet).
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
    """The config one case depends on (:func:`hsrdyna.config.loader.physics_dict`), as plain
    data.

    This is what every case file records (attribute ``config``) and what a solver job
    receives as Snakemake ``params``.
    """
    return physics_dict(cfg.to_dict())


def case_physics(cfg: Config, case: Case) -> dict[str, Any]:
    """What one case depends on: :func:`physics_config` of the case's own config (the study
    config with the case's extra-axis values applied)."""
    return physics_config(case.config(cfg))


def config_from_physics(physics: Mapping[str, Any]) -> Config:
    """A validated :class:`~hsrdyna.config.loader.Config` from :func:`physics_config` data.

    The ``study`` section takes its defaults (a case does not depend on it), and so do the
    soil and ground sections when they are left out (a case without receivers).

    Raises
    ------
    hsrdyna.ConfigError
        If a section is missing or a value is invalid.
    """
    # the soil and ground sections are recorded only by a case with receivers
    # (hsrdyna.config.loader.physics_dict): without them they take their defaults
    missing = [
        name for name in PHYSICS_SECTIONS if name not in physics and name not in GROUND_SECTIONS
    ]
    extra = sorted(set(physics) - set(PHYSICS_SECTIONS))
    if missing or extra:
        raise ConfigError(
            f"physics config: sections must be exactly {', '.join(PHYSICS_SECTIONS)} "
            f"(missing: {', '.join(missing) or 'none'}; extra: {', '.join(extra) or 'none'})"
        )
    return config_from_dict(physics)


def case_steps(cfg: Config, case: Case) -> int:
    """Newmark steps of one case, as the solver will run it
    (:func:`hsrdyna.model.build.run_length`).

    Cheap (no matrices are built), for planning job resources.
    """
    from hsrdyna.model.build import run_length

    return run_length(case.config(cfg), case.speed_kmh, case.wavelength_m, case.amplitude_mm)[1]


def check_cases(cfg: Config, cases: Iterable[Case]) -> dict[Case, int]:
    """Check every case with the model's own validation before anything runs.

    Each case goes through :func:`hsrdyna.model.build.check_model` (what :func:`build_model` checks
    first, without building matrices), with its own config.

    Returns
    -------
    dict
        The Newmark steps of each case (:func:`case_steps`), for the job resources.

    Raises
    ------
    hsrdyna.ConfigError
        Naming the case (its label) and the model's message, which names the key.
    """
    from hsrdyna.model.build import check_model

    configs: dict[tuple, Config] = {}
    steps = {}
    for case in cases:
        case_cfg = configs.get(case.settings)
        if case_cfg is None:
            case_cfg = configs[case.settings] = case.config(cfg)
        try:
            checked = check_model(
                case_cfg, case.speed_kmh, case.wavelength_m, case.amplitude_mm, warn=False
            )
        except ConfigError as exc:
            raise ConfigError(f"study case {case.label()}: {exc}") from None
        steps[case] = checked.n_steps
    return steps


def open_case(path: str | Path) -> xr.Dataset:
    """Open a case file with xarray and load it into memory (the file is closed again)."""
    import xarray as xr

    with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:
        return ds.load()
