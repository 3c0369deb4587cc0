"""End-to-end tests of the Snakemake study on the tiny grid of tests/data/tiny.yaml.

The study runs once per test session in a temporary directory (``snakemake -s Snakefile -d
TMP --configfile tests/data/tiny.yaml``); the first run is killed hard in the middle and
resumed, as a user would after a crash. Rerun semantics are checked with dry-run job counts.
"""

from __future__ import annotations

import base64
import os
import re
import shutil
import signal
import subprocess
import sys
import time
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


def _merge(base: dict, update: dict) -> dict:
    """Snakemake's --configfile merge: nested sections key by key, lists replaced."""
    out = dict(base)
    for key, value in update.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def workflow_config():
    """The Config the workflow runs with: config/config.yaml with tiny.yaml merged over it."""
    from hsrdyna.config.loader import config_from_dict
    from hsrdyna.config.yamlio import read_yaml

    shipped = read_yaml((ROOT / "config" / "config.yaml").read_text())
    return config_from_dict(_merge(shipped, read_yaml(TINY.read_text())))


TINY_CASES = study.study_grid(workflow_config().study)


def snakemake(workdir: Path, *args: str, configfile: Path = TINY, check: bool = True):
    """Run snakemake on the repository's Snakefile in ``workdir``; returns the process."""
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
        str(configfile),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=300)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def job_counts(proc) -> dict[str, int]:
    """Jobs per rule from the ``Job stats`` table of a (dry) run; {} if nothing to do."""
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


