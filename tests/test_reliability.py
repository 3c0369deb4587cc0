"""Reliability: YAML 1.2 configs, a Python API that says what it wants, and refusals of cases
the model cannot compute (resolution, rough zone not crossed, run size, steady vs run)."""

from __future__ import annotations

import itertools
import math
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import hsrdyna
from hsrdyna.config.loader import load_config
from hsrdyna.config.yamlio import dump_yaml, read_yaml
from hsrdyna.errors import ConfigError, ConfigTypeError
from hsrdyna.model import limits
from hsrdyna.model.build import build_model
from hsrdyna.steady.coupled import linear_steady_state

SRC = Path(__file__).resolve().parents[1] / "src"
#: a short run: wheel 1 starts at 10.85 m, a 1.5 m rough zone just ahead of it
SHORT = {
    "irregularity.rough_start": 11.5,
    "irregularity.rough_length": 1.5,
    "scenario.run_out": 0.5,
}


# ------------------------------------------------------------------------------ YAML 1.2
def _load_text(tmp_path: Path, text: str | bytes) -> hsrdyna.Config:
    p = tmp_path / "c.yaml"
    p.write_bytes(text if isinstance(text, bytes) else text.encode())
    return load_config(p)


@pytest.mark.parametrize(("text", "value"), [("010", 10), ("007", 7), ("0o12", 10)])
def test_yaml_leading_zero_integer_reads_as_decimal(tmp_path, text, value):
    assert _load_text(tmp_path, f"solver:\n  max_iterations: {text}\n").solver.max_iterations == (
        value
    )


@pytest.mark.parametrize(
    ("key", "text"),
    [
        ("vehicle.car_body_mass", "1:30"),
        ("track.foundation.damping", "2:10:00"),
        ("irregularity.end_at_zero_crossing", "yes"),
        ("solver.mode", "1:1"),
    ],
)
def test_yaml_11_values_are_strings_refused_naming_the_key(tmp_path, key, text):
    section, *rest = key.split(".")
    body = f"{section}:\n" + "".join(
        f"{'  ' * (i + 1)}{k}:" + ("\n" if i < len(rest) - 1 else f" {text}\n")
        for i, k in enumerate(rest)
    )
    with pytest.raises(ConfigError, match=f"'{key}'") as err:
        _load_text(tmp_path, body)
    assert text in str(err.value)


@pytest.mark.parametrize("text", ["1.34e6", "6.0e7", "7E5", "2.5e-4", "-3.0e+2"])
def test_yaml_exponents_without_sign_or_dot_are_floats(text):
    value = read_yaml(f"x: {text}")["x"]
    assert isinstance(value, float) and value == float(text)


def test_duplicated_section_is_refused_naming_key_and_line(tmp_path):
    text = "vehicle:\n  car_body_mass: 30000\nsolver:\n  mode: fixed\nvehicle:\n  bogie_mass: 1\n"
    with pytest.raises(ConfigError, match=r"duplicate key 'vehicle' at line 5"):
        _load_text(tmp_path, text)


def test_duplicated_nested_key_is_refused_naming_key_and_line(tmp_path):
    text = "track:\n  foundation:\n    stiffness: 8e7\n    damping: 1\n    stiffness: 9e7\n"
    with pytest.raises(ConfigError, match=r"duplicate key 'track.foundation.stiffness' at line 5"):
        _load_text(tmp_path, text)


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "binary"),
        ("vehicle:\n  car_body_mass: 2e4 # caf\u00e9\n".encode("latin-1"), "not UTF-8"),
        (b"\xff\xfe\x00v\x00e", "binary"),
    ],
)
def test_binary_or_non_utf8_file_gives_a_config_error(tmp_path, content, fragment):
    with pytest.raises(ConfigError, match=fragment) as err:
        _load_text(tmp_path, content)
    assert "c.yaml" in str(err.value)


