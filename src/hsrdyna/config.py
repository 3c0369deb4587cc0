"""Configuration: YAML file -> validated, frozen parameter dataclasses.

The JSON schema ``schema.yaml`` shipped in this package (``config/schema.yaml`` is a link to
it) is the one source of truth for key names, types, allowed ranges, units and defaults.
``load_config(None)`` returns the schema defaults, which are the docs/model.md §8 values.

Every value is SI unless its key name says otherwise (``speeds_kmh``, ``wavelengths_m``,
``amplitudes_mm``). Vehicle values are the published full-vehicle values; the half model in
:mod:`hsrdyna.vehicle` halves them.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, fields
from functools import cache, lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml
from ruamel.yaml import YAML
from ruamel.yaml.constructor import DuplicateKeyError
from ruamel.yaml.error import YAMLError

__all__ = [
    "Config",
    "PHYSICS_SECTIONS",
    "ConfigError",
    "DEFECT_PARAMS",
    "DipParams",
    "DippedJointParams",
    "ProfileIrregularityParams",
    "RandomIrregularityParams",
    "WheelFlatParams",
    "ConfigTypeError",
    "load_config",
    "read_yaml",
    "dump_yaml",
    "config_from_dict",
    "default_config_dict",
    "schema",
    "SCHEMA_PATH",
    "TrainParams",
]

SCHEMA_PATH = Path(str(resources.files("hsrdyna") / "schema.yaml"))


class ConfigError(ValueError):
    """A configuration value is unknown, of the wrong type, out of range or inconsistent."""


class ConfigTypeError(ConfigError, TypeError):
    """A Python argument of the wrong type (a list for a mapping, a bool or str for a number).

    Both a :class:`ConfigError` (the command line exits 2) and a ``TypeError``.
    """


# --------------------------------------------------------------------------------------------
# YAML: every config, in the package, the command line and the workflow, is read as YAML 1.2
# (ruamel.yaml) with duplicate keys refused. YAML 1.1 (PyYAML, Snakemake's --configfile) reads
# ``010`` as 8, ``1:30`` as 90 and ``1.34e6`` as a string; YAML 1.2 reads 10, the string
# "1:30" (which validation then refuses) and a float.
def _yaml12() -> YAML:
    reader = YAML(typ="safe", pure=True)
    reader.version = (1, 2)
    reader.allow_duplicate_keys = False
    return reader


def _dotted_key_at(text: str, line: int, key: str) -> str:
    """The dotted path of block-style ``key`` on 0-based ``line`` (``key`` if not found)."""
    lines = text.splitlines()
    if not 0 <= line < len(lines):
        return key
    indent = len(lines[line]) - len(lines[line].lstrip())
    path = [key]
    for above in reversed(lines[:line]):
        stripped = above.lstrip()
        depth = len(above) - len(stripped)
        if stripped and not stripped.startswith("#") and depth < indent and ":" in stripped:
            path.insert(0, stripped.split(":", 1)[0].strip().strip("'\""))
            indent = depth
            if depth == 0:
                break
    return ".".join(path)


def _yaml_message(exc: YAMLError, text: str = "") -> str:
    problem = getattr(exc, "problem", None)
    mark = getattr(exc, "problem_mark", None)
    if isinstance(exc, DuplicateKeyError) and problem:
        key = problem.split('"')[1] if problem.count('"') >= 2 else problem
        if mark is not None:
            key = _dotted_key_at(text, mark.line, key)
        first = getattr(exc, "context_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        start = f" (in the mapping that starts at line {first.line + 1})" if first else ""
        return f"duplicate key '{key}'{where}{start}: each key may appear only once"
    if problem and mark is not None:
        return f"{problem} at line {mark.line + 1}, column {mark.column + 1}"
    return str(exc).split("\n\nTo suppress")[0]


def _decode(raw: bytes, name: str) -> str:
    if b"\x00" in raw:
        raise ConfigError(f"{name} is a binary file, not YAML text (it contains NUL bytes)")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{name} is not UTF-8 text: byte 0x{raw[exc.start]:02x} at offset {exc.start} "
            "cannot be decoded; save the file as UTF-8"
        ) from None


def read_yaml(source: str | bytes | os.PathLike[str], *, name: str | None = None) -> Any:
    """Parse YAML 1.2, refusing duplicate keys: the one reader of every hsrdyna config.

    Parameters
    ----------
    source : str, bytes or path-like
        A ``str`` is YAML *text*; ``bytes`` are UTF-8 YAML text; a path-like (``pathlib.Path``)
        names a file to read.
    name : str, optional
        How to name the source in messages (default: the file's path, or ``"YAML text"``).

    Returns
    -------
    Any
        Plain data: dict, list, str, int, float, bool or None. Under YAML 1.2, ``010`` is 10,
        ``1.34e6`` is a float, ``1:30`` and ``yes`` are strings.

    Raises
    ------
    ConfigError
        For a missing or unreadable file, a binary or non-UTF-8 file, invalid YAML or a
        duplicated key (the message gives the key and the line).
    """
    if isinstance(source, os.PathLike):
        path = Path(source)
        name = name or f"config file {path}"
        if not path.is_file():
            raise ConfigError(f"{name}: not found (or not a regular file)")
        try:
            raw = path.read_bytes()
        except OSError as exc:
            raise ConfigError(f"{name}: cannot be read ({exc.strerror})") from None
        text = _decode(raw, name)
    elif isinstance(source, bytes | bytearray):
        name = name or "YAML text"
        text = _decode(bytes(source), name)
    elif isinstance(source, str):
        name = name or "YAML text"
        text = source
        if "\x00" in text:
            raise ConfigError(f"{name} is binary, not YAML text (it contains NUL characters)")
    else:
        raise ConfigTypeError(
            f"read_yaml expects YAML text (str), bytes or a path (pathlib.Path), "
            f"got {type(source).__name__}"
        )
    try:
        # a copy: the parse is cached (every case file of a study stores the same config text,
        # and the pure-Python YAML 1.2 parser takes ~10 ms a config)
        return copy.deepcopy(_parse_yaml12(text))
    except YAMLError as exc:
        raise ConfigError(f"{name} is not valid YAML: {_yaml_message(exc, text)}") from None
    except (ValueError, TypeError) as exc:  # e.g. an unhashable mapping key
        raise ConfigError(f"{name} is not valid YAML: {exc}") from None


@lru_cache(maxsize=64)
def _parse_yaml12(text: str) -> Any:
    return _yaml12().load(text)


# --------------------------------------------------------------------------------------------
# Parameter dataclasses. Field names are the config keys; docstrings give units.
@dataclass(frozen=True)
class VehicleParams:
    """Full-vehicle parameters of one car (published values; the half model halves them).

    Attributes
    ----------
    car_body_mass : float
        Car body mass Mc [kg].
    car_body_pitch_inertia : float
        Car body pitch inertia Jc [kg m^2].
    bogie_mass : float
        Mass of one bogie Mt [kg].
    bogie_pitch_inertia : float
        Pitch inertia of one bogie Jt [kg m^2].
    wheelset_mass : float
        Mass of one wheelset Mw [kg].
    primary_stiffness, primary_damping : float
        Primary suspension per wheelset, Ks1 [N/m] and Cs1 [N s/m].
    secondary_stiffness, secondary_damping : float
        Secondary suspension per bogie, Ks2 [N/m] and Cs2 [N s/m].
    bogie_half_distance : float
        Lc, half the bogie centre distance [m].
    wheelbase_half : float
        Lt, half the bogie wheelbase [m].
    wheel_radius : float
        Wheel radius R [m].
    """

    car_body_mass: float
    car_body_pitch_inertia: float
    bogie_mass: float
    bogie_pitch_inertia: float
    wheelset_mass: float
    primary_stiffness: float
    primary_damping: float
    secondary_stiffness: float
    secondary_damping: float
    bogie_half_distance: float
    wheelbase_half: float
    wheel_radius: float


@dataclass(frozen=True)
class RailParams:
    """Euler-Bernoulli rail: E [Pa], I [m^4], m [kg/m]."""

    youngs_modulus: float
    second_moment_of_area: float
    mass_per_length: float

    @property
    def bending_stiffness(self) -> float:
        """EI [N m^2]."""
        return self.youngs_modulus * self.second_moment_of_area


@dataclass(frozen=True)
class FoundationParams:
    """Kelvin foundation per unit length of one rail: k [N/m^2], c [N s/m^2]."""

    stiffness: float
    damping: float


@dataclass(frozen=True)
class MeshParams:
    """Rail mesh: lengths in metres (see schema.yaml for the meaning of each)."""

    window_length: float
    fine_element_size: float
    coarse_element_size: float
    fine_zone_margin: float
    end_margin: float


@dataclass(frozen=True)
class SleeperParams:
    """Discrete supports per rail seat (Zhai, Wang & Lin 2004): sleeper ``spacing`` and
    ``first`` sleeper position [m]; pad, ballast and subgrade stiffness [N/m] and damping
    [N s/m]; sleeper and ballast masses [kg]; shear coupling of neighbouring ballast masses."""

    spacing: float = 0.6
    first: float = 0.3
    pad_stiffness: float = 6.5e7
    pad_damping: float = 7.5e4
    sleeper_mass: float = 125.5
    ballast_stiffness: float = 1.3775e8
    ballast_damping: float = 5.88e4
    ballast_mass: float = 531.4
    subgrade_stiffness: float = 7.75e7
    subgrade_damping: float = 3.115e4
    ballast_shear_stiffness: float = 0.0
    ballast_shear_damping: float = 0.0


@dataclass(frozen=True)
class SectionParams:
    """A stretch ``[start, end)`` [m] of track with its own foundation and sleeper values
    (the track's values with the section's overrides applied); ``overrides`` names the
    groups the section gave (``foundation``, ``sleepers``)."""

    start: float
    end: float
    foundation: FoundationParams
    sleepers: SleeperParams
    overrides: tuple[str, ...] = ()


@dataclass(frozen=True)
class TrackParams:
    """Rail, foundation and mesh; the support kind, sleepers and sections."""

    rail: RailParams
    foundation: FoundationParams
    mesh: MeshParams
    support: str = "continuous"
    sleepers: SleeperParams = SleeperParams()
    sections: tuple[SectionParams, ...] = ()


@dataclass(frozen=True)
class ContactParams:
    """Hertz contact: ``hertz_constant`` K_H [N/m^1.5] or None for Zhai's formula."""

    hertz_constant: float | None


@dataclass(frozen=True)
class RandomIrregularityParams:
    """``irregularity.random``: a random profile from a one-sided track PSD G(Omega)
    [m^2/(rad/m)], Omega = 2 pi / lambda [rad/m] (docs/irregularity.md).

    Attributes
    ----------
    spectrum : str
        ``german`` (uses ``level``) or ``fra`` (uses ``track_class``).
    level : str
        German high-speed spectrum: ``low`` or ``high`` interference.
    track_class : int or None
        FRA class 1 (worst) ... 6 (best); None for ``german``.
    wavelength_min, wavelength_max : float
        Band lambda_min < lambda_max [m].
    harmonics : int
        N, the number of harmonics.
    seed : int
        Seed of ``numpy.random.default_rng`` (a non-negative integer): names one track.
    start, length : float
        Start x_s and length L of the random zone [m].
    taper : float
        Length T of the raised-cosine taper at each end [m].
    """

    spectrum: str
    level: str
    track_class: int | None
    wavelength_min: float
    wavelength_max: float
    harmonics: int
    seed: int
    start: float
    length: float
    taper: float


@dataclass(frozen=True)
class ProfileIrregularityParams:
    """``irregularity.profile``: ``file``, a CSV of ``x_m, eta_m`` [m, m] (None: not set)."""

    file: str | None


@dataclass(frozen=True)
class DippedJointParams:
    """A dipped joint at ``position`` x0 [m]: half angle alpha [rad], half length b [m]."""

    kind: str
    position: float
    half_angle: float
    half_length: float


@dataclass(frozen=True)
class DipParams:
    """A cosine dip centred at ``position`` x0 [m]: ``depth`` d [m], ``length`` L [m]."""

    kind: str
    position: float
    depth: float
    length: float


@dataclass(frozen=True)
class WheelFlatParams:
    """A wheel flat on ``wheel`` (1 leads), ``length`` L_f [m], first touching the rail when
    the wheel is at ``first_contact`` x_f [m]."""

    wheel: int
    length: float
    first_contact: float


#: ``kind`` of an ``irregularity.defects`` entry -> its parameter dataclass
DEFECT_PARAMS: dict[str, type] = {"dipped_joint": DippedJointParams, "dip": DipParams}


@dataclass(frozen=True)
class IrregularityParams:
    """Rail profile: ``kind`` (sinusoidal | random | profile | none); the sinusoidal rough
    zone's start x_r0 [m], length L_r [m] and whether it ends at a zero of the sine; the
    random and measured profiles' keys; local defects and wheel flats (tuples of dataclasses,
    in the order given)."""

    kind: str
    rough_start: float
    rough_length: float
    end_at_zero_crossing: bool
    random: RandomIrregularityParams
    profile: ProfileIrregularityParams
    defects: tuple[DippedJointParams | DipParams, ...] = ()
    wheel_flats: tuple[WheelFlatParams, ...] = ()


@dataclass(frozen=True)
class ScenarioParams:
    """Run definition: ``run_out`` [m] past the rough zone, ``gravity`` [m/s^2]."""

    run_out: float
    gravity: float


@dataclass(frozen=True)
class SolverParams:
    """Newmark / Newton-Raphson settings (time_step [s]; tolerance relative to P0), whether
    inputs beyond the resolution limits run anyway, and the largest number of steps and of
    rail-DOF steps a run may take (docs/limits.md)."""

    time_step: float
    newmark_alpha: float
    newmark_delta: float
    tolerance: float
    max_iterations: int
    mode: str
    reinjection_interval: float
    allow_unresolved: bool
    max_steps: int
    max_dof_steps: float


@dataclass(frozen=True)
class OutputParams:
    """Stored output: sample interval [s] (None = every step), snapshot times [s], spacing [m],
    and the largest estimated memory of a run's stored output [MiB] (docs/limits.md)."""

    sample_interval: float | None
    snapshot_times: tuple[float, ...]
    snapshot_spacing: float
    max_memory_mb: float
    observation_points: tuple[float, ...] = ()


@dataclass(frozen=True)
class TrainParams:
    """The train: ``cars`` [1], ``car_length`` between car centres [m], per-car vehicle data
    ``vehicles`` (empty: every car is the ``vehicle`` section; else one full
    :class:`VehicleParams` per car, the section's values overridden by the car's entry) and the
    whole train's window length [m] (None: automatic)."""

    cars: int = 1
    car_length: float = 25.0
    vehicles: tuple[VehicleParams, ...] = ()
    window_length: float | None = None


class AxesMapping(dict):
    """The ``study.axes`` mapping (dotted key -> tuple of values), hashable like the dataclasses."""

    def __hash__(self) -> int:  # type: ignore[override]
        return hash(tuple(self.items()))


@dataclass(frozen=True)
class StudyParams:
    """Study grid (km/h, m, mm), its name and extra axes (dotted config keys), and how it is run."""

    speeds_kmh: tuple[float, ...]
    wavelengths_m: tuple[float, ...]
    amplitudes_mm: tuple[float, ...]
    batch_size: int
    repro_sample: int
    name: str | None = None
    axes: AxesMapping = dataclasses.field(default_factory=AxesMapping)

    def __post_init__(self) -> None:
        axes = AxesMapping({str(k): tuple(v) for k, v in dict(self.axes or {}).items()})
        object.__setattr__(self, "axes", axes)


@dataclass(frozen=True)
class Config:
    """A complete, validated hsrdyna configuration."""

    vehicle: VehicleParams
    track: TrackParams
    contact: ContactParams
    irregularity: IrregularityParams
    scenario: ScenarioParams
    solver: SolverParams
    output: OutputParams
    study: StudyParams
    train: TrainParams = TrainParams()

    def to_dict(self) -> dict[str, Any]:
        """Plain nested dict (lists for tuples), suitable for YAML/JSON."""
        out = _plain(dataclasses.asdict(self))
        for sec in out["track"]["sections"]:  # a section keeps only the groups it overrides
            given = sec.pop("overrides")
            for group in ("foundation", "sleepers"):
                if group not in given:
                    del sec[group]
        return out

    def to_yaml(self) -> str:
        """The full resolved configuration as YAML text (stored in every result file)."""
        return _to_yaml(self)

    def replace(self, overrides: Mapping[str, Any]) -> Config:
        """A new validated Config with dotted-key ``overrides`` applied."""
        return config_from_dict(self.to_dict(), overrides)


def dump_yaml(data: Any) -> str:
    """YAML text of plain data, in file order (the C dumper when PyYAML has it)."""
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    return yaml.dump(data, Dumper=dumper, sort_keys=False, default_flow_style=None, width=100)


@cache
def _to_yaml(cfg: Config) -> str:
    return dump_yaml(cfg.to_dict())


def _plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    return obj


_SECTION_TYPES: dict[str, type] = {
    "vehicle": VehicleParams,
    "track": TrackParams,
    "contact": ContactParams,
    "irregularity": IrregularityParams,
    "scenario": ScenarioParams,
    "solver": SolverParams,
    "output": OutputParams,
    "study": StudyParams,
    "train": TrainParams,
}
#: The config sections one case depends on, in file order: every section but ``study`` (the
#: grid does not change the physics of a case, so editing it reruns no existing case). What a
#: case file records (``config`` attribute) and what the study compares files against.
PHYSICS_SECTIONS: tuple[str, ...] = tuple(s for s in _SECTION_TYPES if s != "study")
_NESTED_TYPES: dict[str, type] = {
    "rail": RailParams,
    "foundation": FoundationParams,
    "mesh": MeshParams,
    "random": RandomIrregularityParams,
    "profile": ProfileIrregularityParams,
    "sleepers": SleeperParams,
}
#: lists of mappings: field name -> the dataclass of one entry (from the entry)
_LIST_ITEM_TYPES: dict[str, Any] = {
    "defects": lambda entry: DEFECT_PARAMS[entry["kind"]],
    "wheel_flats": lambda entry: WheelFlatParams,
}


# --------------------------------------------------------------------------------------------
@cache
def schema() -> dict[str, Any]:
    """The configuration JSON schema (parsed ``schema.yaml``)."""
    return read_yaml(SCHEMA_PATH)


def _defaults(node: Mapping[str, Any]) -> Any:
    if node.get("type") == "object" and "properties" in node:
        return {k: _defaults(v) for k, v in node["properties"].items()}
    return copy.deepcopy(node.get("default"))


def default_config_dict() -> dict[str, Any]:
    """The schema defaults as a nested dict (docs/model.md §8)."""
    return _defaults(schema())


def _merge(base: dict[str, Any], update: Mapping[str, Any], prefix: str = "") -> None:
    for key, value in update.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, Mapping) and isinstance(base.get(key), dict):
            _merge(base[key], value, dotted + ".")
        else:
            base[key] = copy.deepcopy(value)


