"""What a user does after a deleted, damaged or foreign case file, a bad grid value or a
failed case (docs/workflow.md, "When something goes wrong"): each recipe, run for real.

One small study (tests/data/tiny.yaml at 300 km/h: 2 cases in one batch) is computed once per
module; each test works on a copy of it.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from hsrdyna import study

ROOT = Path(__file__).resolve().parents[1]
SNAKEFILE = ROOT / "Snakefile"
TINY = ROOT / "tests" / "data" / "tiny.yaml"
TABLE = "results/daf.parquet"


def snakemake(workdir: Path, *args: str, configs: tuple[Path, ...] = (), check: bool = True):
    """Run snakemake on the repository's Snakefile in ``workdir`` (target: the table)."""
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


def config(tmp_path: Path, name: str, data: dict) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


ONE_SPEED = {"study": {"speeds_kmh": [300]}}
#: the case files of the one-speed study, relative to its working directory
CASES = [str(study.Case(300.0, 1.0, a).path("results")) for a in (0.5, 1.0)]


@pytest.fixture(scope="module")
def done(tmp_path_factory) -> tuple[Path, Path]:
    """The finished small study (the table as target: no figures) and its config."""
    work = tmp_path_factory.mktemp("recovery")
    cfg = config(work, "one_speed", ONE_SPEED)
    snakemake(work, "--cores", "1", TABLE, configs=(cfg,))
    return work, cfg


@pytest.fixture
def copy(done, tmp_path) -> tuple[Path, Path]:
    work, cfg = done
    target = tmp_path / "study"
    shutil.copytree(work, target, symlinks=True)
    return target, cfg


def cases(work: Path) -> list[Path]:
    return sorted((work / "results" / "cases").rglob("*.nc"))


def mtimes(paths) -> dict[Path, int]:
    return {p: p.stat().st_mtime_ns for p in paths}


def test_deleted_case_file_is_rebuilt_alone_by_a_plain_rerun(copy):
    work, cfg = copy
    first, second = cases(work)
    kept = mtimes([second])
    first.unlink()
    snakemake(work, "--cores", "1", configs=(cfg,))  # the default target: every case file
    assert first.is_file()
    assert mtimes([second]) == kept  # the neighbour was not recomputed
    # the whole cases folder: restored too (the case files named as targets, as the default
    # target names them, without redrawing the figures)
    shutil.rmtree(work / "results" / "cases")
    snakemake(work, "--cores", "1", *CASES, TABLE, configs=(cfg,))
    assert [p.relative_to(work) for p in cases(work)] == [
        first.relative_to(work),
        second.relative_to(work),
    ]


