"""Configuration: defaults, YAML 1.2 numbers, dotted overrides, and clear refusals."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import hsrdyna
from hsrdyna.config.loader import default_config_dict, load_config
from hsrdyna.config.yamlio import read_yaml
from hsrdyna.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]


def test_shipped_config_equals_schema_defaults():
    assert load_config(ROOT / "config" / "config.yaml") == load_config()


def test_schema_link_is_the_package_schema():
    assert (
        ROOT / "config" / "schema.yaml"
    ).resolve() == hsrdyna.config.loader.SCHEMA_PATH.resolve()


def test_every_schema_key_has_description_and_default():
    def walk(node, path):
        if node.get("type") == "object" and "properties" in node:
            for k, v in node["properties"].items():
                walk(v, [*path, k])
        else:
            assert "description" in node and "default" in node, ".".join(path)

    walk(hsrdyna.config.loader.schema(), [])


def test_model_md_defaults(cfg):
    v = cfg.vehicle
    assert (v.car_body_mass, v.bogie_mass, v.wheelset_mass) == (24000, 3040, 2003)
    assert (v.primary_stiffness, v.secondary_damping) == (1.4e6, 4.0e4)
    assert cfg.track.foundation.stiffness == 6.0e7
    assert cfg.contact.hertz_constant is None
    assert len(cfg.study.speeds_kmh) == 31 and cfg.study.speeds_kmh[0] == 100
    assert len(cfg.study.wavelengths_m) * len(cfg.study.amplitudes_mm) == 16


@pytest.mark.parametrize("text", ["1.34e6", "6.0e7", "1e6", "-2.5E-3", "3."])
def test_yaml_12_exponents_are_floats(text):
    value = read_yaml(f"x: {text}")["x"]
    assert isinstance(value, float) and value == float(text)


def test_yaml_file_with_unsigned_exponents(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text(
        "track:\n  foundation:\n    stiffness: 8.0e7\nvehicle:\n  car_body_pitch_inertia: 1.5e6\n"
    )
    c = load_config(p)
    assert c.track.foundation.stiffness == 8.0e7
    assert c.vehicle.car_body_pitch_inertia == 1.5e6
    assert c.vehicle.car_body_mass == 24000  # untouched keys keep their defaults


def test_dotted_overrides_parse_values_as_yaml():
    c = load_config(overrides={"track.foundation.stiffness": "8e7", "solver.mode": "fixed"})
    assert c.track.foundation.stiffness == 8e7 and c.solver.mode == "fixed"
    c2 = c.replace({"study.speeds_kmh": "[150, 250]"})
    assert c2.study.speeds_kmh == (150.0, 250.0)


def test_config_round_trips_through_its_yaml():
    c = load_config(overrides={"contact.hertz_constant": 9e10})
    assert hsrdyna.config.loader.config_from_dict(read_yaml(c.to_yaml())) == c


@pytest.mark.parametrize(
    ("overrides", "key", "fragment"),
    [
        ({"vehicle.car_body_masss": 1.0}, "vehicle.car_body_masss", "unknown config key"),
        ({"track.foundation.stiffness": -6e7}, "track.foundation.stiffness", "minimum"),
        ({"vehicle.wheelset_mass": 0}, "vehicle.wheelset_mass", "minimum"),
        ({"solver.time_step": "fast"}, "solver.time_step", "not of type"),
        ({"solver.time_step": math.nan}, "solver.time_step", "finite"),
        ({"track.rail.youngs_modulus": math.inf}, "track.rail.youngs_modulus", "finite"),
        ({"study.amplitudes_mm": [0.5, -1]}, "study.amplitudes_mm[1]", "minimum"),
        ({"study.speeds_kmh": [0, 100]}, "study.speeds_kmh[0]", "minimum"),
        ({"solver.mode": "moving"}, "solver.mode", "one of"),
        ({"solver.max_iterations": 2.5}, "solver.max_iterations", "not of type"),
        ({"track.mesh.coarse_element_size": 0.6}, "track.mesh.coarse_element_size", "multiple"),
        ({"solver.reinjection_interval": 1.1}, "solver.reinjection_interval", "multiple"),
        ({"vehicle.wheelbase_half": 10.0}, "vehicle.wheelbase_half", "smaller than"),
        ({"track.mesh.window_length": 30.0}, "track.mesh.window_length", "too short"),
    ],
)
def test_bad_values_are_refused_naming_the_key(overrides, key, fragment):
    with pytest.raises(ConfigError) as err:
        load_config(overrides=overrides)
    msg = str(err.value)
    assert f"'{key}'" in msg and fragment in msg


def test_unknown_key_in_a_file_is_refused(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("track:\n  foundation:\n    stifness: 8e7\n")
    with pytest.raises(ConfigError, match="unknown config key 'track.foundation.stifness'"):
        load_config(p)


def test_defaults_dict_is_a_fresh_copy():
    d = default_config_dict()
    d["vehicle"]["car_body_mass"] = -1
    assert default_config_dict()["vehicle"]["car_body_mass"] == 24000