def _parse_override_value(dotted: str, value: Any) -> Any:
    if isinstance(value, str):
        try:
            return read_yaml(value, name=f"the value of config key '{dotted}'")
        except ConfigError as exc:
            if "duplicate key" in str(exc):
                raise
            return value  # not YAML: kept as a string, which validation then judges
    return plain_value(value)


def plain_value(value: Any) -> Any:
    """``value`` as plain YAML/JSON data: numpy scalars and arrays become Python numbers and
    lists, tuples become lists, mappings become dicts (keys kept as given)."""
    if isinstance(value, Mapping):
        return {k: plain_value(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain_value(v) for v in value]
    if type(value).__module__ == "numpy":
        if hasattr(value, "tolist"):
            return plain_value(value.tolist())
    return value


def _check_overrides_type(overrides: Any) -> Mapping[str, Any]:
    if overrides is None:
        return {}
    if not isinstance(overrides, Mapping):
        raise ConfigTypeError(
            "overrides must be a mapping of dotted config keys to values, e.g. "
            "{'solver.mode': 'fixed', 'track.foundation.stiffness': 8e7}; got "
            f"{type(overrides).__name__} {overrides!r:.80}"
        )
    return overrides


def apply_overrides(data: dict[str, Any], overrides: Mapping[str, Any]) -> None:
    """Apply dotted-key overrides (``{"track.foundation.stiffness": 8e7}``) in place.

    String values are parsed as YAML 1.2 (:func:`read_yaml`), so ``"8e7"``, ``"null"`` or
    ``"[100, 200]"`` work as they do on the command line. A mapping given for a section
    (``{"solver": {"mode": "fixed"}}``) is merged into it, key by key.
    """
    for dotted, value in _check_overrides_type(overrides).items():
        if not isinstance(dotted, str) or not dotted:
            raise ConfigTypeError(f"override key {dotted!r}: must be a dotted config key (str)")
        parts = str(dotted).split(".")
        node = data
        for i, part in enumerate(parts[:-1]):
            if not isinstance(node, dict) or part not in node:
                raise ConfigError(
                    f"unknown config key '{'.'.join(parts[: i + 1])}' (in override '{dotted}')"
                    f"; known keys here: {_known(node)}"
                )
            node = node[part]
        if not isinstance(node, dict) or parts[-1] not in node:
            raise ConfigError(f"unknown config key '{dotted}'; known keys here: {_known(node)}")
        value = _parse_override_value(dotted, value)
        if isinstance(value, dict) and isinstance(node[parts[-1]], dict):
            _validate_partial(value, parts)
            _merge(node[parts[-1]], value, dotted + ".")
        else:
            node[parts[-1]] = value


def _known(node: Any) -> str:
    return ", ".join(sorted(node)) if isinstance(node, dict) else "(none: not a section)"


def _dotted(path: Any) -> str:
    """``irregularity.defects[1].half_angle``: list indices in brackets."""
    text = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path).lstrip(".")
    return text or "(top level)"