def _marker(path: str) -> str:
    # Snakemake's name of the "incomplete" marker of an output file
    return base64.urlsafe_b64encode(path.encode()).decode()


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory) -> Path:
    """The tiny study, interrupted by SIGKILL after its first batch and then resumed."""
    work = tmp_path_factory.mktemp("study")
    first = [str(c.path("results")) for c in TINY_CASES if c.speed_kmh == 200.0]
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "--cores",
        "1",
        "-s",
        str(SNAKEFILE),
        "-d",
        str(work),
        "--configfile",
        str(TINY),
    ]
    proc = subprocess.Popen(
        cmd,
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    incomplete = work / ".snakemake" / "incomplete"
    deadline = time.monotonic() + 120
    try:
        # wait until the first batch (200 km/h) is finished and recorded as complete
        while time.monotonic() < deadline and proc.poll() is None:
            done = all((work / p).exists() for p in first)
            if done and not any((incomplete / _marker(p)).exists() for p in first):
                break
            time.sleep(0.05)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    mtimes = {p: (work / p).stat().st_mtime_ns for p in first}
    # a hard kill leaves the lock: unlock, then a plain rerun (docs/workflow.md) solves only
    # the cases whose files are missing
    snakemake(work, "--unlock")
    snakemake(work, "--cores", "2")
    # the batch finished before the kill was not recomputed
    assert {p: (work / p).stat().st_mtime_ns for p in first} == mtimes
    return work


def test_outputs_exist_and_no_partial_files(study_dir):
    results = study_dir / "results"
    for case in TINY_CASES:
        assert case.path(results).is_file()
    for name in ("daf.parquet", "daf.csv", "summary.md"):
        assert (results / name).stat().st_size > 0
    figs = sorted(p.name for p in (results / "figures").iterdir())
    assert len(figs) == 8 and all(p.endswith((".png", ".pdf")) for p in figs)
    assert not list(results.rglob("*.tmp"))
    logs = study_dir / "logs" / "solve" / "speed_kmh~300"
    assert (logs / "from_wavelength_m~1.0_amplitude_mm~0.5.log").is_file()


def test_table_columns_and_shape(study_dir):
    df = pd.read_parquet(study_dir / "results" / "daf.parquet")
    assert list(df.columns) == list(study.DAF_COLUMNS)
    assert len(df) == len(TINY_CASES) * 4
    assert df["contact_loss"].dtype == bool and df["wheel"].dtype == np.int64
    assert sorted(df["speed_kmh"].unique()) == [200.0, 300.0]
    csv = study.read_daf_table(study_dir / "results" / "daf.csv")
    pd.testing.assert_frame_equal(csv, df, check_exact=False, rtol=1e-9)


def test_case_files_units_and_daf_equal_simulate(study_dir):
    case = study.Case(300.0, 1.0, 1.0)
    ds = study.open_case(case.path(study_dir / "results"))
    for name, var in ds.variables.items():
        assert "units" in var.attrs, name
    for axis in study.AXES:
        assert float(ds.attrs[axis]) == getattr(case, axis)
    direct = hsrdyna.simulate(workflow_config(), **case.kwargs)
    np.testing.assert_array_equal(ds["daf"].values, direct["daf"].values)
    df = pd.read_parquet(study_dir / "results" / "daf.parquet")
    row = df[(df.speed_kmh == 300) & (df.amplitude_mm == 1.0)].sort_values("wheel")
    np.testing.assert_array_equal(row["daf"].to_numpy(), direct["daf"].values)


def test_summary_headline(study_dir):
    text = (study_dir / "results" / "summary.md").read_text()
    assert "Effect of the amplitude at 200 km/h, λ = 1 m" in text
    assert "relative increase" in text and "+43 %" in text
    assert "f·λ" in text
    # the critical speed of the study's soil (the default track and soil), beside V_max
    assert "## Critical speed of the track on the soil" in text
    assert "| 800.8 | 233.1 | 300 | 0.375 | 0.357 |" in text


def test_second_run_has_nothing_to_do(study_dir):
    proc = snakemake(study_dir, "--cores", "2")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def _variant(tmp_path: Path, name: str, **changes) -> Path:
    data = yaml.safe_load(TINY.read_text())
    for dotted, value in changes.items():
        section, key = dotted.split("__")
        data.setdefault(section, {})[key] = value
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_adding_a_speed_runs_only_new_cases(study_dir, tmp_path):
    cfg = _variant(tmp_path, "speeds", study__speeds_kmh=[200, 250, 300])
    counts = job_counts(snakemake(study_dir, "-n", configfile=cfg))
    assert counts == {
        "solve_0": 1,
        "daf_table": 1,
        "summary": 1,
        "figure_5": 1,
        "figure_6": 1,
        "all": 1,
    }


def test_other_physics_under_the_same_name_is_refused_naming_the_folder(study_dir, tmp_path):
    cfg = _variant(tmp_path, "stiff", track__foundation={"stiffness": 7.0e7})
    proc = snakemake(study_dir, "-n", configfile=cfg, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "computed with other physics than this study" in out
    assert "track.foundation.stiffness: file 60000000.0, study 70000000.0" in out
    assert "results/ holds another study" in out and "study.name" in out


def test_changing_physics_under_a_new_name_runs_every_case_there(study_dir, tmp_path):
    cfg = _variant(tmp_path, "stiff", track__foundation={"stiffness": 7.0e7}, study__name="stiff")
    proc = snakemake(study_dir, "-n", configfile=cfg)
    counts = job_counts(proc)
    assert counts["solve_0"] == counts["solve_1"] == 1  # both batches: every case
    assert {"daf_table", "summary", "figure_3", "figure_4", "figure_5", "figure_6"} <= set(counts)
    assert "results/stiff/cases/speed_kmh~200/" in proc.stdout + proc.stderr


@pytest.mark.parametrize(
    "changes",
    [
        {"study__batch_size": 1},  # regrouping finished cases recomputes nothing
        {"study__repro_sample": 1},
        {"vehicle__car_body_mass": 24000},  # the default, written as an integer
    ],
)
def test_changes_that_rerun_nothing(study_dir, tmp_path, changes):
    cfg = _variant(tmp_path, "same", **changes)
    assert job_counts(snakemake(study_dir, "-n", configfile=cfg)) == {}


def test_adding_an_amplitude_runs_only_the_new_cases(study_dir, tmp_path):
    cfg = _variant(tmp_path, "amps", study__amplitudes_mm=[0.5, 0.75, 1.0])
    proc = snakemake(study_dir, "-n", "--printshellcmds", configfile=cfg)
    counts = job_counts(proc)
    assert counts == {
        "solve_0": 1,
        "daf_table": 1,
        "summary": 1,
        "figure_5": 1,
        "figure_6": 1,
        "all": 1,
    }
    # one solver job (the two speeds' new cases fit in one batch) whose only outputs are the
    # new case of each speed
    missing = re.findall(r"Missing output files: (.+)", proc.stdout + proc.stderr)
    assert len(missing) == 1
    files = missing[0].split(", ")
    assert len(files) == 2 and all("amplitude_mm~0.75.nc" in f for f in files), missing


def test_new_amplitude_solved_by_cli_reruns_only_aggregation(study_dir, tmp_path):
    work = tmp_path / "more"
    shutil.copytree(study_dir, work, symlinks=True)
    cfg = _variant(tmp_path, "amps", study__amplitudes_mm=[0.5, 0.75, 1.0])
    from hsrdyna.cli import main

    assert (
        main(["study-solve", "--missing", "--config", str(cfg), "--results", str(work / "results")])
        == 0
    )
    counts = job_counts(snakemake(work, "-n", configfile=cfg))
    assert counts == {"daf_table": 1, "summary": 1, "figure_5": 1, "figure_6": 1, "all": 1}


def test_repro_passes_then_names_a_difference(study_dir, tmp_path):
    proc = snakemake(study_dir, "repro", "--cores", "2")
    report = (study_dir / "results" / "repro" / "repro_check.txt").read_text()
    assert "all variables bitwise identical" in report, proc.stdout
    assert report.count("identical results/cases/") == 2
    # a copy of the study with one value changed by one ulp must fail, naming case and variable
    work = tmp_path / "corrupt"
    shutil.copytree(study_dir, work, symlinks=True)
    sample = study.repro_cases(workflow_config().study)[0]
    path = sample.path(work / "results")
    ds = study.open_case(path)
    f = ds["contact_force"].values.copy()
    f[5, 0] = np.nextafter(f[5, 0], np.inf)
    ds["contact_force"] = (ds["contact_force"].dims, f, ds["contact_force"].attrs)
    from hsrdyna.outputs.dataset import write_netcdf

    write_netcdf(ds, path)
    proc = snakemake(work, "repro", "--cores", "2", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    message = f"{sample.path('results')}: contact_force: 1 of"
    assert message in out
    assert message in (work / "logs" / "repro_check" / "repro_check.log").read_text()


def test_report(study_dir):
    snakemake(study_dir, "--report", "results/report.html")
    html = (study_dir / "results" / "report.html").read_text(errors="replace")
    assert "fig5_daf_wavelength.png" in html
    # the captions render the figure rules' params (the options of hsrdyna.plot.paper)
    assert "at amplitude a = 0.5 mm" in html and "t = 0.2 s" in html  # tiny.yaml


def test_cli_table_matches_workflow(study_dir, tmp_path):
    results = tmp_path / "results"
    shutil.copytree(study_dir / "results" / "cases", results / "cases")
    from hsrdyna.cli import main

    assert main(["study-table", "--config", str(TINY), "--results", str(results)]) == 0
    pd.testing.assert_frame_equal(
        pd.read_parquet(results / "daf.parquet"),
        pd.read_parquet(study_dir / "results" / "daf.parquet"),
    )


#: The one lint the workflow accepts: it declares no conda environment or container (the rules
#: run in the environment where hsrdyna is installed; see docs/workflow.md, "Software").
SOFTWARE_LINT = "Specify a conda environment or container for each rule."


def test_lint_and_format():
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--lint", "-s", str(SNAKEFILE)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    text = proc.stdout + proc.stderr
    assert proc.returncode in (0, 1), text
    titles = {
        line.strip()[2:].rstrip(":") for line in text.splitlines() if line.startswith("    * ")
    }
    assert titles <= {SOFTWARE_LINT}, text
    assert "Lints for snakefile" not in text, text
    snakefmt = shutil.which("snakefmt")
    if snakefmt is None:
        pytest.skip("snakefmt not installed (pip install -e '.[dev]')")
    proc = subprocess.run(
        [snakefmt, "--check", "Snakefile", "workflow"], capture_output=True, text=True, cwd=ROOT
    )
    assert proc.returncode == 0, proc.stderr


def test_workflow_software_is_the_packages_declared_dependencies():
    """The rules run in the current environment (no conda env file): every module the
    Snakefile, the rules and the scripts import must be hsrdyna, the standard library or a
    dependency declared in pyproject.toml."""
    import tomllib

    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    declared = {re.split(r"[<>=!~ \[]", d, maxsplit=1)[0].lower() for d in deps}
    assert not (ROOT / "workflow" / "envs").exists()
    imported = set()
    files = [SNAKEFILE, *ROOT.glob("workflow/rules/*.smk"), *ROOT.glob("workflow/scripts/*.py")]
    pattern = re.compile(r"^\s*(?:from\s+(\w+)[\w.]*\s+import\s|import\s+(\w+))", re.M)
    for path in files:
        text = path.read_text()
        assert not re.search(r"^\s*conda:", text, re.M), f"{path} declares a conda environment"
        imported |= {a or b for a, b in pattern.findall(text)}
    third_party = {m for m in imported if m not in sys.stdlib_module_names} - {"hsrdyna"}
    assert third_party <= declared, third_party - declared
    assert "snakemake" in third_party
