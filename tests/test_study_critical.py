"""The critical speed in studies: list-entry config keys (``soil.layers[0].shear_wave_speed``)
as overrides and study axes, the critical speed of each soil of a study computed once, and a
study over the top layer's shear wave speed through the real workflow."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

import hsrdyna
from hsrdyna.config.loader import split_key
from hsrdyna.errors import ConfigError
from hsrdyna.study import soil_axis_figure_keys
from hsrdyna.study.critical import critical_speed_lines, critical_speed_rows

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "tiny.yaml"
TOP_CS = "soil.layers[0].shear_wave_speed"
TWO_LAYERS = [
    {
        "thickness": 3.0,
        "shear_wave_speed": 100.0,
        "compression_wave_speed": 400.0,
        "density": 1700.0,
        "damping_ratio": 0.04,
    },
    {
        "thickness": None,
        "shear_wave_speed": 250.0,
        "compression_wave_speed": 500.0,
        "density": 1900.0,
        "damping_ratio": 0.03,
    },
]


def test_split_key():
    assert split_key("track.foundation.stiffness") == ["track", "foundation", "stiffness"]
    assert split_key(TOP_CS) == ["soil", "layers", 0, "shear_wave_speed"]
    assert split_key("a.b[2][3].c") == ["a", "b", 2, 3, "c"]
    for bad in ("soil.layers[].x", "soil.layers[-1].x", "soil.layers[0]x.y", "soil..x", "a.b[1"):
        with pytest.raises(ConfigError, match="config key"):
            split_key(bad)


def test_list_entry_override():
    cfg = hsrdyna.load_config(overrides={"soil.layers": TWO_LAYERS, "soil.layers[1].density": 2000})
    assert cfg.soil.layers[1].density == 2000.0 and cfg.soil.layers[0].density == 1700.0
    with pytest.raises(ConfigError, match=r"soil.layers\[2\].*out of range.*2 entries"):
        cfg.replace({"soil.layers[2].density": 1.0})
    with pytest.raises(ConfigError, match=r"track.rail\[0\].*not a list"):
        cfg.replace({"track.rail[0]": 1.0})
    with pytest.raises(ConfigError, match=r"unknown config key 'soil.layers\[0\].speed'"):
        cfg.replace({"soil.layers[0].speed": 1.0})
    # the physics checks still name the key
    with pytest.raises(ConfigError, match=r"soil.layers\[0\].compression_wave_speed"):
        cfg.replace({TOP_CS: 300.0})


def test_list_entry_study_axis():
    from hsrdyna.study import study_axes, study_grid
    from hsrdyna.study.table import axis_column

    cfg = hsrdyna.load_config(overrides={"study.axes": {TOP_CS: [150, 200]}})
    assert study_axes(cfg) == {TOP_CS: [150.0, 200.0]}
    assert axis_column(TOP_CS) == (f"{TOP_CS}_m_per_s", "m/s")
    case = study_grid(cfg)[0]
    assert f"{TOP_CS}~150.0/speed_kmh~" in case.path().as_posix()
    assert case.config(cfg).soil.layers[0].shear_wave_speed == 150.0
    assert soil_axis_figure_keys(cfg) == [TOP_CS]
    assert soil_axis_figure_keys(hsrdyna.load_config()) == []
    with pytest.raises(ConfigError, match=r"study.axes.soil.layers\[1\].*out of range"):
        study_axes(hsrdyna.load_config(overrides={"study.axes": {"soil.layers[1].density": [1]}}))


def test_critical_speed_rows_once_per_soil():
    """Rows per combination of the soil and track axes only (the amplitude-like axes of the
    vehicle do not multiply them), each equal to the direct critical speed."""
    from hsrdyna.soil.moving_load import TrackOnSoil, critical_speed

    cfg = hsrdyna.load_config(
        overrides={
            "study.speeds_kmh": [200, 320],
            "study.axes": {TOP_CS: [200, 250], "vehicle.wheelset_mass": [1500, 2003]},
        }
    )
    rows = critical_speed_rows(cfg)
    assert [r["settings"] for r in rows] == [{TOP_CS: 200.0}, {TOP_CS: 250.0}]
    direct = critical_speed(TrackOnSoil.from_config(cfg.replace({TOP_CS: 250.0}))) * 3.6
    assert rows[1]["critical_speed_kmh"] == pytest.approx(direct, rel=1e-12)
    assert rows[1]["critical_speed_kmh"] == pytest.approx(800.8, rel=2e-3)  # docs/critical_speed.md
    assert rows[0]["critical_speed_kmh"] < rows[1]["critical_speed_kmh"]
    for r in rows:
        assert r["v_max_kmh"] == 320.0 and r["note"] == ""
        assert r["v_max_over_v_cr"] == pytest.approx(320.0 / r["critical_speed_kmh"])
        assert r["v_max_over_c_min"] == pytest.approx(320.0 / 3.6 / r["c_min_m_s"])
    text = "\n".join(critical_speed_lines(rows))
    assert "V_max / v_cr" in text and f"| {TOP_CS} |" in text
    assert f"{320.0 / rows[0]['critical_speed_kmh']:.3f}" in text


def test_critical_speed_figure(tmp_path):
    from hsrdyna.plot.critical_speed import critical_speed_axis_figure

    rows = [
        {
            "settings": {TOP_CS: x},
            "critical_speed_kmh": 3 * x,
            "c_min_m_s": 0.9 * x,
            "v_max_kmh": 320.0,
            "v_max_over_v_cr": 0,
            "v_max_over_c_min": 0,
            "note": "",
        }
        for x in (100.0, 200.0)
    ]
    fig = critical_speed_axis_figure(rows, TOP_CS)
    assert len(fig.axes[0].lines) == 3
    assert fig.axes[0].get_xlabel() == f"{TOP_CS} [m/s]"
    with pytest.raises(ValueError, match="not a soil axis"):
        critical_speed_axis_figure(rows, "soil.track_width")


@pytest.mark.slow
def test_soil_study_through_the_workflow(tmp_path):
    """A study over the top layer's shear wave speed (one speed, one amplitude): its critical
    speeds (once per soil, JSON) and their figure; no summary (not the paper's study)."""
    data = {
        "soil": {"layers": TWO_LAYERS},
        "study": {
            "name": "soil",
            "speeds_kmh": [300],
            "amplitudes_mm": [1.0],
            "axes": {TOP_CS: [80, 120]},
        },
    }
    path = tmp_path / "soil.yaml"
    path.write_text(yaml.safe_dump(data))
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "--cores",
        "1",
        "-s",
        str(ROOT / "Snakefile"),
        "-d",
        str(tmp_path),
        "--configfile",
        str(TINY),
        str(path),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    results = tmp_path / "results" / "soil"
    rows = json.loads((results / "critical_speeds.json").read_text())
    assert [r["settings"] for r in rows] == [{TOP_CS: 80.0}, {TOP_CS: 120.0}]
    cfg = hsrdyna.load_config(TINY, {"soil.layers": TWO_LAYERS, TOP_CS: 80.0})
    from hsrdyna.soil.moving_load import TrackOnSoil, critical_speed

    direct = critical_speed(TrackOnSoil.from_config(cfg)) * 3.6
    assert rows[0]["critical_speed_kmh"] == pytest.approx(direct, rel=1e-9)
    assert rows[0]["critical_speed_kmh"] < rows[1]["critical_speed_kmh"]
    assert (results / "figures" / f"critical_speed_vs_{TOP_CS}.png").is_file()
    assert (results / "figures" / f"daf_vs_{TOP_CS}.png").is_file()
    text = proc.stdout + proc.stderr
    assert text.count("Critical speed of each soil of the study") == 1
