"""``hsrdyna soil`` and ``hsrdyna critical-speed``: the JSON objects (keys, rows, values
against the Python functions), the ``--speeds-kmh`` ranges and their refusals, ``--figure``,
and a valid stiff-crust soil answered without a traceback."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hsrdyna.cli import main
from hsrdyna.cli.ground import parse_speed_range
from hsrdyna.config import load_config
from hsrdyna.errors import ConfigError

CRITICAL_SPEED_KEYS = ["speed_kmh", "rail_displacement_max_m", "critical_speed_kmh", "c_min_m_s"]


def _strict_json(text: str):
    def refuse(name: str):
        raise AssertionError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


# --------------------------------------------------------------------------------------------
# --speeds-kmh
def test_speed_range_start_stop_step():
    v = parse_speed_range("50:500:10")
    assert len(v) == 46 and v[0] == 50.0 and v[-1] == 500.0
    np.testing.assert_allclose(np.diff(v), 10.0)
    assert parse_speed_range("100:100:10") == [100.0]
    assert parse_speed_range("100:125:10") == [100.0, 110.0, 120.0]  # stop not on the grid
    assert parse_speed_range("0.1:0.3:0.1") == pytest.approx([0.1, 0.2, 0.3])  # rounding
    assert parse_speed_range("100,200, 300") == [100.0, 200.0, 300.0]
    assert parse_speed_range("250") == [250.0]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("50:500", "START:STOP:STEP"),
        ("50:500:10:1", "START:STOP:STEP"),
        ("a:500:10", "'a' is not a number"),
        ("50:500:0", "STEP > 0"),
        ("50:500:-10", "finite and >= 0"),
        ("500:50:10", "STOP >= START"),
        ("-10:50:10", "finite and >= 0"),
        ("nan:50:10", "finite and >= 0"),
        ("50:inf:10", "finite and >= 0"),
        ("0:100000:1", "at most 10000"),
        ("", "no speed given"),
        (",", "no speed given"),
        ("100,-5", "finite and >= 0"),
        ("100,fast", "'fast' is not a number"),
    ],
)
def test_speed_range_refusals(text, match):
    with pytest.raises(ConfigError, match=match) as err:
        parse_speed_range(text)
    assert "--speeds-kmh" in str(err.value)


def test_bad_speed_range_exits_2_with_one_line(capsys):
    assert main(["critical-speed", "--speeds-kmh", "500:50:10", "--json"]) == 2
    out = capsys.readouterr()
    assert out.out == ""
    assert out.err.strip().splitlines()[-1].startswith("hsrdyna: error: --speeds-kmh")


# --------------------------------------------------------------------------------------------
# critical-speed
def test_critical_speed_json_keys_and_values(capsys):
    from hsrdyna.soil.moving_load import critical_speed_report

    assert main(["critical-speed", "--speeds-kmh", "100:300:100", "--json"]) == 0
    data = _strict_json(capsys.readouterr().out)
    assert list(data) == CRITICAL_SPEED_KEYS
    assert data["speed_kmh"] == [100.0, 200.0, 300.0]
    ref = critical_speed_report(load_config(), [100.0, 200.0, 300.0])
    for key in CRITICAL_SPEED_KEYS:
        np.testing.assert_allclose(data[key], ref[key], rtol=1e-12)
    assert all(u > 0 for u in data["rail_displacement_max_m"])


def test_critical_speed_figure_and_table(tmp_path, capsys):
    fig = tmp_path / "cs.png"
    assert main(["critical-speed", "--speeds-kmh", "100,300", "--figure", str(fig)]) == 0
    out = capsys.readouterr()
    assert fig.is_file() and fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {fig}" in out.err
    assert "critical speed" in out.out and len(out.out.strip().splitlines()) == 4


STIFF_CRUST = (
    "soil:\n  layers:\n"
    "    - {thickness: 1.0, shear_wave_speed: 400.0, compression_wave_speed: 800.0,"
    " density: 2100.0, damping_ratio: 0.02}\n"
    "    - {thickness: null, shear_wave_speed: 80.0, compression_wave_speed: 350.0,"
    " density: 1600.0, damping_ratio: 0.04}\n"
)


@pytest.mark.slow
def test_critical_speed_stiff_crust_over_soft_half_space(tmp_path, capsys):
    """A stiff crust over a softer half-space (the fundamental mode is not trapped at every
    frequency; disba fails on parts of the band): the command answers (measured: c_min
    70.6 m/s, critical speed 284.7 km/h, about 5 s)."""
    path = tmp_path / "crust.yaml"
    path.write_text(STIFF_CRUST)
    assert main(["critical-speed", "--config", str(path), "--speeds-kmh", "200", "--json"]) == 0
    data = _strict_json(capsys.readouterr().out)
    assert 60.0 < data["c_min_m_s"] < 80.0
    assert data["critical_speed_kmh"] == pytest.approx(284.65, rel=5e-3)


# --------------------------------------------------------------------------------------------
# soil
def test_soil_json_rows_are_distances():
    import contextlib
    import io

    from hsrdyna.soil import Soil, lowest_wave_speed, surface_green

    buf = io.StringIO()
    argv = ["soil", "--distance-m", "5", "10", "40", "--frequency-hz", "2", "20", "--json"]
    with contextlib.redirect_stdout(buf):
        assert main(argv) == 0
    data = _strict_json(buf.getvalue())
    assert list(data) == ["distance_m", "frequency_hz", "real", "imag", "c_min_m_s"]
    assert data["distance_m"] == [5.0, 10.0, 40.0] and data["frequency_hz"] == [2.0, 20.0]
    h = np.array(data["real"]) + 1j * np.array(data["imag"])
    assert h.shape == (3, 2)
    cfg = load_config()
    soil = Soil.from_config(cfg.soil)
    ref = surface_green(soil, np.array([5.0, 10.0, 40.0]), np.array([2.0, 20.0]))
    np.testing.assert_allclose(h, ref, rtol=1e-12, atol=0)
    assert data["c_min_m_s"] == pytest.approx(lowest_wave_speed(soil), rel=1e-12)
    assert math.isfinite(data["c_min_m_s"])


def test_soil_table_and_refusal(capsys):
    assert main(["soil", "--distance-m", "10", "--frequency-hz", "5", "50"]) == 0
    out = capsys.readouterr().out
    assert "c_min" in out and len(out.strip().splitlines()) == 5
    assert main(["soil", "--distance-m", "-1", "--frequency-hz", "5"]) == 2
