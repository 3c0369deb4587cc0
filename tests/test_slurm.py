"""The study through a real single-node SLURM cluster, via profiles/slurm.

A module fixture starts munged, slurmctld and slurmd with scripts/slurm_local.sh and stops
exactly those PIDs at teardown. Each test runs a workflow twice, once through
``--workflow-profile profiles/slurm`` (sbatch submissions) and once locally with
``--cores 2``, proves that the solver jobs went through sbatch (job ids in Snakemake's log,
``scontrol show job``, the plugin's per-job SLURM logs) and that every NetCDF data variable
is bitwise equal between the two runs.

Skips (with the reason) where SLURM is not installed or cannot be run here; where the
SLURM packages are installed and CI=true, a cluster that fails to start is a failure.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

pytestmark = pytest.mark.slurm

REPO = Path(__file__).resolve().parents[1]
CLUSTER_SCRIPT = REPO / "scripts" / "slurm_local.sh"
PROFILE = REPO / "profiles" / "slurm"
TOY = REPO / "tests" / "data" / "slurm_toy"
TINY_CONFIG = REPO / "tests" / "data" / "tiny.yaml"
SLURM_BINARIES = ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol")
# The profile's status-check cadence suits a real cluster; here jobs take seconds.
FAST_STATUS_CHECKS = [
    "--slurm-init-seconds-before-status-checks",
    "2",
    "--seconds-between-status-checks",
    "2",
]
SUBMITTED = re.compile(r"has been submitted with SLURM jobid (\d+)")


def _cannot_run(reason: str) -> None:
    """Skip, unless this is CI on a machine where the SLURM packages are installed."""
    installed = all(shutil.which(b) for b in SLURM_BINARIES)
    if os.environ.get("CI") == "true" and installed:
        pytest.fail(f"SLURM is installed but the test cluster cannot run: {reason}")
    pytest.skip(reason)


def _cluster(state_dir: Path, action: str, timeout_s: float = 120) -> subprocess.CompletedProcess:
    env = dict(os.environ, HSRDYNA_SLURM_DIR=str(state_dir))
    return subprocess.run(
        ["bash", str(CLUSTER_SCRIPT), action],
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout_s,
    )


def _recorded_pids(state_dir: Path) -> dict[str, int]:
    pids = {}
    for pid_file in (state_dir / "pids").glob("*.pid"):
        text = pid_file.read_text().strip()
        if text.isdigit():
            pids[pid_file.stem] = int(text)
    return pids


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.fixture(scope="module")
def slurm_cluster(tmp_path_factory):
    """A running single-node cluster; yields its state dir (config, logs)."""
    missing = [b for b in SLURM_BINARIES if shutil.which(b) is None]
    if missing:
        _cannot_run(
            f"SLURM/munge not installed (missing {', '.join(missing)}); "
            "scripts/install_slurm.sh installs them with apt-get as root"
        )
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        _cannot_run('snakemake-executor-plugin-slurm not installed: pip install -e ".[cluster]"')
    if os.geteuid() != 0:
        _cannot_run("the test cluster's daemons run as root (SlurmUser=root); not root here")

    # A cluster started by hand (scripts/slurm_local.sh start) owns /etc/slurm/slurm.conf:
    # use it and leave it running.
    default_dir = Path(os.environ.get("HSRDYNA_SLURM_DIR", "/tmp/hsrdyna-slurm"))
    if _cluster(default_dir, "status", timeout_s=30).returncode == 0:
        yield default_dir
        return

    # Short path: the munge socket path must fit a sockaddr_un (108 bytes).
    state_dir = tmp_path_factory.mktemp("slurm")
    started = _cluster(state_dir, "start")
    try:
        if started.returncode != 0:
            _cannot_run(
                f"scripts/slurm_local.sh start failed ({started.returncode}):\n"
                f"{started.stderr[-3000:]}"
            )
        yield state_dir
    finally:
        pids = _recorded_pids(state_dir)
        stopped = _cluster(state_dir, "stop")
        # The script kills exactly the PIDs it recorded; anything left is killed by PID here.
        for name, pid in pids.items():
            deadline = time.monotonic() + 10
            while _alive(pid) and time.monotonic() < deadline:
                time.sleep(0.2)
            if _alive(pid):
                os.kill(pid, 9)
                print(f"{name} (pid {pid}) survived slurm_local.sh stop: {stopped.stderr}")


def _snakemake(workdir: Path, *args: str, timeout_s: float = 300) -> str:
    """Run Snakemake in ``workdir``; return its log, fail the test with it on error."""
    cmd = [sys.executable, "-m", "snakemake", *args]
    run = subprocess.run(
        cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout_s, env=dict(os.environ)
    )
    log = run.stdout + run.stderr
    if run.returncode != 0:
        slurm_logs = "\n".join(
            f"--- {p}\n{p.read_text()[-2000:]}"
            for p in sorted((workdir / ".snakemake" / "slurm_logs").rglob("*.log"))
        )
        pytest.fail(f"{' '.join(cmd)} failed ({run.returncode}):\n{log[-6000:]}\n{slurm_logs}")
    return log


def _scontrol_job(job_id: str) -> dict[str, str]:
    out = subprocess.run(
        ["scontrol", "--oneliner", "show", "job", job_id],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return dict(re.findall(r"(\w+)=(\S*)", out))


def _assert_netcdf_bitwise_equal(slurm_dir: Path, local_dir: Path) -> int:
    """Every .nc below local_dir/results has a twin with bitwise-equal variables."""
    files = sorted((local_dir / "results").rglob("*.nc"))
    assert files, f"no NetCDF results under {local_dir}"
    for local_file in files:
        slurm_file = slurm_dir / local_file.relative_to(local_dir)
        assert slurm_file.is_file(), f"{slurm_file} missing from the SLURM run"
        with xr.open_dataset(local_file) as a, xr.open_dataset(slurm_file) as b:
            assert set(a.variables) == set(b.variables), local_file
            for name in a.variables:
                va, vb = a[name].values, b[name].values
                assert va.dtype == vb.dtype and va.shape == vb.shape, (local_file, name)
                if va.dtype.kind in "fciub":
                    # Bitwise: also tells -0.0 from 0.0 and NaN payloads apart.
                    assert va.tobytes() == vb.tobytes(), f"{local_file}:{name} differs"
                else:
                    assert np.array_equal(va, vb), f"{local_file}:{name} differs"
    return len(files)


def _check_submissions(log: str, workdir: Path, expected: int) -> list[str]:
    """The run's sbatch job ids, each completed in slurmctld's record with a SLURM log."""
    job_ids = SUBMITTED.findall(log)
    assert len(job_ids) == expected, f"expected {expected} sbatch submissions:\n{log[-4000:]}"
    for job_id in job_ids:
        job = _scontrol_job(job_id)
        assert job.get("JobState") == "COMPLETED", job
        assert job.get("BatchFlag") == "1", job  # an sbatch job, not an srun
        assert job.get("Comment", "").startswith("rule_"), job
        logs = list((workdir / ".snakemake" / "slurm_logs").rglob(f"{job_id}.log"))
        assert logs, f"no SLURM log for job {job_id}"
    return job_ids


def test_toy_workflow_through_sbatch_equals_local(slurm_cluster, tmp_path):
    """Grouped solver jobs go through sbatch; local aggregation; results bitwise equal."""
    slurm_dir, local_dir = tmp_path / "slurm", tmp_path / "local"
    shutil.copytree(TOY, slurm_dir)
    shutil.copytree(TOY, local_dir)

    _snakemake(local_dir, "--cores", "2", "--workflow-profile", "none")
    # 4 solver jobs in groups of 2: two sbatch submissions, run side by side on the node.
    log = _snakemake(
        slurm_dir,
        "--workflow-profile",
        str(PROFILE),
        "--group-components",
        "solve=2",
        *FAST_STATUS_CHECKS,
    )

    job_ids = _check_submissions(log, slurm_dir, expected=2)
    for job_id in job_ids:
        # two 5-min, 200 MB jobs in series: 1 CPU, 10 min, 200 MB (the profile's cores cap)
        job = _scontrol_job(job_id)
        assert job["NumCPUs"] == "1" and job["TimeLimit"] == "00:10:00", job
        assert job["MinMemoryNode"] == "200M", job
    with xr.open_dataset(slurm_dir / "results" / "summary.nc") as summary:
        case_job_ids = summary.attrs["case_slurm_job_ids"].split(",")
        assert sorted(set(case_job_ids)) == sorted(job_ids)
        # aggregate is a local rule: it ran in snakemake's own process, not in a job
        assert summary.attrs["aggregate_slurm_job_id"] == ""
    assert _assert_netcdf_bitwise_equal(slurm_dir, local_dir) == 5


def test_study_through_sbatch_equals_local(slurm_cluster, tmp_path):
    """The real tiny study: solver batches through sbatch, bitwise equal to a local run.

    The target is the DAF table: all solver batches and the aggregation, not the figures
    (slow, and PNG/PDF bytes are not a numerical result).
    """
    snakefile = REPO / "Snakefile"
    if not snakefile.is_file() or not TINY_CONFIG.is_file():
        pytest.skip(f"the study pipeline is not there yet ({snakefile}, {TINY_CONFIG})")
    import pandas as pd

    target = "results/daf.parquet"
    # the target first: --configfile takes several values
    common = [target, "--snakefile", str(snakefile), "--configfile", str(TINY_CONFIG)]
    local_dir, slurm_dir = tmp_path / "local", tmp_path / "slurm"
    local_dir.mkdir()
    slurm_dir.mkdir()
    _snakemake(local_dir, *common, "--cores", "2", "--workflow-profile", "none")
    # One solver batch per submission here: both run side by side on the 2-CPU node, which
    # halves the test's wait; grouping several per submission is the toy test's business.
    log = _snakemake(
        slurm_dir,
        *common,
        "--workflow-profile",
        str(PROFILE),
        "--group-components",
        "solve=1",
        *FAST_STATUS_CHECKS,
    )

    # tiny.yaml: 2 speeds x 1 chunk = 2 solver batches, one submission each; daf_table is a
    # local rule (it ran in this snakemake process, not through sbatch)
    job_ids = _check_submissions(log, slurm_dir, expected=2)
    comments = [_scontrol_job(j)["Comment"] for j in job_ids]
    assert all(c.startswith("rule_solve_solve_") for c in comments), comments
    assert _assert_netcdf_bitwise_equal(slurm_dir, local_dir) >= 1
    pd.testing.assert_frame_equal(
        pd.read_parquet(slurm_dir / target), pd.read_parquet(local_dir / target), check_exact=True
    )


def test_profile_groups_every_solver_rule_of_the_default_study():
    """Every solver rule declares group "solve"; the profile cuts that group into submissions."""
    if not (REPO / "Snakefile").is_file():
        pytest.skip("the study pipeline is not there yet")
    import yaml

    profile = yaml.safe_load((PROFILE / "config.yaml").read_text())
    assert "groups" not in profile  # the rules name their group themselves
    assert any(c.startswith("solve=") for c in profile["group-components"])
    smk = (REPO / "workflow" / "rules" / "solve.smk").read_text()
    assert re.search(r'group:\s*"solve"', smk)
    assert profile["cores"] == 1  # see the profile: the plugin runs a group's jobs in series
