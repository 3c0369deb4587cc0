"""Configuration: YAML file -> validated, frozen parameter dataclasses.

The JSON schema ``schema.yaml`` shipped in this package (``config/schema.yaml`` is a link to
it) is the one source of truth for key names, types, allowed ranges, units and defaults.
``load_config(None)`` returns the schema defaults, which are the MODEL.md section 8 values.

Every value is SI unless its key name says otherwise (``speeds_kmh``, ``wavelengths_m``,
``amplitudes_mm``). Vehicle values are the published full-vehicle values; the half model in
:mod:`hsrdyna.vehicle` halves them.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, fields
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

__all__ = [
    "Config",
    "ConfigError",
    "load_config",
    "config_from_dict",
    "default_config_dict",
    "schema",
    "SCHEMA_PATH",
]

SCHEMA_PATH = Path(str(resources.files("hsrdyna") / "schema.yaml"))


class ConfigError(ValueError):
    """A configuration value is unknown, of the wrong type, out of range or inconsistent."""


# --------------------------------------------------------------------------------------------
# YAML: read numbers as YAML 1.2 does. PyYAML implements YAML 1.1, which reads ``1.34e6`` or
# ``6.0e7`` (no sign in the exponent) as *strings*.
class _Yaml12Loader(yaml.SafeLoader):
    pass


_FLOAT_12 = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_Yaml12Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Yaml12Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))


def read_yaml(text: str) -> Any:
    """Parse YAML text, reading ``1e6``-style numbers as floats (YAML 1.2 rules)."""
    return yaml.load(text, Loader=_Yaml12Loader)  # noqa: S506 - SafeLoader subclass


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
class TrackParams:
    """Rail, foundation and mesh."""

    rail: RailParams
    foundation: FoundationParams
    mesh: MeshParams


@dataclass(frozen=True)
class ContactParams:
    """Hertz contact: ``hertz_constant`` K_H [N/m^1.5] or None for Zhai's formula."""

    hertz_constant: float | None


@dataclass(frozen=True)
class IrregularityParams:
    """Rough zone: kind, start x_r0 [m], length L_r [m], whether it ends at a zero of the sine."""

    kind: str
    rough_start: float
    rough_length: float
    end_at_zero_crossing: bool


@dataclass(frozen=True)
class ScenarioParams:
    """Run definition: ``run_out`` [m] past the rough zone, ``gravity`` [m/s^2]."""

    run_out: float
    gravity: float


@dataclass(frozen=True)
class SolverParams:
    """Newmark / Newton-Raphson settings (time_step [s]; tolerance relative to P0)."""

    time_step: float
    newmark_alpha: float
    newmark_delta: float
    tolerance: float
    max_iterations: int
    mode: str
    reinjection_interval: float


@dataclass(frozen=True)
class OutputParams:
    """Stored output: sample interval [s] (None = every step), snapshot times [s], spacing [m]."""

    sample_interval: float | None
    snapshot_times: tuple[float, ...]
    snapshot_spacing: float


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

    def to_dict(self) -> dict[str, Any]:
        """Plain nested dict (lists for tuples), suitable for YAML/JSON."""
        return _plain(dataclasses.asdict(self))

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
}
_NESTED_TYPES: dict[str, type] = {
    "rail": RailParams,
    "foundation": FoundationParams,
    "mesh": MeshParams,
}


# --------------------------------------------------------------------------------------------
@cache
def schema() -> dict[str, Any]:
    """The configuration JSON schema (parsed ``schema.yaml``)."""
    return read_yaml(SCHEMA_PATH.read_text())


def _defaults(node: Mapping[str, Any]) -> Any:
    if node.get("type") == "object" and "properties" in node:
        return {k: _defaults(v) for k, v in node["properties"].items()}
    return copy.deepcopy(node.get("default"))


def default_config_dict() -> dict[str, Any]:
    """The schema defaults as a nested dict (MODEL.md section 8)."""
    return _defaults(schema())