def test_invalid_yaml_gives_a_config_error_with_the_line(tmp_path):
    with pytest.raises(ConfigError, match=r"not valid YAML: .* at line \d+, column \d+"):
        _load_text(tmp_path, "solver:\n  mode: [window\n")


def test_read_yaml_reads_paths_bytes_and_text_alike(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("a: 010\nb: 1.5e3\n")
    assert (
        read_yaml(p)
        == read_yaml(p.read_bytes())
        == read_yaml(p.read_text())
        == {"a": 10, "b": 1500.0}
    )
    with pytest.raises(ConfigTypeError):
        read_yaml(12)  # type: ignore[arg-type]


def test_set_values_follow_yaml_12():
    c = load_config(overrides={"solver.max_iterations": "010", "vehicle.wheelset_mass": "2.1e3"})
    assert c.solver.max_iterations == 10 and c.vehicle.wheelset_mass == 2100.0
    with pytest.raises(ConfigError, match="'vehicle.car_body_mass' = '1:30'"):
        load_config(overrides={"vehicle.car_body_mass": "1:30"})


def test_dump_yaml_of_the_default_config_is_stable_and_reads_back():
    d = hsrdyna.config.loader.default_config_dict()
    text = dump_yaml(d)
    assert text == dump_yaml(hsrdyna.config.loader.default_config_dict())
    assert "car_body_pitch_inertia: 1340000.0" in text and "tolerance: 1.0e-10" in text
    assert read_yaml(text) == d


# ------------------------------------------------------------------------------ Python API
def test_simulate_accepts_a_mapping_as_a_partial_config():
    partial = {
        "irregularity": {"rough_start": 11.5, "rough_length": 1.5},
        "scenario": {"run_out": 0.5},
    }
    ds = hsrdyna.simulate(
        partial, speed_kmh=300, wavelength_m=1.0, amplitude_mm=0.5, progress=False
    )
    ref = hsrdyna.simulate(
        load_config(overrides=SHORT),
        speed_kmh=300,
        wavelength_m=1.0,
        amplitude_mm=0.5,
        progress=False,
    )
    assert np.array_equal(ds.contact_force.values, ref.contact_force.values)


@pytest.mark.parametrize("config", [["solver.mode=fixed"], 3, b"solver: {}"])
def test_simulate_refuses_a_config_of_the_wrong_type(config):
    with pytest.raises(TypeError, match="simulate\\(config\\)"):
        hsrdyna.simulate(config, speed_kmh=200, wavelength_m=1.0, amplitude_mm=0.5)


@pytest.mark.parametrize("overrides", [["solver.mode=fixed"], "solver.mode=fixed", 5])
def test_load_config_refuses_overrides_that_are_not_a_mapping(overrides):
    with pytest.raises(TypeError, match="overrides must be a mapping") as err:
        load_config(overrides=overrides)
    assert isinstance(err.value, ConfigError)


def test_load_config_refuses_a_mapping_as_path_pointing_to_config_from_dict():
    with pytest.raises(TypeError, match="config_from_dict"):
        load_config({"solver": {"mode": "fixed"}})  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("speed_kmh", True),
        ("speed_kmh", "200"),
        ("wavelength_m", False),
        ("amplitude_mm", "0.5"),
        ("speed_kmh", None),
        ("wavelength_m", [1.0]),
        ("amplitude_mm", np.array([0.5])),
    ],
)
def test_case_values_of_the_wrong_type_are_refused_naming_the_parameter(cfg, name, value):
    case = {"speed_kmh": 200.0, "wavelength_m": 1.0, "amplitude_mm": 0.5, name: value}
    with pytest.raises(TypeError, match=f"^{name} = ") as err:
        hsrdyna.simulate(cfg, **case)
    assert isinstance(err.value, ConfigError)
    with pytest.raises(TypeError, match=f"^{name} = "):
        linear_steady_state(cfg, *case.values())