def _schema_at(path: list[Any]) -> Mapping[str, Any]:
    node: Mapping[str, Any] = schema()
    for part in path:
        if isinstance(part, int):
            node = node.get("items", {})
        else:
            node = node.get("properties", {}).get(part, {})
    return node


def _validate(data: dict[str, Any]) -> None:
    validator = jsonschema.Draft202012Validator(schema())
    errors = sorted(validator.iter_errors(data), key=lambda e: list(e.absolute_path))
    if errors:
        messages = []
        for err in errors:
            path = list(err.absolute_path)
            if err.validator == "additionalProperties":
                unknown = sorted(set(err.instance) - set(err.schema.get("properties", {})))
                for key in unknown:
                    messages.append(
                        f"unknown config key '{_dotted([*path, key])}'; known keys here: "
                        f"{', '.join(sorted(err.schema.get('properties', {})))}"
                    )
                continue
            desc = _schema_at(path).get("description", "")
            messages.append(
                f"config key '{_dotted(path)}' = {err.instance!r}: {err.message}"
                + (f" ({desc.strip()})" if desc else "")
            )
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(messages))
    _check_finite(data, [])


def _check_finite(node: Any, path: list[Any]) -> None:
    if isinstance(node, dict):
        for k, v in node.items():
            _check_finite(v, [*path, k])
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _check_finite(v, [*path, i])
    elif isinstance(node, float) and not math.isfinite(node):
        desc = _schema_at(path).get("description", "")
        raise ConfigError(
            f"invalid configuration:\n  config key '{_dotted(path)}' = {node!r}: must be a "
            f"finite number" + (f" ({desc.strip()})" if desc else "")
        )


