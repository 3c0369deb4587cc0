"""Studies side by side (study.name), studies over any config key (study.axes) and config
files read as the command line reads them, through the real workflow.

Each study is one speed of tests/data/tiny.yaml, so that a case takes a fraction of a second.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

import hsrdyna
from hsrdyna import study

ROOT = Path(__file__).resolve().parents[1]
SNAKEFILE = ROOT / "Snakefile"
TINY = ROOT / "tests" / "data" / "tiny.yaml"


def snakemake(workdir: Path, *args: str, configs: tuple[Path, ...] = (), check: bool = True):
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        *args,
        "-s",
        str(SNAKEFILE),
        "-d",
        str(workdir),
        "--configfile",
        str(TINY),
        *map(str, configs),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=300)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def config(folder: Path, name: str, data: dict) -> Path:
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def jobs(proc) -> dict[str, int]:
    text = proc.stdout + proc.stderr
    if "Job stats:" not in text:
        assert "Nothing to be done" in text, text
        return {}
    counts = {}
    for line in text.split("Job stats:")[1].splitlines()[3:]:
        name, _, n = line.strip().partition(" ")
        if name == "total" or not n.strip():
            break
        counts[name] = int(n)
    return counts


def solver_jobs(proc) -> int:
    return sum(n for name, n in jobs(proc).items() if name.startswith("solve_"))


SOFT = {"track": {"foundation": {"stiffness": 4.0e7}}}
ONE = {"speeds_kmh": [300], "amplitudes_mm": [1.0]}


@pytest.fixture(scope="module")
def side_by_side(tmp_path_factory) -> Path:
    """Two named studies with other physics, and the default study, in one folder."""
    work = tmp_path_factory.mktemp("studies")
    default = config(work, "default", {"study": ONE})
    soft = config(work, "soft", {**SOFT, "study": {**ONE, "name": "soft"}})
    for cfg in (default, soft):
        snakemake(work, "--cores", "1", "daf_table", configs=(cfg,))
    return work


def test_studies_with_other_physics_sit_side_by_side(side_by_side):
    work = side_by_side
    base = study.Case(300.0, 1.0, 1.0)
    default, soft = base.path(work / "results"), base.path(work / "results" / "soft")
    assert default.is_file() and soft.is_file()
    a, b = study.open_case(default), study.open_case(soft)
    assert not np.array_equal(a["daf"].values, b["daf"].values)
    tables = [pd.read_parquet(p / "daf.parquet") for p in (work / "results", work / "results/soft")]
    assert tables[0]["daf"].tolist() == a["daf"].values.tolist()
    assert tables[1]["daf"].tolist() == b["daf"].values.tolist()
    assert (work / "logs" / "soft" / "daf_table" / "daf_table.log").is_file()


def test_a_finished_study_is_never_overwritten_by_another(side_by_side, tmp_path):
    work = side_by_side
    files = sorted((work / "results").rglob("*.nc"))
    before = {p: p.stat().st_mtime_ns for p in files}
    # the soft study's name with the default physics: refused, naming its folder
    clash = config(tmp_path, "clash", {"study": {**ONE, "name": "soft"}})
    proc = snakemake(work, "-n", configs=(clash,), check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "results/soft/ holds another study" in out
    assert "track.foundation.stiffness: file 40000000.0, study 60000000.0" in out
    # and the default study with the soft physics, likewise
    clash = config(tmp_path, "clash2", {**SOFT, "study": ONE})
    proc = snakemake(work, "-n", configs=(clash,), check=False)
    assert proc.returncode != 0 and "results/ holds another study" in proc.stdout + proc.stderr
    assert {p: p.stat().st_mtime_ns for p in files} == before


@pytest.fixture(scope="module")
def axes_study(tmp_path_factory) -> tuple[Path, dict]:
    """A study over the wheelset mass, beside the paper's axes."""
    work = tmp_path_factory.mktemp("axes")
    data = {
        "study": {**ONE, "name": "mass", "axes": {"vehicle.wheelset_mass": [1500, 2500]}},
    }
    proc = snakemake(work, "--cores", "1", configs=(config(work, "mass", data),))
    assert "Figures 3-6 and the summary of headline" in proc.stdout + proc.stderr  # skipped, why
    return work, data