def test_numpy_scalars_are_accepted_as_case_values_and_overrides(cfg):
    a = build_model(cfg, np.float32(250.0), np.int64(1), np.float64(0.5))
    b = build_model(cfg, 250.0, 1.0, 0.5)
    assert (a.speed, a.wavelength_m, a.amplitude_mm, a.n_steps) == (
        b.speed,
        b.wavelength_m,
        b.amplitude_mm,
        b.n_steps,
    )
    c = load_config(
        overrides={
            "solver.max_iterations": np.int64(30),
            "study.speeds_kmh": np.array([150, 250]),
            "study.amplitudes_mm": (0.5, 1.0),
            "track.foundation.stiffness": np.float32(8e7),
        }
    )
    assert c.solver.max_iterations == 30 and type(c.solver.max_iterations) is int
    assert c.study.speeds_kmh == (150.0, 250.0) and c.study.amplitudes_mm == (0.5, 1.0)


def test_bools_are_not_numbers_in_a_config():
    with pytest.raises(ConfigError, match="'solver.time_step' = True"):
        load_config(overrides={"solver.time_step": True})
    with pytest.raises(ConfigError, match="'solver.max_iterations' = False"):
        load_config(overrides={"solver.max_iterations": False})


def test_a_section_given_as_override_is_merged_key_by_key():
    c = load_config(overrides={"solver": {"mode": "fixed"}})
    assert c.solver.mode == "fixed" and c.solver.time_step == 5e-5
    with pytest.raises(ConfigError, match="unknown config key 'solver.moed'"):
        load_config(overrides={"solver": {"moed": "fixed"}})


# ------------------------------------------------------------------------------ resolution
def test_whole_default_grid_is_accepted_without_warnings(cfg):
    s = cfg.study
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for v, lam, a in itertools.product(s.speeds_kmh, s.wavelengths_m, s.amplitudes_mm):
            assert build_model(cfg, v, lam, a).warnings == ()


@pytest.mark.parametrize(
    ("overrides", "case", "key", "limit"),
    [
        ({"solver.time_step": 4e-4}, (350, 1.2, 0.5), "solver.time_step", "limit of 20"),
        ({"solver.time_step": 2.5e-4}, (380, 0.35, 0.3), "solver.time_step", "limit of 20"),
        (
            {"track.mesh.fine_element_size": 1.0},
            (250, 0.75, 0.5),
            "track.mesh.fine_element_size",
            "limit of 5",
        ),
        (
            {"track.mesh.fine_element_size": 0.5, "track.mesh.coarse_element_size": 1.0},
            (150, 0.08, 0.05),
            "track.mesh.fine_element_size",
            "limit of 5",
        ),
        (
            {"track.mesh.window_length": 30.0, "track.mesh.end_margin": 1.0},
            (220, 1.3, 0.4),
            "track.mesh.window_length",
            "limit of 8",
        ),
        (
            {"track.mesh.fine_zone_margin": 3.0, "track.mesh.coarse_element_size": 2.0},
            (220, 1.3, 0.4),
            "track.mesh.fine_zone_margin",
            "limit of 8",
        ),
    ],
)
def test_unresolved_case_is_refused_naming_key_value_and_limit(cfg, overrides, case, key, limit):
    c = cfg.replace(overrides)
    with pytest.raises(ConfigError, match="unresolved case") as err:
        build_model(c, *case)
    msg = str(err.value)
    assert f"'{key}' = " in msg and limit in msg and "allow_unresolved" in msg


def test_allow_unresolved_runs_with_a_stored_warning(cfg):
    c = cfg.replace(
        {
            **SHORT,
            "track.mesh.window_length": 29.0,
            "track.mesh.end_margin": 0.5,
            "solver.allow_unresolved": True,
        }
    )
    with pytest.warns(limits.UnresolvedInputWarning, match="track.mesh.window_length"):
        ds = hsrdyna.simulate(c, speed_kmh=260, wavelength_m=0.9, amplitude_mm=0.4, progress=False)
    assert "track.mesh.window_length" in ds.attrs["warnings"]
    resolved = hsrdyna.simulate(
        cfg.replace(SHORT), speed_kmh=260, wavelength_m=0.9, amplitude_mm=0.4, progress=False
    )
    assert "warnings" not in resolved.attrs