def _resolve_train_vehicles(merged: dict[str, Any]) -> None:
    """Each entry of ``train.vehicles`` becomes the full vehicle section with the car's own
    values on top (validated data; an entry already complete is left as it is)."""
    train = merged.get("train")
    if isinstance(train, dict) and train.get("vehicles"):
        train["vehicles"] = [{**merged["vehicle"], **v} for v in train["vehicles"]]


def _check_train(cfg: Config) -> list[str]:
    """The train's own consistency: per-car entries, car length, a hand-set window."""
    t, m, s = cfg.train, cfg.track.mesh, cfg.solver
    problems = []
    cars = int(t.cars)
    vehicles = t.vehicles or (cfg.vehicle,) * cars
    if t.vehicles and len(t.vehicles) != cars:
        problems.append(
            f"config key 'train.vehicles' has {len(t.vehicles)} entries: must be empty or "
            f"one per car (train.cars = {cars})"
        )
        return problems
    for i, v in enumerate(vehicles):
        span = 2 * (v.bogie_half_distance + v.wheelbase_half)
        if t.vehicles and v.wheelbase_half >= v.bogie_half_distance:
            problems.append(
                f"config key 'train.vehicles.{i}.wheelbase_half' = {v.wheelbase_half}: must be "
                f"smaller than bogie_half_distance = {v.bogie_half_distance}"
            )
        if cars > 1 and t.car_length < span:
            problems.append(
                f"config key 'train.car_length' = {t.car_length}: shorter than the wheelbase "
                f"span 2 (Lc + Lt) = {span:g} m of car {i + 1} (the wheels of neighbouring cars "
                f"would overlap); use train.car_length >= {span:g} m"
            )
            break
    if t.window_length is not None and s.mode == "window" and not problems:
        reach = max(v.bogie_half_distance + v.wheelbase_half for v in (vehicles[0], vehicles[-1]))
        need = (cars - 1) * t.car_length + 2 * (reach + s.reinjection_interval + m.end_margin)
        if t.window_length < need - 1e-9:
            problems.append(
                f"config key 'train.window_length' = {t.window_length}: too short for the "
                f"train of {cars} cars (needs >= {need:.4g} m: the train's wheels plus "
                f"solver.reinjection_interval = {s.reinjection_interval} m and "
                f"track.mesh.end_margin = {m.end_margin} m at each end)"
            )
    return problems


