"""Studies of non-sinusoidal profiles and the seed axis, through the real workflow and the CLI.

tests/data/tiny_random.yaml: a random German profile on a 6 m zone, 2 speeds x 3 seeds, a
coarse time step; the whole study takes a few seconds.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from hsrdyna import study
from hsrdyna.config.loader import load_config
from hsrdyna.errors import ConfigError
from hsrdyna.outputs.daf import eisenmann_factor

ROOT = Path(__file__).resolve().parents[1]
SNAKEFILE = ROOT / "Snakefile"
TINY_RANDOM = ROOT / "tests" / "data" / "tiny_random.yaml"
SEED = study.SEED_AXIS


def snakemake(workdir: Path, *configs: Path, check: bool = True) -> subprocess.CompletedProcess:
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "--cores",
        "2",
        "-s",
        str(SNAKEFILE),
        "-d",
        str(workdir),
        "--configfile",
        *map(str, configs),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=300)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def solver_jobs(proc: subprocess.CompletedProcess) -> int:
    """Solver jobs of a run, from Snakemake's "Job stats" table."""
    text = proc.stdout + proc.stderr
    if "Job stats:" not in text:
        assert "Nothing to be done" in text, text
        return 0
    n = 0
    for line in text.split("Job stats:")[1].splitlines()[3:]:
        name, _, count = line.strip().partition(" ")
        if name == "total" or not count.strip():
            break
        n += int(count) if name.startswith("solve_") else 0
    return n


def with_seeds(folder: Path, seeds: list[int]) -> Path:
    data = yaml.safe_load(TINY_RANDOM.read_text())
    data["study"]["axes"][SEED] = seeds
    path = folder / f"seeds_{len(seeds)}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def random_study(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    work = tmp_path_factory.mktemp("random_study")
    return work, snakemake(work, TINY_RANDOM)


def test_random_case_paths_have_no_wavelength_or_amplitude(random_study):
    work, _ = random_study
    files = sorted((work / "results" / "tiny_random" / "cases").rglob("*.nc"))
    names = [f.relative_to(work / "results" / "tiny_random").as_posix() for f in files]
    assert names == [f"cases/{SEED}~{s}/speed_kmh~{v}.nc" for s in (0, 1, 2) for v in (200, 300)]
    case = study.parse_case_path(files[0])
    assert case.wavelength_m is None and case.amplitude_mm is None
    assert case.kwargs == {"speed_kmh": 200.0}


def test_random_table_has_no_wavelength_or_amplitude_column(random_study):
    work, _ = random_study
    df = study.read_daf_table(work / "results" / "tiny_random" / "daf.parquet")
    assert "wavelength_m" not in df.columns and "amplitude_mm" not in df.columns
    assert list(df.columns[:2]) == [SEED, "speed_kmh"]
    assert len(df) == 6 * 4


def test_seed_statistics_match_numpy_on_the_table(random_study):
    work, _ = random_study
    results = work / "results" / "tiny_random"
    df = study.read_daf_table(results / "daf.parquet")
    stats = study.read_stats(results / "daf_stats.parquet")
    assert len(stats) == 2 * 4
    for _, row in stats.iterrows():
        daf = df[(df.speed_kmh == row.speed_kmh) & (df.wheel == row.wheel)]["daf"].to_numpy()
        assert row.n == 3 == daf.size
        assert row.daf_mean == pytest.approx(np.mean(daf), rel=1e-12)
        assert row.daf_std == pytest.approx(np.std(daf, ddof=1), rel=1e-12)
        assert row.daf_q95 == pytest.approx(np.quantile(daf, 0.95), rel=1e-12)
        assert row.daf_q99_7 == pytest.approx(np.quantile(daf, 0.997), rel=1e-12)
    csv = pd.read_csv(results / "daf_stats.csv")
    assert np.allclose(csv["daf_q99_7"], stats["daf_q99_7"], rtol=1e-9)