def test_short_fine_zone_is_accepted_with_resolving_coarse_elements(cfg):
    build_model(cfg.replace({"track.mesh.fine_zone_margin": 0.0}), 220, 1.3, 0.4)
    build_model(cfg.replace({"track.mesh.coarse_element_size": 4.0}), 220, 1.3, 0.4)


def test_short_window_that_used_to_run_wrong_is_refused(cfg):
    # 26 m window with a small end margin: window mode gave a DAF several times fixed mode's
    c = cfg.replace({"track.mesh.window_length": 26.0, "track.mesh.end_margin": 0.2})
    with pytest.raises(ConfigError, match="track.mesh.window_length' = 26 m"):
        build_model(c, 310, 1.1, 0.6)


def test_limits_are_at_the_measured_edges(cfg):
    # the time step limit: exactly 20 steps per shortest period passes, 19 is refused
    t = min(1.0 / (300 / 3.6), limits.hertz_period(cfg))
    build_model(cfg.replace({"solver.time_step": t / 20}), 300, 1.0, 0.5)
    with pytest.raises(ConfigError, match="solver.time_step"):
        build_model(cfg.replace({"solver.time_step": t / 19}), 300, 1.0, 0.5)


# ------------------------------------------------------------------------------ crossing
@pytest.mark.parametrize(
    ("start", "length", "how"),
    [
        (5.0, 30.0, "miss its first part"),
        (-40.0, 12.0, "never reach it"),
        (10.0, 3.0, "misses its first part"),
        (-3.0, 20.0, "miss its first part"),
    ],
)
def test_rough_zone_not_crossed_by_every_wheel_is_refused(cfg, start, length, how):
    c = cfg.replace({"irregularity.rough_start": start, "irregularity.rough_length": length})
    with pytest.raises(ConfigError, match="irregularity.rough_start") as err:
        build_model(c, 240, 1.0, 0.5)
    msg = str(err.value)
    assert "10.85" in msg and how in msg and "wheel 1" in msg


def test_rough_zone_at_the_leading_wheel_and_flat_track_are_accepted(cfg):
    build_model(cfg.replace({"irregularity.rough_start": 10.85}), 240, 1.0, 0.5)
    build_model(cfg.replace({"irregularity.rough_start": -5.0}), 240, 1.0, 0.0)


# ------------------------------------------------------------------------------ run size
def test_tiny_speed_is_refused_by_max_steps_before_any_work(cfg):
    with pytest.raises(ConfigError, match=r"solver.max_steps = 5,000,000") as err:
        build_model(cfg, 0.3, 1.0, 0.5)
    assert "speed_kmh = 0.3" in str(err.value)
    # the limit can be raised
    m = build_model(cfg.replace({"solver.max_steps": 20_000_000}), 0.3, 1.0, 0.5)
    assert m.n_steps > 5_000_000


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"output.snapshot_spacing": 1e-9}, "output.snapshot_spacing"),
        (
            {
                "output.sample_interval": None,
                "irregularity.rough_length": 40000.0,
                "solver.max_steps": 10**9,
            },
            "output.sample_interval",
        ),
        (
            {"track.mesh.fine_element_size": 1e-6, "track.mesh.coarse_element_size": 1.0},
            "track.mesh.fine_element_size",
        ),
        (
            {
                "solver.mode": "fixed",
                "irregularity.rough_length": 5e5,
                "output.sample_interval": 1.0,
                "solver.max_steps": 10**10,
                "solver.max_dof_steps": 1e20,
            },
            "track.mesh.fine_element_size",
        ),
    ],
)
def test_run_too_large_for_memory_is_refused_naming_the_key(cfg, overrides, key):
    with pytest.raises(ConfigError, match="output.max_memory_mb = 1024 MiB") as err:
        build_model(cfg.replace(overrides), 200, 1.0, 0.5)
    assert f"'{key}'" in str(err.value)


