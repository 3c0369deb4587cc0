"""Bad input for the real-track kinds: each refused with a ConfigError naming the key, through
the Python API (load_config + simulate) and the command line (``hsrdyna run --set``, exit 2),
leaving no file."""

from __future__ import annotations

from pathlib import Path

import pytest

import hsrdyna
from hsrdyna.cli import main
from hsrdyna.errors import ConfigError

RANDOM = {"irregularity.kind": "random"}
NONE = {"irregularity.kind": "none"}

#: name -> (overrides, fragment of the message: the key named)
CASES: dict[str, tuple[dict[str, object], str]] = {
    "unknown spectrum": ({**RANDOM, "irregularity.random.spectrum": "us"}, "random.spectrum"),
    "unknown level": ({**RANDOM, "irregularity.random.level": "medium"}, "random.level"),
    "unknown class": (
        {**RANDOM, "irregularity.random.spectrum": "fra", "irregularity.random.track_class": 7},
        "random.track_class",
    ),
    "fra without class": (
        {**RANDOM, "irregularity.random.spectrum": "fra"},
        "random.track_class",
    ),
    "class with german": ({**RANDOM, "irregularity.random.track_class": 3}, "track_class"),
    "wavelength_min >= wavelength_max": (
        {**RANDOM, "irregularity.random.wavelength_min": 50.0},
        "random.wavelength_min",
    ),
    "wavelength_min too short for the mesh": (
        {**RANDOM, "irregularity.random.wavelength_min": 0.5},
        "4 fine elements",
    ),
    "negative seed": ({**RANDOM, "irregularity.random.seed": -1}, "random.seed"),
    "non-integer seed": ({**RANDOM, "irregularity.random.seed": 1.5}, "random.seed"),
    "string seed": ({**RANDOM, "irregularity.random.seed": "abc"}, "random.seed"),
    "profile without file": ({"irregularity.kind": "profile"}, "irregularity.profile.file"),
    "defect outside the run": (
        {
            **NONE,
            "irregularity.defects": [
                {"kind": "dip", "position": 40.0, "depth": 1e-3, "length": 1.0},
                {"kind": "dipped_joint", "position": 5.0, "half_angle": 0.002, "half_length": 0.5},
            ],
        },
        "irregularity.defects[1]",
    ),
    "defect with a bad field": (
        {
            **NONE,
            "irregularity.defects": [
                {"kind": "dip", "position": 40.0, "depth": 1e-3, "length": 1.0},
                {"kind": "dipped_joint", "position": 30.0, "half_angle": -1, "half_length": 0.5},
            ],
        },
        "irregularity.defects[1].half_angle",
    ),
    "defect of an unknown kind": (
        {**NONE, "irregularity.defects": [{"kind": "bump", "position": 30.0}]},
        "irregularity.defects[0].kind",
    ),
    "flat outside the run": (
        {**NONE, "irregularity.wheel_flats": [{"wheel": 1, "length": 0.05, "first_contact": 0}]},
        "irregularity.wheel_flats[0].first_contact",
    ),
    "flat on a wheel that does not exist": (
        {**NONE, "irregularity.wheel_flats": [{"wheel": 5, "length": 0.05, "first_contact": 20}]},
        "irregularity.wheel_flats[0].wheel",
    ),
    "flat longer than the circumference": (
        {**NONE, "irregularity.wheel_flats": [{"wheel": 1, "length": 3.0, "first_contact": 20}]},
        "irregularity.wheel_flats[0].length",
    ),
    "random zone behind the leading wheel": (
        {**RANDOM, "irregularity.random.start": 5.0},
        "irregularity.random.start",
    ),
}


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


#: name -> (CSV text or None for a folder, fragment of the message)
BAD_FILES: dict[str, tuple[str | None, str]] = {
    "missing": ("", "does not exist"),
    "unreadable (a folder)": (None, "cannot be read"),
    "non-increasing x_m": ("x_m,eta_m\n20,0\n21,0.001\n21,0\n", "does not increase"),
    "NaN": ("x_m,eta_m\n20,0\n21,nan\n22,0\n", "NaN"),
    "wrong columns": ("x,eta\n20,0\n21,0\n", "expected exactly x_m,eta_m"),
}


def _bad_file(tmp_path: Path, name: str) -> Path:
    text, _ = BAD_FILES[name]
    path = tmp_path / "in" / "profile.csv"
    path.parent.mkdir()
    if text is None:
        path.mkdir()
    elif text:
        _write(path, text)
    return path