def test_damaged_case_file_is_named_the_table_kept_and_recovered(copy):
    work, cfg = copy
    first, second = cases(work)
    table = (work / TABLE).read_bytes()
    first.write_bytes(first.read_bytes()[:4000])  # truncated, as by a copy that failed
    stale = first.parent / f".{first.name}.k1ll3d.tmp"  # a killed write's leftover
    stale.write_bytes(b"")
    proc = snakemake(work, "--cores", "1", configs=(cfg,), check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert f"case file {first.relative_to(work)} is damaged" in out
    assert "delete it and run again" in out
    assert (work / TABLE).read_bytes() == table  # the old table is still there
    # the recipe: delete the file and rerun; the leftover temporary goes too
    first.unlink()
    kept = mtimes([second])
    snakemake(work, "--cores", "1", str(first.relative_to(work)), TABLE, configs=(cfg,))
    assert first.is_file() and mtimes([second]) == kept
    assert not list((work / "results").rglob("*.tmp"))


def test_case_of_other_physics_is_refused_by_name(copy, tmp_path):
    work, cfg = copy
    first, _ = cases(work)
    tiny = yaml.safe_load(TINY.read_text())
    other = config(tmp_path, "other", {**tiny, **ONE_SPEED, "vehicle": {"wheelset_mass": 1800.0}})
    study_cfg = config(tmp_path, "study", {**tiny, **ONE_SPEED})
    from hsrdyna.cli import main

    results = str(work / "results")
    # `study-solve --missing` with other physics refuses to treat the study's files as done
    first.unlink()
    assert main(["study-solve", "--missing", "--config", str(other), "--results", results]) == 2
    # a file of the other physics put into the gap (e.g. copied from another study)
    import hsrdyna
    from hsrdyna.outputs.dataset import write_netcdf

    ds = hsrdyna.simulate(other, **study.parse_case_path(first).kwargs, progress=False)
    write_netcdf(ds, first)
    proc = snakemake(work, "--cores", "1", configs=(cfg,), check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert f"case file {first.relative_to(work)} was computed with other physics" in out
    assert "vehicle.wheelset_mass: file 1800.0, study 2003.0" in out
    # the command line's table step refuses it the same way (exit 2), the old table stays
    table = (work / TABLE).read_bytes()
    assert main(["study-table", "--config", str(study_cfg), "--results", results]) == 2
    assert (work / TABLE).read_bytes() == table
    assert main(["study-solve", "--missing", "--config", str(study_cfg), "--results", results]) == 2


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        # a wavelength longer than twice the 2 m rough zone
        (
            {"study": {"speeds_kmh": [300], "wavelengths_m": [1.0, 100.0]}},
            r"λ = 100.0 m.*irregularity.rough_length = 2.0 m",
        ),
        # a speed above the critical speed of a soft track (584 km/h)
        (
            {"study": {"speeds_kmh": [300, 600]}, "track": {"foundation": {"stiffness": 1.0e5}}},
            r"V = 600 km/h.*critical speed",
        ),
        # an axis value the model refuses
        (
            {"study": {"speeds_kmh": [300], "axes": {"irregularity.rough_length": [2.0, 0.1]}}},
            r"irregularity.rough_length = 0.1",
        ),
    ],
)
def test_bad_grid_value_is_refused_before_any_job(copy, tmp_path, changes, message):
    work, _ = copy
    bad = config(tmp_path, "bad", changes)
    before = mtimes(cases(work))
    proc = snakemake(work, "-n", configs=(bad,), check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "study case" in out
    assert __import__("re").search(message, out), out
    assert "Job stats" not in out
    assert mtimes(cases(work)) == before


def test_failed_case_keeps_its_neighbours_and_a_fix_recomputes_nothing(tmp_path):
    # with 3 Newton iterations a step, a = 2 mm fails at run time (a solver error, not
    # something the model can refuse beforehand) while a = 0.5 mm converges
    work = tmp_path / "failing"
    work.mkdir()
    solver = {"max_iterations": 3}
    failing = config(
        tmp_path,
        "failing",
        {"solver": solver, "study": {"speeds_kmh": [300], "amplitudes_mm": [0.5, 2.0]}},
    )
    proc = snakemake(work, "--cores", "1", TABLE, configs=(failing,), check=False)
    assert proc.returncode != 0
    good = study.Case(300.0, 1.0, 0.5).path(work / "results")
    assert good.is_file()  # the finished neighbour of the failed case is kept
    assert not study.Case(300.0, 1.0, 2.0).path(work / "results").exists()
    log = next((work / "logs" / "solve").rglob("*.log")).read_text()
    assert "FAILED" in log and "did not converge" in log
    kept = mtimes([good])
    fixed = config(
        tmp_path,
        "fixed",
        {"solver": solver, "study": {"speeds_kmh": [300], "amplitudes_mm": [0.5]}},
    )
    proc = snakemake(work, "--cores", "1", TABLE, configs=(fixed,))
    assert "solve_" not in proc.stdout + proc.stderr  # nothing is recomputed
    assert mtimes([good]) == kept
    assert (work / TABLE).is_file()


@pytest.mark.slow
@pytest.mark.parametrize("moment", ["inside a batch", "after the solves"])
def test_sigkill_at_another_moment_recovers_with_unlock_and_a_plain_rerun(tmp_path, moment):
    """docs/workflow.md's recipe after a hard kill (``--unlock``, then a plain rerun) at two
    more moments than tests/test_workflow.py's (after a whole batch): inside a batch, when
    some of its case files are written and all of them are still marked incomplete; and
    after every case, while the table, summary and figures are being made. The rerun must
    finish, leave no temporary file, and give the cases the same bits as an unbroken run."""
    import base64
    import os
    import signal
    import time

    import xarray as xr

    data = {"study": {"speeds_kmh": [200, 300], "amplitudes_mm": [0.5, 1.0, 1.5, 2.0]}}
    data["study"]["batch_size"] = 4
    cfg = config(tmp_path, "four", data)
    work = tmp_path / "study"
    cmd = [sys.executable, "-m", "snakemake", "--cores", "1", "-s", str(SNAKEFILE)]
    cmd += ["-d", str(work), "--configfile", str(TINY), str(cfg)]
    proc = subprocess.Popen(
        cmd,
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    results, incomplete = work / "results", work / ".snakemake" / "incomplete"
    deadline = time.monotonic() + 240
    state = ""
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            n = len(list((results / "cases").rglob("*.nc"))) if results.exists() else 0
            marked = list(incomplete.iterdir()) if incomplete.exists() else []
            if moment == "inside a batch" and n > 4 and marked:
                state = f"{n} case files, {len(marked)} marked incomplete"
                break
            if moment == "after the solves" and n == 8 and not (results / "summary.md").exists():
                state = f"{n} case files, no summary yet"
                break
            time.sleep(0.005)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    if not state:
        pytest.skip(f"the run passed the moment '{moment}' between two polls")
    if moment == "inside a batch":  # the killed batch's files are marked incomplete
        names = {base64.urlsafe_b64decode(p.name).decode() for p in incomplete.iterdir()}
        assert any(name.startswith("results/cases/") for name in names), (state, names)
    snakemake(work, "--unlock", configs=(cfg,))
    snakemake(work, "--cores", "2", configs=(cfg,))
    assert not list(work.rglob("*.tmp")), state
    assert (results / "summary.md").is_file() and (results / "daf.parquet").is_file()
    # every case as an unbroken run gives it
    case = study.Case(300.0, 1.0, 2.0)
    fresh = tmp_path / "fresh.nc"
    import hsrdyna

    cfg_one = hsrdyna.load_config(TINY, {"study.batch_size": 4})
    study.run_cases(cfg_one, [case], [fresh])
    with xr.open_dataset(case.path(results)) as a, xr.open_dataset(fresh) as b:
        for name in ("contact_force", "daf"):
            assert a[name].values.tobytes() == b[name].values.tobytes(), (name, state)