def _check_consistency(cfg: Config) -> None:
    v, m, s = cfg.vehicle, cfg.track.mesh, cfg.solver
    problems = []
    if v.wheelbase_half >= v.bogie_half_distance:
        problems.append(
            f"config key 'vehicle.wheelbase_half' = {v.wheelbase_half}: must be smaller than "
            f"vehicle.bogie_half_distance = {v.bogie_half_distance} (the bogies would overlap)"
        )
    ratio = m.coarse_element_size / m.fine_element_size
    if cfg.track.support == "continuous" and (
        ratio < 1 - 1e-12 or abs(ratio - round(ratio)) > 1e-9
    ):
        problems.append(
            f"config key 'track.mesh.coarse_element_size' = {m.coarse_element_size}: must be a "
            f"whole multiple (>= 1) of track.mesh.fine_element_size = {m.fine_element_size}"
        )
    ratio = s.reinjection_interval / m.fine_element_size
    if ratio < 1 - 1e-12 or abs(ratio - round(ratio)) > 1e-9:
        problems.append(
            f"config key 'solver.reinjection_interval' = {s.reinjection_interval}: must be a "
            f"whole multiple (>= 1) of track.mesh.fine_element_size = {m.fine_element_size} "
            f"(the shifted window then keeps its element pattern and node lattice)"
        )
    half_vehicle = v.bogie_half_distance + v.wheelbase_half
    clearance = m.window_length / 2 - half_vehicle - s.reinjection_interval
    if s.mode == "window" and clearance < m.end_margin:
        problems.append(
            f"config key 'track.mesh.window_length' = {m.window_length}: too short; the outer "
            f"wheels come within {clearance:.3g} m of a window end, less than "
            f"track.mesh.end_margin = {m.end_margin} m (needs window_length >= "
            f"{2 * (half_vehicle + s.reinjection_interval + m.end_margin):.4g} m)"
        )
    problems += _check_supports(cfg)
    problems += _check_train(cfg)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def _build_section(track: Mapping[str, Any], sec: Mapping[str, Any]) -> SectionParams:
    """A track section with the track's foundation and sleeper values, overridden."""
    found = {**track["foundation"], **sec.get("foundation", {})}
    sleep = {**track["sleepers"], **sec.get("sleepers", {})}
    return SectionParams(
        start=float(sec["start"]),
        end=float(sec["end"]),
        foundation=_build(FoundationParams, found),
        sleepers=_build(SleeperParams, sleep),
        overrides=tuple(k for k in ("foundation", "sleepers") if k in sec),
    )