@pytest.mark.parametrize(("mode", "length"), [("fixed", 8e3), ("fixed", 2e3)])
def test_run_that_would_take_hours_is_refused_by_its_work(cfg, mode, length):
    c = cfg.replace({"solver.mode": mode, "irregularity.rough_length": length})
    with pytest.raises(ConfigError, match="solver.max_dof_steps = 1e[+]10") as err:
        build_model(c, 120, 1.0, 0.5)
    assert "'solver.mode' = 'fixed'" in str(err.value)
    build_model(c.replace({"solver.max_dof_steps": 1e12}), 120, 1.0, 0.5)


def test_memory_limit_can_be_raised_and_estimate_matches_a_real_run(cfg):
    c = cfg.replace({**SHORT, "output.sample_interval": None})
    m = build_model(c, 280, 1.0, 0.5)
    size = limits.estimate_run_size(c, 280, m.vehicle.wheel_offsets, m.n_steps)
    ds = hsrdyna.simulate(c, speed_kmh=280, wavelength_m=1.0, amplitude_mm=0.5, progress=False)
    stored = sum(
        ds[v].nbytes
        for v in (
            "time",
            "contact_force",
            "wheel_displacement",
            "rail_displacement_at_wheel",
            "irregularity_at_wheel",
            "car_body_acceleration",  # stored too (issue 23: the estimate counts them)
            "bogie_acceleration",
        )
    )
    assert size.history_bytes == stored
    assert abs(size.rail_dofs - m.mesh.n_dof) <= 6
    tight = c.replace({"output.max_memory_mb": size.total_bytes / 2**20 / 2})
    with pytest.raises(ConfigError, match="output.max_memory_mb"):
        build_model(tight, 280, 1.0, 0.5)


# ------------------------------------------------------------------------------ steady = run
@pytest.mark.parametrize("factor", [1.0, 1.0001, 1.3])
def test_steady_refuses_what_run_refuses_with_the_same_message(cfg, factor):
    v = limits.critical_speed_kmh(cfg) * factor
    with pytest.raises(ConfigError) as run_err:
        build_model(cfg, v, 1.0, 0.5)
    with pytest.raises(ConfigError) as steady_err:
        linear_steady_state(cfg, v, 1.0, 0.5)
    assert str(run_err.value) == str(steady_err.value)
    assert "critical speed" in str(run_err.value) and "speed_kmh" in str(run_err.value)


def test_steady_refuses_on_a_soft_track_like_run(cfg):
    soft = cfg.replace({"track.foundation.stiffness": 2e6})  # v_cr about 1200 km/h
    v = 0.99 * limits.critical_speed_kmh(soft)
    linear_steady_state(soft, v, 1.0, 0.1)
    for bad in (1.01 * limits.critical_speed_kmh(soft), math.inf, -5.0):
        with pytest.raises(ConfigError, match="speed_kmh"):
            linear_steady_state(soft, bad, 1.0, 0.1)
        with pytest.raises(ConfigError, match="speed_kmh"):
            build_model(soft, bad, 1.0, 0.1)


# ------------------------------------------------------------------------------ no file left
@pytest.mark.parametrize(
    "args",
    [
        ["--set", "solver.time_step=1e-3"],
        ["--set", "irregularity.rough_start=3"],
        ["--set", "output.snapshot_spacing=1e-9"],
        ["--speed-kmh", "0.2"],
    ],
)
def test_cli_refusal_exits_2_and_writes_no_file(tmp_path, args):
    out = tmp_path / "sub" / "case.nc"
    base = ["--speed-kmh", "260", "--wavelength-m", "1.0", "--amplitude-mm", "0.5"]
    if args[0] == "--speed-kmh":
        base[1] = args[1]
        args = []
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    cmd = [sys.executable, "-m", "hsrdyna.cli", "run", *base, *args, "-o", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=tmp_path, timeout=300)
    assert r.returncode == 2, r.stderr
    assert not out.exists() and not list(tmp_path.rglob("*.nc*"))


