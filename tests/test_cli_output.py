"""What the command line writes: results on stdout (table or strict JSON), status on stderr,
no file unless asked for, and output paths refused before any simulation."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from pathlib import Path

import pytest

import hsrdyna.simulation
import hsrdyna.steady.coupled
from hsrdyna.cli import main

SHORT = ["--set", "irregularity.rough_length=3", "--set", "irregularity.rough_start=12"]
CASE = ["--speed-kmh", "300", "--wavelength-m", "1.5", "--amplitude-mm", "0.5"]


def _strict_json(text: str):
    def refuse(name: str):
        raise AssertionError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def test_run_writes_no_file_unless_asked(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", *CASE, *SHORT]) == 0
    assert "DAF" in capsys.readouterr().out
    assert list(tmp_path.iterdir()) == []


def test_run_json_is_one_strict_object_with_every_wheel(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", *CASE, *SHORT, "--json", "-o", "c.nc"]) == 0
    out = capsys.readouterr()
    data = _strict_json(out.out)
    assert data["case"] == {"speed_kmh": 300.0, "wavelength_m": 1.5, "amplitude_mm": 0.5}
    assert data["output"] == "c.nc" and (tmp_path / "c.nc").is_file()
    assert [w["wheel"] for w in data["wheels"]] == [1, 2, 3, 4]
    for w in data["wheels"]:
        assert set(w) == {
            "wheel",
            "static_wheel_load_N",
            "max_contact_force_N",
            "min_contact_force_N",
            "daf",
            "contact_loss_fraction",
        }
        assert w["daf"] == pytest.approx(w["max_contact_force_N"] / w["static_wheel_load_N"])
    assert "wrote c.nc" in out.err


def test_quiet_silences_status_lines(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["-q", "run", *CASE, *SHORT, "-o", "c.nc"]) == 0
    out = capsys.readouterr()
    assert "DAF" in out.out and "wrote" not in out.err


def test_json_writer_turns_non_finite_numbers_into_null():
    from hsrdyna.cli.common import dumps_json

    text = dumps_json({"a": math.nan, "b": [math.inf, -math.inf, 1.5], "c": (True, None)})
    assert _strict_json(text) == {"a": None, "b": [None, None, 1.5], "c": [True, None]}


def test_steady_json_never_contains_nan_or_infinity(monkeypatch, capsys):
    real = hsrdyna.steady.coupled.linear_steady_state

    class Broken:
        def __init__(self, st):
            self.st = st

        def to_json_dict(self):
            data = self.st.to_json_dict()
            data["daf_lin"] = [math.nan, math.inf, -math.inf, 1.0]
            return data

    monkeypatch.setattr(
        hsrdyna.steady.coupled, "linear_steady_state", lambda *a, **k: Broken(real(*a, **k))
    )
    assert main(["steady", *CASE, "--json"]) == 0
    data = _strict_json(capsys.readouterr().out)
    assert data["daf_lin"] == [None, None, None, 1.0]


def test_steady_json_of_a_real_case_is_strict(capsys):
    assert main(["steady", *CASE, "--json"]) == 0
    data = _strict_json(capsys.readouterr().out)
    assert data["speed_kmh"] == 300.0 and len(data["daf_lin"]) == 4


# --------------------------------------------------------------------------------------------
# Output paths, checked before the run: the simulation must not even start.
@pytest.fixture
def no_simulation(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("the simulation ran before the output path was checked")

    monkeypatch.setattr(hsrdyna.simulation, "simulate", refuse)
    monkeypatch.setattr(hsrdyna.steady.coupled, "steady_state_grid", refuse)


@pytest.fixture
def unwritable_dir(tmp_path):
    """A folder nobody may write to (as root: an immutable folder, via chattr)."""
    folder = tmp_path / "locked"
    folder.mkdir()
    if os.geteuid() == 0:
        chattr = shutil.which("chattr")
        if chattr is None or subprocess.run([chattr, "+i", str(folder)]).returncode != 0:
            pytest.skip("running as root and cannot make a folder immutable")
        yield folder
        subprocess.run([chattr, "-i", str(folder)], check=True)
    else:
        folder.chmod(0o555)
        yield folder
        folder.chmod(0o755)


def _bad_paths(tmp_path: Path) -> dict[str, tuple[str, str]]:
    (tmp_path / "afile").write_text("x")
    (tmp_path / "adir").mkdir()
    return {
        "directory": (str(tmp_path / "adir"), "is a directory"),
        "empty": ("", "the file name is empty"),
        "parent is a file": (str(tmp_path / "afile" / "c.nc"), "is not a directory"),
        "device": ("/dev/full", "not a regular file"),
    }


@pytest.mark.parametrize("kind", ["directory", "empty", "parent is a file", "device"])
@pytest.mark.parametrize("command", ["run", "steady"])
def test_bad_output_path_exits_2_before_the_run(kind, command, tmp_path, no_simulation, capsys):
    path, fragment = _bad_paths(tmp_path)[kind]
    before = sorted(p.name for p in tmp_path.iterdir())
    argv = (
        ["run", *CASE, "--output", path]
        if command == "run"
        else ["steady", "--grid", "--output", path]
    )
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err and "--output" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert Path("/dev/full").is_char_device()


@pytest.mark.parametrize("command", ["run", "steady"])
def test_unwritable_folder_exits_2_before_the_run(command, unwritable_dir, no_simulation, capsys):
    path = str(unwritable_dir / "c.nc")
    argv = (
        ["run", *CASE, "--output", path]
        if command == "run"
        else ["steady", "--grid", "--output", path]
    )
    assert main(argv) == 2
    assert "not writable" in capsys.readouterr().err
    assert list(unwritable_dir.iterdir()) == []


def test_study_solve_checks_every_case_path_before_solving(tmp_path, no_simulation, capsys):
    results = tmp_path / "results"
    results.write_text("a file where the results folder should be")
    cfg = tmp_path / "c.yaml"
    cfg.write_text("study: {speeds_kmh: [200], wavelengths_m: [1.0], amplitudes_mm: [0.5]}\n")
    assert main(["study-solve", "--config", str(cfg), "--results", str(results)]) == 2
    assert "is not a directory" in capsys.readouterr().err


def test_verify_checks_its_output_folder_first(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    assert main(["verify", "--no-time-domain", "--outdir", str(tmp_path / "afile")]) == 2
    assert "is not a directory" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]