def _check_supports(cfg: Config) -> list[str]:
    """Consistency of track.support, track.sleepers and track.sections with the mesh and the
    window (the ranges and types are the schema's)."""
    t, m, s = cfg.track, cfg.track.mesh, cfg.solver
    problems: list[str] = []
    for i, sec in enumerate(t.sections):
        key = f"track.sections[{i}]"
        if not sec.end > sec.start:
            problems.append(
                f"config key '{key}': start = {sec.start:g} m, end = {sec.end:g} m; a section "
                f"must end after it starts ([start, end) with end > start)"
            )
        if i and sec.start < t.sections[i - 1].end - 1e-12:
            problems.append(
                f"config key '{key}': start = {sec.start:g} m overlaps the previous section "
                f"[{t.sections[i - 1].start:g}, {t.sections[i - 1].end:g}) m; sections must "
                f"not overlap and must be listed in order along the track"
            )
        other = "sleepers" if t.support == "continuous" else "foundation"
        if other in sec.overrides:
            problems.append(
                f"config key '{key}.{other}' is given but track.support = {t.support!r} has "
                f"no {other} (continuous track: foundation; discrete track: sleepers)"
            )
    if t.support != "discrete":
        return problems
    sleepers = [("track.sleepers", t.sleepers)] + [
        (f"track.sections[{i}].sleepers", sec.sleepers) for i, sec in enumerate(t.sections)
    ]
    for key, sp in sleepers:
        ballast = (sp.ballast_stiffness, sp.ballast_damping, sp.ballast_mass,
                   sp.subgrade_stiffness, sp.subgrade_damping)  # fmt: skip
        if sp.sleeper_mass == 0 and any(v != 0 for v in ballast):
            problems.append(
                f"config key '{key}.sleeper_mass' = 0 with a non-zero ballast or subgrade: a "
                f"massless sleeper between pad and ballast is not allowed (give the sleeper a "
                f"mass, or set every ballast and subgrade value to 0 for pads on rigid ground)"
            )
        if sp.spacing != t.sleepers.spacing or sp.first != t.sleepers.first:
            problems.append(
                f"config key '{key}': spacing and first must be those of track.sleepers "
                f"({t.sleepers.spacing:g} m, {t.sleepers.first:g} m); a section changes the "
                f"support values, not the sleeper positions"
            )
    sp = t.sleepers.spacing
    hf = m.fine_element_size
    ratio = sp / hf
    if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
        allowed = ", ".join(f"{sp / k:.6g}" for k in range(1, 7))
        problems.append(
            f"config key 'track.mesh.fine_element_size' = {hf:g} m: on discrete track "
            f"(track.support = 'discrete') track.sleepers.spacing = {sp:g} m must be a whole "
            f"multiple of it, so that a rail node sits at every sleeper; allowed fine element "
            f"sizes: {allowed} m, ..."
        )
    ratio = s.reinjection_interval / sp
    if s.mode == "window" and (abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio)
                               or round(ratio) < 1):  # fmt: skip
        problems.append(
            f"config key 'solver.reinjection_interval' = {s.reinjection_interval:g} m: on "
            f"discrete track the window shifts by whole sleeper bays; it must be a whole "
            f"multiple (>= 1) of track.sleepers.spacing = {sp:g} m (e.g. "
            f"{max(1, round(ratio)) * sp:.6g} m)"
        )
    return problems