# ------------------------------------------------------------------------------ check_model
def test_check_model_refuses_what_build_model_refuses_without_building(cfg):
    from hsrdyna.model.build import check_model

    bad = [
        (cfg.replace({"solver.time_step": 6e-4}), (330, 0.8, 0.5)),
        (cfg.replace({"irregularity.rough_start": 2.0}), (330, 0.8, 0.5)),
        (cfg.replace({"output.snapshot_spacing": 1e-8}), (330, 0.8, 0.5)),
        (cfg, (3500, 0.8, 0.5)),
    ]
    for c, case in bad:
        with pytest.raises(ConfigError) as a:
            check_model(c, *case)
        with pytest.raises(ConfigError) as b:
            build_model(c, *case)
        assert str(a.value) == str(b.value)
    ok = check_model(cfg, 330, 0.8, 0.5)
    model = build_model(cfg, 330, 0.8, 0.5)
    assert (ok.n_steps, ok.end_position, ok.warnings) == (
        model.n_steps,
        model.end_position,
        model.warnings,
    )
    waived = check_model(
        cfg.replace({"solver.time_step": 6e-4, "solver.allow_unresolved": True}),
        330,
        0.8,
        0.5,
        warn=False,
    )
    assert len(waived.warnings) == 1 and "solver.time_step" in waived.warnings[0]


@pytest.mark.parametrize(
    "grid",
    [{"speeds_kmh": ["150"]}, {"wavelengths_m": [1.0, True]}, {"amplitudes_mm": ["0.2"]}],
)
def test_steady_grid_refuses_strings_and_bools_as_numbers(cfg, grid):
    from hsrdyna.steady.coupled import steady_state_grid

    with pytest.raises(ConfigTypeError, match="must be a finite number"):
        steady_state_grid(cfg, **grid)


def test_steady_refuses_a_config_of_the_wrong_type():
    with pytest.raises(ConfigTypeError, match="expected a hsrdyna.Config"):
        linear_steady_state({"solver": {}}, 200.0, 1.0, 0.5)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (b"solver:\n  mode: fixed\nsolver:\n  time_step: 1.0e-4\n", "duplicate key 'solver'"),
        (b"\x00\x01\x02binary", "binary"),
        (b"vehicle:\n  car_body_mass: 1:30\n", "'vehicle.car_body_mass' = '1:30'"),
    ],
)
def test_cli_refuses_a_bad_config_file_with_exit_2_and_no_file(tmp_path, content, fragment):
    config = tmp_path / "bad.yaml"
    config.write_bytes(content)
    out = tmp_path / "case.nc"
    case = ["--speed-kmh", "250", "--wavelength-m", "1", "--amplitude-mm", "0.5"]
    cmd = [
        sys.executable,
        "-m",
        "hsrdyna.cli",
        "run",
        "--config",
        str(config),
        *case,
        "-o",
        str(out),
    ]
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=tmp_path, timeout=300)
    assert r.returncode == 2 and fragment in r.stderr and "Traceback" not in r.stderr
    assert not out.exists()


def test_run_ending_behind_its_start_is_refused_with_the_values(cfg):
    c = cfg.replace(
        {
            "irregularity.rough_start": -60.0,
            "irregularity.rough_length": 2.0,
            "scenario.run_out": 0.0,
        }
    )
    with pytest.raises(ConfigError, match=r"rough_start = -60 m .* behind its start"):
        build_model(c, 200, 1.0, 0.0)
