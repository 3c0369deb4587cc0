"""Configuration: YAML file -> validated, frozen parameter dataclasses.

The JSON schema ``schema.yaml`` shipped in this package (``config/schema.yaml`` is a link to
it) is the one source of truth for key names, types, allowed ranges, units and defaults.
``load_config(None)`` returns the schema defaults, which are the docs/model.md §8 values.

Every value is SI unless its key name says otherwise (``speeds_kmh``, ``wavelengths_m``,
``amplitudes_mm``). Vehicle values are the published full-vehicle values; the half model in
:mod:`hsrdyna.physics.vehicle` halves them.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema

from hsrdyna.config.consistency import _check_consistency
from hsrdyna.config.params import (
    DEFECT_PARAMS,
    ContactParams,
    FoundationParams,
    GroundParams,
    IrregularityParams,
    MeshParams,
    OutputParams,
    ProfileIrregularityParams,
    RailParams,
    RandomIrregularityParams,
    ReceiverParams,
    ScenarioParams,
    SectionParams,
    SleeperParams,
    SoilLayerParams,
    SoilParams,
    SolverParams,
    SourceZoneParams,
    StudyParams,
    TrackParams,
    TrainParams,
    VehicleParams,
    WheelFlatParams,
)
from hsrdyna.config.yamlio import _plain, dump_yaml, read_yaml, read_yaml_file_cached
from hsrdyna.errors import ConfigError, ConfigTypeError

__all__ = [
    "Config",
    "PHYSICS_SECTIONS",
    "GROUND_SECTIONS",
    "apply_overrides",
    "physics_dict",
    "config_from_dict",
    "default_config_dict",
    "load_config",
    "plain_value",
    "YamlText",
    "schema",
    "split_key",
    "SCHEMA_PATH",
]

SCHEMA_PATH = Path(str(resources.files("hsrdyna.config") / "schema.yaml"))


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
    soil: SoilParams = SoilParams()
    ground: GroundParams = GroundParams()

    def __repr__(self) -> str:
        """One readable line: what the case is (the full values: :meth:`to_yaml`)."""
        t, irr, s, tr = self.track, self.irregularity, self.solver, self.train
        support = (
            f"discrete (sleepers {t.sleepers.spacing:g} m)"
            if t.support == "discrete"
            else f"continuous (k = {t.foundation.stiffness:g} N/m^2)"
        )
        kind = irr.kind
        if kind == "random":
            kind += f" ({irr.random.spectrum}, seed {irr.random.seed})"
        elif kind == "profile":
            kind += f" ({irr.profile.file})"
        extras = [f"{len(irr.defects)} defect(s)"] * bool(irr.defects)
        extras += [f"{len(irr.wheel_flats)} wheel flat(s)"] * bool(irr.wheel_flats)
        extras += [f"{len(t.sections)} track section(s)"] * bool(t.sections)
        extras += [f"{len(self.output.observation_points)} observation point(s)"] * bool(
            self.output.observation_points
        )
        name = self.study.name or "default"
        return (
            f"Config(train of {tr.cars} car(s), car body {self.vehicle.car_body_mass:g} kg; "
            f"track {support}; irregularity {kind}"
            + "".join(f", {e}" for e in extras)
            + f"; solver {s.mode}, dt = {s.time_step:g} s; study {name!r})"
        )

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


@cache
def _to_yaml(cfg: Config) -> str:
    return dump_yaml(cfg.to_dict())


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
    "soil": SoilParams,
    "ground": GroundParams,
}
#: The config sections one case depends on, in file order: every section but ``study`` (the
#: grid does not change the physics of a case, so editing it reruns no existing case). What a
#: case file records (``config`` attribute) and what the study compares files against.
PHYSICS_SECTIONS: tuple[str, ...] = tuple(s for s in _SECTION_TYPES if s != "study")
#: Sections and keys a case reads only when it uses them: the soil and the ground when it has
#: receivers, the rail's shear keys when its beam is Timoshenko.
GROUND_SECTIONS = ("soil", "ground")
_TIMOSHENKO_KEYS = ("beam", "shear_modulus", "shear_coefficient", "area")


def physics_dict(data: Mapping[str, Any]) -> dict[str, Any]:
    """The part of a resolved configuration dict (:meth:`Config.to_dict`) that one case
    depends on: :data:`PHYSICS_SECTIONS` without the soil and ground sections when the case
    has no receivers, and without the rail's Timoshenko keys when the rail is Euler-Bernoulli.
    A value the case does not read is not recorded, so editing it reruns no case of a study
    (and a case file of an earlier version, which had none of them, stays current)."""
    out = {name: copy.deepcopy(data[name]) for name in PHYSICS_SECTIONS}
    if not out["ground"]["receivers"]:
        for name in GROUND_SECTIONS:
            del out[name]
    if out["output"].get("variables", None) is None:  # every history, as before the key
        out["output"].pop("variables", None)
    rail = out["track"]["rail"]
    if rail["beam"] == "euler_bernoulli":
        for key in _TIMOSHENKO_KEYS:
            del rail[key]
    return out


_NESTED_TYPES: dict[str, type] = {
    "rail": RailParams,
    "foundation": FoundationParams,
    "mesh": MeshParams,
    "random": RandomIrregularityParams,
    "profile": ProfileIrregularityParams,
    "sleepers": SleeperParams,
    "source_zone": SourceZoneParams,
}
#: lists of mappings: field name -> the dataclass of one entry (from the entry)
_LIST_ITEM_TYPES: dict[str, Any] = {
    "defects": lambda entry: DEFECT_PARAMS[entry["kind"]],
    "wheel_flats": lambda entry: WheelFlatParams,
    "layers": lambda entry: SoilLayerParams,
    "receivers": lambda entry: ReceiverParams,
}


# --------------------------------------------------------------------------------------------
@cache
def schema() -> dict[str, Any]:
    """The configuration JSON schema (parsed ``schema.yaml``; the parse is kept on disk
    between processes, :func:`hsrdyna.config.yamlio.read_yaml_file_cached`)."""
    return read_yaml_file_cached(SCHEMA_PATH)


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


class YamlText(str):
    """A value written as YAML text (``--set KEY=VALUE`` on the command line): parsed as YAML
    even for a key that takes a string, so that ``null`` there means None. A plain Python
    ``str`` given for such a key is taken as that string (a file named ``null`` or ``2024``)."""


def _admits_string(dotted: str) -> bool:
    """Whether the schema lets config key ``dotted`` be a string."""
    node = _schema_at(dotted.split("."))
    kinds = node.get("type")
    kinds = [kinds] if isinstance(kinds, str) else list(kinds or [])
    return "string" in kinds or any(isinstance(v, str) for v in node.get("enum", []))


def _parse_override_value(dotted: str, value: Any) -> Any:
    if type(value) is str and _admits_string(dotted):
        return value  # a Python string where a string is expected: taken as it is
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
        parts = split_key(dotted)
        node = data
        for i, part in enumerate(parts[:-1]):
            _check_step(node, part, parts[: i + 1], dotted)
            node = node[part]
        _check_step(node, parts[-1], parts, dotted)
        value = _parse_override_value(dotted, value)
        if isinstance(value, dict) and isinstance(node[parts[-1]], dict):
            _validate_partial(value, [p for p in parts if isinstance(p, str)])
            _merge(node[parts[-1]], value, dotted + ".")
        else:
            node[parts[-1]] = value


def split_key(dotted: str) -> list[str | int]:
    """A dotted config key as its path: ``"soil.layers[0].shear_wave_speed"`` ->
    ``["soil", "layers", 0, "shear_wave_speed"]`` (a list entry by its index in brackets).

    Raises
    ------
    hsrdyna.ConfigError
        For an empty part or a malformed or negative index, naming the key.
    """
    out: list[str | int] = []
    for part in str(dotted).split("."):
        name, bracket, rest = part.partition("[")
        if not name:
            raise ConfigError(f"config key {dotted!r}: an empty part")
        out.append(name)
        while bracket:
            index, closed, rest = rest.partition("]")
            if not closed or not index.isdigit() or (rest and not rest.startswith("[")):
                raise ConfigError(
                    f"config key {dotted!r}: a list entry is written name[INDEX] with INDEX a "
                    "whole number >= 0, e.g. soil.layers[0].shear_wave_speed"
                )
            out.append(int(index))
            bracket, rest = ("[", rest[1:]) if rest else ("", "")
    return out


def _check_step(node: Any, part: str | int, path: list[str | int], dotted: str) -> None:
    """Refuse a key part that ``node`` does not have (a dict key or a list index)."""
    where = "" if path[-1] == part and _dotted(path) == dotted else f" (in override '{dotted}')"
    if isinstance(part, int):
        if not isinstance(node, list):
            raise ConfigError(f"config key '{_dotted(path)}'{where}: not a list, no index")
        if part >= len(node):
            raise ConfigError(
                f"config key '{_dotted(path)}'{where}: index {part} out of range (the list has "
                f"{len(node)} entr{'y' if len(node) == 1 else 'ies'})"
            )
        return
    if not isinstance(node, dict) or part not in node:
        raise ConfigError(
            f"unknown config key '{_dotted(path)}'{where}; known keys here: {_known(node)}"
        )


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
    _check_seeds(data, [])


#: Keys whose values name one random draw: whole numbers, never floats (3.0, 1e30).
_SEED_KEYS = ("seed",)


def _check_seeds(node: Any, path: list[Any]) -> None:
    """A seed is an integer: a float, even a whole one (``3.0``, ``1e30``), is refused (JSON
    Schema's ``integer`` admits it; ``1e30`` is not the integer 10**30 it looks like)."""
    if isinstance(node, dict):
        for k, v in node.items():
            if k in _SEED_KEYS and isinstance(v, float):
                raise ConfigError(
                    f"invalid configuration:\n  config key '{_dotted([*path, k])}' = {v!r}: a "
                    f"seed is a non-negative integer written without a decimal point or "
                    f"exponent (e.g. {int(v) if v.is_integer() and abs(v) < 1e15 else 42}), "
                    "not a float"
                )
            _check_seeds(v, [*path, k])
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _check_seeds(v, [*path, i])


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


def _build(cls: type, data: Mapping[str, Any]) -> Any:
    kwargs = {}
    for f in fields(cls):
        value = data[f.name]
        if f.name in _NESTED_TYPES and value is not None:
            value = _build(_NESTED_TYPES[f.name], value)
        elif f.name in _LIST_ITEM_TYPES:
            value = tuple(_build(_LIST_ITEM_TYPES[f.name](e), e) for e in value)
        elif isinstance(value, float) and value.is_integer() and str(f.type).startswith("int"):
            value = int(value)  # JSON Schema's "integer" admits 3.0
        elif cls is TrackParams and f.name == "sections":
            value = tuple(_build_section(data, sec) for sec in value)
        elif cls is OutputParams and f.name == "variables" and value is not None:
            value = tuple(str(v) for v in value)  # output.variables: names, not numbers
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
    _follow_support(merged, _given_keys(data, overrides))
    _resolve_train_vehicles(merged)
    cfg = Config(**{name: _build(cls, merged[name]) for name, cls in _SECTION_TYPES.items()})
    _check_consistency(cfg)
    return cfg


#: The mesh keys whose default follows the support: on discrete track, left unset, they are
#: chosen to fit the sleepers (:func:`_follow_support`).
SUPPORT_MESH_KEYS = ("track.mesh.fine_element_size", "solver.reinjection_interval")


def _given_keys(data: Any, overrides: Mapping[str, Any]) -> set[str]:
    """The dotted keys the user gave: in the partial ``data`` and in ``overrides`` (a
    section given as a mapping counts key by key; a section given whole as None, all of it)."""
    given: set[str] = set()

    def walk(node: Any, prefix: str) -> None:
        if isinstance(node, Mapping):
            for key, value in node.items():
                walk(value, f"{prefix}{key}.")
        else:
            given.add(prefix.rstrip("."))

    walk(data or {}, "")
    for key, value in overrides.items():
        if isinstance(value, str):
            value = _parse_override_value(str(key), value)
        walk(value, f"{key}.") if isinstance(value, Mapping) else given.add(str(key))
    return given


def _follow_support(merged: dict[str, Any], given: set[str]) -> None:
    """On discrete track (``track.support: discrete``), the mesh keys the user left unset
    follow the sleepers: ``track.mesh.fine_element_size`` the largest element <= its default
    that divides ``track.sleepers.spacing`` (a rail node at every sleeper), and
    ``solver.reinjection_interval`` the whole number of sleeper bays nearest its default
    (at least one). A value set explicitly is kept, and checked. What was chosen is logged
    (a status line of the command line)."""
    if merged["track"]["support"] != "discrete":
        return
    defaults = default_config_dict()
    spacing = float(merged["track"]["sleepers"]["spacing"])
    chosen = []
    mesh, solver = merged["track"]["mesh"], merged["solver"]
    if "track.mesh.fine_element_size" not in given and not _divides(
        mesh["fine_element_size"], spacing
    ):
        h0 = float(defaults["track"]["mesh"]["fine_element_size"])
        n = max(1, math.ceil(spacing / h0 - 1e-9))
        mesh["fine_element_size"] = float(f"{spacing / n:.12g}")
        chosen.append(f"track.mesh.fine_element_size = {spacing / n:.6g} m ({n} per bay)")
    if "solver.reinjection_interval" not in given and not _divides(
        spacing, solver["reinjection_interval"]
    ):
        r0 = float(defaults["solver"]["reinjection_interval"])
        n = max(1, round(r0 / spacing))
        solver["reinjection_interval"] = float(f"{n * spacing:.12g}")
        chosen.append(f"solver.reinjection_interval = {n * spacing:.6g} m ({n} sleeper bays)")
    if chosen:
        import logging

        logging.getLogger("hsrdyna").info(
            "track.support = 'discrete' with sleepers %.6g m apart: %s (unset keys follow the "
            "support; set them to choose)",
            spacing,
            ", ".join(chosen),
        )


def _divides(part: float, whole: float) -> bool:
    """``whole`` is a whole multiple (>= 1) of ``part``."""
    ratio = whole / part
    return round(ratio) >= 1 and abs(ratio - round(ratio)) <= 1e-9 * max(1.0, ratio)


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
    path: str | Path | Sequence[str | Path] | None = None,
    overrides: Mapping[str, Any] | None = None,
) -> Config:
    """Load, validate and freeze a configuration.

    Parameters
    ----------
    path : str or Path or list of them, optional
        YAML file; ``None`` gives the defaults (docs/model.md §8). Keys left out of the file
        take their defaults. A list of files combines them in order, as Snakemake combines
        its ``--configfile`` files: nested sections key by key, a later file's value (lists
        included) replacing an earlier one's.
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
    overrides = _check_overrides_type(overrides)
    if isinstance(path, list | tuple):
        data: Any = {}
        for one in path:  # several files combine in order, later keys winning
            part = _read_config_file(one)
            if part is not None:
                _merge(data, part)
        return config_from_dict(data, overrides)
    return config_from_dict(_read_config_file(path), overrides)


def _read_config_file(path: Any) -> Any:
    """The data of one config file given to :func:`load_config` (None for no file)."""
    data: Any = None
    if path is not None:
        if isinstance(path, Mapping):
            raise ConfigTypeError(
                "load_config(path) takes a YAML file; for a mapping use "
                "hsrdyna.config.loader.config_from_dict(data, overrides)"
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
    return data