def _build(cls: type, data: Mapping[str, Any]) -> Any:
    kwargs = {}
    for f in fields(cls):
        value = data[f.name]
        if f.name in _NESTED_TYPES:
            value = _build(_NESTED_TYPES[f.name], value)
        elif f.name in _LIST_ITEM_TYPES:
            value = tuple(_build(_LIST_ITEM_TYPES[f.name](e), e) for e in value)
        elif isinstance(value, float) and value.is_integer() and str(f.type).startswith("int"):
            value = int(value)  # JSON Schema's "integer" admits 3.0
        elif cls is TrackParams and f.name == "sections":
            value = tuple(_build_section(data, sec) for sec in value)
        elif f.name == "vehicles":  # train.vehicles: one full vehicle section per car
            value = tuple(_build(VehicleParams, v) for v in value)
        elif isinstance(value, list):
            value = tuple(float(x) for x in value)
        elif isinstance(value, int) and not isinstance(value, bool) and "float" in str(f.type):
            value = float(value)
        kwargs[f.name] = value
    return cls(**kwargs)


def config_from_dict(
    data: Mapping[str, Any] | None = None, overrides: Mapping[str, Any] | None = None
) -> Config:
    """Validate a (possibly partial) nested dict, fill defaults, apply overrides.

    Parameters
    ----------
    data : mapping, optional
        Nested configuration; missing keys take the schema defaults.
    overrides : mapping, optional
        Dotted keys to values, e.g. ``{"track.foundation.stiffness": 8e7}``.

    Raises
    ------
    ConfigError
        Naming the dotted key, the value and what is allowed.
    """
    merged = default_config_dict()
    overrides = _check_overrides_type(overrides)
    if data is not None:
        if not isinstance(data, Mapping):
            raise ConfigTypeError(
                "a configuration must be a mapping of sections (vehicle, track, ...), got "
                f"{type(data).__name__} {data!r:.80}"
            )
        data = plain_value(data)
        # validate the user's own keys first so that an unknown key is reported as such
        _validate_partial(data)
        _merge(merged, data)
    if overrides:
        apply_overrides(merged, overrides)
    _validate(merged)
    _resolve_train_vehicles(merged)
    cfg = Config(**{name: _build(cls, merged[name]) for name, cls in _SECTION_TYPES.items()})
    _check_consistency(cfg)
    return cfg