def _cli_value(value: object) -> str:
    if isinstance(value, list | dict):
        import json

        return json.dumps(value)  # JSON is YAML
    return str(value)


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_track_input_is_refused_by_the_api_naming_the_key(name):
    overrides, fragment = CASES[name]
    with pytest.raises(ConfigError, match=None) as err:
        cfg = hsrdyna.load_config(overrides=overrides)
        hsrdyna.simulate(cfg, speed_kmh=300, progress=False)
    assert fragment in str(err.value)


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_track_input_exits_2_on_the_command_line_and_leaves_no_file(
    name, tmp_path, monkeypatch, capsys
):
    overrides, fragment = CASES[name]
    monkeypatch.chdir(tmp_path)
    argv = ["run", "--speed-kmh", "300", "--output", "case.nc"]
    for key, value in overrides.items():
        argv += ["--set", f"{key}={_cli_value(value)}"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("hsrdyna: error:") and fragment in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_profile_file_is_refused_by_the_api(name, tmp_path):
    path = _bad_file(tmp_path, name)
    cfg = hsrdyna.load_config(
        overrides={"irregularity.kind": "profile", "irregularity.profile.file": str(path)}
    )
    with pytest.raises(ConfigError) as err:
        hsrdyna.simulate(cfg, speed_kmh=200, progress=False)
    assert "irregularity.profile.file" in str(err.value)
    assert BAD_FILES[name][1] in str(err.value)


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_profile_file_exits_2_on_the_command_line_and_leaves_no_file(
    name, tmp_path, monkeypatch, capsys
):
    path = _bad_file(tmp_path, name)
    out = tmp_path / "out"
    out.mkdir()
    monkeypatch.chdir(out)
    argv = [
        "run",
        "--speed-kmh",
        "200",
        "--output",
        "case.nc",
        "--set",
        "irregularity.kind=profile",
        "--set",
        f"irregularity.profile.file={path}",
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "irregularity.profile.file" in err and BAD_FILES[name][1] in err
    assert list(out.iterdir()) == []


def test_sinusoid_options_are_refused_for_another_kind(tmp_path, monkeypatch, capsys):
    cfg = hsrdyna.load_config(overrides=RANDOM)
    with pytest.raises(ConfigError, match="only irregularity.kind = 'sinusoidal'"):
        hsrdyna.simulate(cfg, speed_kmh=300, wavelength_m=1.0, amplitude_mm=0.5)
    monkeypatch.chdir(tmp_path)
    argv = [
        "run",
        "--speed-kmh",
        "300",
        "--wavelength-m",
        "1",
        "--amplitude-mm",
        "0.5",
        "--set",
        "irregularity.kind=random",
        "--output",
        "case.nc",
    ]
    assert main(argv) == 2
    assert "--wavelength-m and --amplitude-mm" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_sinusoid_without_its_wavelength_is_refused(tmp_path, monkeypatch, capsys):
    with pytest.raises(ConfigError, match="wavelength_m and amplitude_mm missing"):
        hsrdyna.simulate(None, speed_kmh=300)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--speed-kmh", "300", "--amplitude-mm", "0.5", "-o", "c.nc"]) == 2
    assert "--wavelength-m required" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_profile_command_refuses_bad_input_and_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = [
        "profile",
        "--set",
        "irregularity.kind=random",
        "--set",
        "irregularity.random.seed=-3",
        "--output",
        "p.csv",
        "--figure",
        "p.png",
    ]
    assert main(argv) == 2
    assert "irregularity.random.seed" in capsys.readouterr().err
    assert main(["profile", "--output", "p.csv"]) == 2  # sinusoid without its wavelength
    assert "--wavelength-m" in capsys.readouterr().err
    assert main(["profile", "--set", "irregularity.kind=none", "--output", "p.csv"]) == 2
    assert "zero everywhere" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_steady_state_refuses_a_profile_that_is_not_a_sinusoid(capsys):
    from hsrdyna.steady.coupled import linear_steady_state

    cfg = hsrdyna.load_config(overrides=RANDOM)
    with pytest.raises(ConfigError, match="irregularity.kind = 'random'"):
        linear_steady_state(cfg, 300.0, 1.0, 0.5)
    argv = [
        "steady",
        "--speed-kmh",
        "300",
        "--wavelength-m",
        "1",
        "--amplitude-mm",
        "0.5",
        "--set",
        "irregularity.kind=none",
    ]
    assert main(argv) == 2
    assert "irregularity.kind = 'none'" in capsys.readouterr().err