def test_seed_statistics_carry_version_and_study_config(random_study):
    import pyarrow.parquet as pq

    import hsrdyna

    work, _ = random_study
    meta = pq.read_schema(work / "results" / "tiny_random" / "daf_stats.parquet").metadata
    assert meta[b"hsrdyna_version"].decode() == hsrdyna.__version__
    assert b"kind: random" in meta[b"config"]
    assert b"irregularity.random.seed" in meta[b"study"]


def test_seed_study_writes_figure_and_summary_but_not_paper_figures(random_study):
    work, proc = random_study
    results = work / "results" / "tiny_random"
    assert (results / "figures" / "daf_stats_speed.png").stat().st_size > 10_000
    assert not (results / "figures" / "fig5_daf_wavelength.png").exists()
    assert "Figures 3-6" in proc.stderr
    summary = (results / "summary.md").read_text()
    e = eisenmann_factor(300.0, "very_good")  # German low interference -> very good
    assert f"{e:.3f} (0.1)" in summary
    assert "200 km/h" in summary


def test_adding_a_seed_runs_only_the_new_cases(random_study, tmp_path):
    work, _ = random_study
    cases = work / "results" / "tiny_random" / "cases"
    before = {p: p.stat().st_mtime_ns for p in cases.rglob("*.nc")}
    proc = snakemake(work, with_seeds(tmp_path, [0, 1, 2, 3]))
    assert solver_jobs(proc) == 1  # one batch: the one case of seed 3 of each speed
    after = {p: p.stat().st_mtime_ns for p in cases.rglob("*.nc")}
    assert {p: after[p] for p in before} == before  # the old cases were not rerun
    assert sorted(set(after) - set(before)) == [
        cases / f"{SEED}~3" / f"speed_kmh~{v}.nc" for v in (200, 300)
    ]
    stats = study.read_stats(work / "results" / "tiny_random" / "daf_stats.parquet")
    assert set(stats["n"]) == {4}


def test_seed_axis_on_a_sinusoidal_study_is_refused_before_any_job(tmp_path):
    cfg = tmp_path / "sine_seeds.yaml"
    cfg.write_text(
        yaml.safe_dump(
            {"study": {"name": "sine_seeds", "speeds_kmh": [200], "axes": {SEED: [0, 1]}}}
        )
    )
    proc = snakemake(tmp_path, ROOT / "tests" / "data" / "tiny.yaml", cfg, check=False)
    assert proc.returncode != 0
    assert f"study.axes.{SEED}" in proc.stderr
    assert not (tmp_path / "results").exists()


def test_seed_axis_on_a_sinusoidal_config_is_refused_by_the_grid():
    cfg = load_config(None, {"study.axes": {SEED: [0, 1]}})
    with pytest.raises(ConfigError, match=r"study\.axes\.irregularity\.random\.seed"):
        study.study_grid(cfg)


def test_sinusoidal_grid_keeps_three_axes_and_paths():
    cfg = load_config(None, {})
    grid = study.study_grid(cfg)
    assert all(c.sinusoidal for c in grid)
    assert grid[0].path().as_posix() == (
        "results/cases/speed_kmh~100/wavelength_m~0.5/amplitude_mm~0.25.nc"
    )


def test_study_stats_cli_writes_the_statistics(random_study, tmp_path):
    work, _ = random_study
    results = work / "results" / "tiny_random"
    out = tmp_path / "copy"
    out.mkdir()
    (out / "daf.parquet").write_bytes((results / "daf.parquet").read_bytes())
    cmd = [
        sys.executable,
        "-m",
        "hsrdyna.cli",
        "study-stats",
        "--config",
        str(TINY_RANDOM),
        "--results",
        str(out),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    a = study.read_stats(out / "daf_stats.parquet")
    b = study.read_stats(results / "daf_stats.parquet")
    pd.testing.assert_frame_equal(a, b)
    assert (out / "summary.md").exists()


def test_study_stats_cli_without_seed_axis_exits_2(tmp_path):
    cmd = [sys.executable, "-m", "hsrdyna.cli", "study-stats", "--results", str(tmp_path)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "study.axes" in proc.stderr