def _validate_partial(data: dict[str, Any], prefix: list[str] | None = None) -> None:
    """Report unknown keys in a partial config (or section ``prefix``) before defaults are
    merged in."""

    def walk(node: Any, sch: Mapping[str, Any], path: list[str]) -> None:
        if not isinstance(node, Mapping) or "properties" not in sch:
            return
        props = sch["properties"]
        for key, value in node.items():
            if not isinstance(key, str) or key not in props:
                raise ConfigError(
                    f"invalid configuration:\n  unknown config key '{_dotted([*path, key])}'"
                    f"; known keys here: {', '.join(sorted(props))}"
                )
            walk(value, props[key], [*path, key])

    prefix = list(prefix or [])
    walk(data, _schema_at(prefix), prefix)


def load_config(
    path: str | Path | None = None, overrides: Mapping[str, Any] | None = None
) -> Config:
    """Load, validate and freeze a configuration.

    Parameters
    ----------
    path : str or Path, optional
        YAML file; ``None`` gives the defaults (docs/model.md §8). Keys left out of the file
        take their defaults.
    overrides : mapping, optional
        Dotted keys to values, applied after the file (``{"solver.mode": "fixed"}``).

    Returns
    -------
    Config

    Raises
    ------
    ConfigError
        For an unknown key, a wrong type, a value out of range, NaN/inf or inconsistent values;
        the message names the dotted key, the value and what is allowed.
    """
    data: Any = None
    overrides = _check_overrides_type(overrides)
    if path is not None:
        if isinstance(path, Mapping):
            raise ConfigTypeError(
                "load_config(path) takes a YAML file; for a mapping use "
                "hsrdyna.config.config_from_dict(data, overrides)"
            )
        if not isinstance(path, str | os.PathLike) or isinstance(path, bool):
            raise ConfigTypeError(
                f"load_config(path): expected a file path (str or pathlib.Path) or None, got "
                f"{type(path).__name__}"
            )
        if str(path).strip() == "":
            raise ConfigError("config file: the file name is empty")
        path = Path(path)
        data = read_yaml(path, name=f"config file {path}")
        if data is not None and not isinstance(data, Mapping):
            raise ConfigError(
                f"config file {path}: expected a mapping of sections (vehicle:, track:, ...) at "
                f"the top level, got {type(data).__name__}"
            )
    return config_from_dict(data, overrides)