def _merge(base: dict[str, Any], update: Mapping[str, Any], prefix: str = "") -> None:
    for key, value in update.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, Mapping) and isinstance(base.get(key), dict):
            _merge(base[key], value, dotted + ".")
        else:
            base[key] = copy.deepcopy(value)


def _parse_override_value(value: Any) -> Any:
    if isinstance(value, str):
        try:
            return read_yaml(value)
        except yaml.YAMLError:
            return value
    return value


def apply_overrides(data: dict[str, Any], overrides: Mapping[str, Any]) -> None:
    """Apply dotted-key overrides (``{"track.foundation.stiffness": 8e7}``) in place.

    String values are parsed as YAML, so ``"8e7"``, ``"null"`` or ``"[100, 200]"`` work as
    they do on the command line.
    """
    for dotted, value in overrides.items():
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
        node[parts[-1]] = _parse_override_value(value)


def _known(node: Any) -> str:
    return ", ".join(sorted(node)) if isinstance(node, dict) else "(none: not a section)"


def _dotted(path: Any) -> str:
    return ".".join(str(p) for p in path) or "(top level)"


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


def _check_consistency(cfg: Config) -> None:
    v, m, s = cfg.vehicle, cfg.track.mesh, cfg.solver
    problems = []
    if v.wheelbase_half >= v.bogie_half_distance:
        problems.append(
            f"config key 'vehicle.wheelbase_half' = {v.wheelbase_half}: must be smaller than "
            f"vehicle.bogie_half_distance = {v.bogie_half_distance} (the bogies would overlap)"
        )
    ratio = m.coarse_element_size / m.fine_element_size
    if ratio < 1 - 1e-12 or abs(ratio - round(ratio)) > 1e-9:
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
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def _build(cls: type, data: Mapping[str, Any]) -> Any:
    kwargs = {}
    for f in fields(cls):
        value = data[f.name]
        if f.name in _NESTED_TYPES:
            value = _build(_NESTED_TYPES[f.name], value)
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
    if data:
        if not isinstance(data, Mapping):
            raise ConfigError(f"invalid configuration: expected a mapping, got {data!r}")
        # validate the user's own keys first so that an unknown key is reported as such
        probe = copy.deepcopy(dict(data))
        _validate_partial(probe)
        _merge(merged, data)
    if overrides:
        apply_overrides(merged, overrides)
    _validate(merged)
    cfg = Config(**{name: _build(cls, merged[name]) for name, cls in _SECTION_TYPES.items()})
    _check_consistency(cfg)
    return cfg


def _validate_partial(data: dict[str, Any]) -> None:
    """Report unknown keys in a partial config before defaults are merged in."""

    def walk(node: Any, sch: Mapping[str, Any], path: list[str]) -> None:
        if not isinstance(node, Mapping) or "properties" not in sch:
            return
        props = sch["properties"]
        for key, value in node.items():
            if key not in props:
                raise ConfigError(
                    f"invalid configuration:\n  unknown config key '{_dotted([*path, key])}'"
                    f"; known keys here: {', '.join(sorted(props))}"
                )
            walk(value, props[key], [*path, key])

    walk(data, schema(), [])


def load_config(
    path: str | Path | None = None, overrides: Mapping[str, Any] | None = None
) -> Config:
    """Load, validate and freeze a configuration.

    Parameters
    ----------
    path : str or Path, optional
        YAML file; ``None`` gives the defaults (MODEL.md section 8). Keys left out of the file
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
    if path is not None:
        path = Path(path)
        if not path.is_file():
            raise ConfigError(f"config file not found: {path}")
        try:
            data = read_yaml(path.read_text())
        except yaml.YAMLError as exc:
            raise ConfigError(f"config file {path} is not valid YAML: {exc}") from exc
        if data is not None and not isinstance(data, Mapping):
            raise ConfigError(f"config file {path}: expected a mapping at the top level")
    return config_from_dict(data, overrides)