def test_axis_study_names_every_value_and_tabulates_one_column_per_axis(axes_study):
    work, _ = axes_study
    results = work / "results" / "mass"
    path = results / "cases/vehicle.wheelset_mass~1500.0/speed_kmh~300/wavelength_m~1.0"
    assert (path / "amplitude_mm~1.0.nc").is_file()
    df = study.read_daf_table(results / "daf.parquet")
    assert list(df.columns[:2]) == ["vehicle.wheelset_mass_kg", "speed_kmh"]
    assert df.attrs["units"]["vehicle.wheelset_mass_kg"] == "kg"
    assert sorted(df["vehicle.wheelset_mass_kg"].unique()) == [1500.0, 2500.0]
    # each case is the study config with its axis value applied
    cfg = hsrdyna.load_config(TINY, {"vehicle.wheelset_mass": 2500.0})
    direct = hsrdyna.simulate(cfg, speed_kmh=300, wavelength_m=1.0, amplitude_mm=1.0)
    row = df[df["vehicle.wheelset_mass_kg"] == 2500.0].sort_values("wheel")
    np.testing.assert_array_equal(row["daf"].to_numpy(), direct["daf"].values)
    # no paper figures; the DAF against the mass axis and against speed
    figures = sorted(p.name for p in (results / "figures").glob("*.png"))
    assert figures == ["daf_vs_speed.png", "daf_vs_vehicle.wheelset_mass.png"]
    # its own summary: the largest DAF of each mass, equal to the table's
    text = (results / "summary.md").read_text()
    assert text.startswith("# hsrdyna study mass: summary")
    for mass in (1500.0, 2500.0):
        top = df[df["vehicle.wheelset_mass_kg"] == mass]["daf"].max()
        assert f"| {mass:g} | 1 | 1 | {top:.3f} | 300 |" in text  # mass, λ, a, DAF, speed
    assert "critical speed" in text.lower()


def test_adding_an_axis_value_runs_only_the_new_cases(axes_study, tmp_path):
    work, data = axes_study
    more = {"study": {**data["study"], "axes": {"vehicle.wheelset_mass": [1500, 2003, 2500]}}}
    proc = snakemake(work, "-n", configs=(config(tmp_path, "more", more),))
    assert solver_jobs(proc) == 1
    assert "vehicle.wheelset_mass~2003.0" in proc.stdout + proc.stderr
    assert "vehicle.wheelset_mass~1500.0/speed" not in re.sub(r"input: .*", "", proc.stdout)
    # another amplitude: one batch holding only the new case of each mass
    amps = {"study": {**data["study"], "amplitudes_mm": [0.5, 1.0]}}
    proc = snakemake(work, "-n", configs=(config(tmp_path, "amps", amps),))
    assert solver_jobs(proc) == 1
    missing = re.findall(r"Missing output files: (.+)", proc.stdout + proc.stderr)
    assert len(missing) == 1 and len(missing[0].split(", ")) == 2, missing
    # the same study written again: nothing to do
    same = config(tmp_path, "same", data)
    assert jobs(snakemake(work, "-n", configs=(same,))) == {}


def test_configfile_read_as_the_command_line_reads_it(tmp_path):
    work = tmp_path / "yaml"
    work.mkdir()
    # 8e7 is a number to hsrdyna (YAML 1.2); Snakemake's YAML 1.1 alone reads a string
    exp = tmp_path / "exp.yaml"
    exp.write_text("track:\n  foundation:\n    stiffness: 8e7\nstudy:\n  speeds_kmh: [300]\n")
    proc = snakemake(work, "-n", "--printshellcmds", configs=(exp,))
    assert solver_jobs(proc) == 1
    from hsrdyna.cli import main

    assert main(["study-grid", "--config", str(exp), "--results", str(work / "r")]) == 0
    # a repeated key and a YAML 1.1 octal: the workflow decides as `hsrdyna --config` does
    for name, text in {
        "dup": "study:\n  speeds_kmh: [300]\nstudy:\n  speeds_kmh: [200]\n",
        "octal": "solver:\n  max_iterations: 010\nstudy:\n  speeds_kmh: [300]\n",
    }.items():
        path = tmp_path / f"{name}.yaml"
        path.write_text(text)
        cli = main(["study-grid", "--config", str(path), "--results", str(work / "r")])
        proc = snakemake(work, "-n", configs=(path,), check=False)
        assert (proc.returncode == 0) == (cli == 0), (name, proc.stderr)
        if cli != 0:
            assert str(path) in proc.stdout + proc.stderr
