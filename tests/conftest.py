"""Shared fixtures of the hsrdyna test suite, and how the suite runs (issue 24).

The default run (``python3 -m pytest``) runs on two pytest-xdist workers (``-n 2`` in
pyproject.toml's ``addopts``) and leaves out the tests marked ``slow``: the long verification
(convergence studies, JIT compiles, long real Snakemake runs), run by ``python3 -m pytest -m
slow`` (README, ``.ci/run``). Besides the tests marked ``@pytest.mark.slow`` in their files,
:data:`SLOW` marks some from here, so that the test files other work edits stay untouched.
"""

from __future__ import annotations

import os

import pytest

import hsrdyna
from hsrdyna.kernels import loader

# the tests compile kernel sources with numba's JIT: its on-disk cache in a folder per build
# tag, so that an edited kernel file never meets a stale entry of a function that calls it
loader.use_keyed_jit_cache()

#: tests marked ``slow`` from here (node ids; a name that no longer exists is ignored), each
#: with why it is long. Every capability keeps a quicker test in the default run (named here).
SLOW: dict[str, str] = {
    # numba's JIT compile of the batched kernel (about 30 s); the default run checks the built
    # kernel against the recorded numbers (test_unchanged.py) and CI's JIT step runs it
    "tests/test_batch.py::test_jit_batch_kernel_equals_the_built_one": "JIT compile",
    # the JIT compile of the one-at-a-time kernel; likewise
    "tests/test_kernels.py::test_ahead_of_time_kernels_equal_jit_bitwise": "JIT compile",
    # two full reruns of the workflow, figures included; the default run keeps the failed
    # case's recovery and the refusals (test_workflow_recovery.py)
    "tests/test_workflow_recovery.py::test_deleted_case_file_is_rebuilt_alone_by_a_plain_rerun": (
        "two real Snakemake runs with figures"
    ),
    "tests/test_workflow_recovery.py::test_damaged_case_file_is_named_the_table_kept_and_"
    "recovered": "two real Snakemake runs",
    # a full rerun of the repro rule twice; the default run checks its report of the study
    "tests/test_workflow.py::test_repro_passes_then_names_a_difference": "two real repro runs",
    # more of the rerun semantics (dry runs, a Snakemake start each); the default run keeps
    # test_changes_that_rerun_nothing[changes0], adding an amplitude and the second run
    "tests/test_workflow.py::test_changes_that_rerun_nothing[changes1]": "a Snakemake dry run",
    "tests/test_workflow.py::test_changes_that_rerun_nothing[changes2]": "a Snakemake dry run",
    "tests/test_workflow.py::test_adding_a_speed_runs_only_new_cases": "a Snakemake dry run",
    "tests/test_workflow.py::test_new_amplitude_solved_by_cli_reruns_only_aggregation": (
        "a real Snakemake run after the CLI"
    ),
    "tests/test_workflow.py::test_changing_physics_under_a_new_name_runs_every_case_there": (
        "a Snakemake dry run"
    ),
    # a second real run of the seed study; the default run keeps the seed study itself
    "tests/test_workflow_seed_studies.py::test_adding_a_seed_runs_only_the_new_cases": (
        "a real Snakemake run"
    ),
    # a real run of an axis study; the default run keeps the axis study itself
    "tests/test_workflow_studies.py::test_adding_an_axis_value_runs_only_the_new_cases": (
        "a real Snakemake run"
    ),
    # more Snakemake starts (each one about 7 s of CPU: Snakemake and the workflow's imports);
    # the in-process tests named check the same rules
    "tests/test_workflow.py::test_lint_and_format": "snakemake --lint and snakefmt",
    "tests/test_workflow_recovery.py::test_bad_grid_value_is_refused_before_any_job[changes0-"
    "\\u03bb = 100.0 m.*irregularity.rough_length = 2.0 m]": "a Snakemake dry run",
    "tests/test_workflow_recovery.py::test_bad_grid_value_is_refused_before_any_job[changes1-"
    "V = 600 km/h.*critical speed]": "a Snakemake dry run",
    # (above: [changes2] kept; below: test_other_physics_under_the_same_name_is_refused... kept)
    "tests/test_workflow_studies.py::test_a_finished_study_is_never_overwritten_by_another": (
        "two Snakemake dry runs"
    ),
    # (test_config.py, test_users_cli.py read YAML 1.2 in-process)
    "tests/test_workflow_studies.py::test_configfile_read_as_the_command_line_reads_it": (
        "three Snakemake dry runs"
    ),
    # (test_seed_axis_on_a_sinusoidal_config_is_refused_by_the_grid kept)
    "tests/test_workflow_seed_studies.py::test_seed_axis_on_a_sinusoidal_study_is_refused_"
    "before_any_job": "a Snakemake dry run",
    # (test_seed_statistics_match_numpy_on_the_table kept)
    "tests/test_workflow_seed_studies.py::test_study_stats_cli_writes_the_statistics": (
        "a subprocess recomputing the statistics"
    ),
    # (test_cli_discrete_alone_with_random_track_runs_and_says_what_was_chosen kept)
    "tests/test_users_cli.py::test_snakemake_discrete_alone": "two Snakemake dry runs",
    # (test_study_name_refused_alike_from_config_and_set kept)
    "tests/test_users_cli.py::test_snakemake_refuses_a_too_long_study_name": "a Snakemake dry run",
    # the tutorial: a case and a real Snakemake study of 4 cases with figures, in a subprocess
    "tests/test_workflow_tutorial.py::test_tutorial_runs_and_draws_its_figures": (
        "a real Snakemake study in a subprocess"
    ),
    # a real study through sbatch on the local SLURM, and locally, compared bitwise (minutes);
    # the default run keeps the profile's check (test_profile_groups_every_solver_rule...)
    "tests/test_slurm.py::test_toy_workflow_through_sbatch_equals_local": (
        "two real Snakemake runs, one through SLURM"
    ),
    "tests/test_slurm.py::test_study_through_sbatch_equals_local": (
        "two real Snakemake studies, one through SLURM"
    ),
    # the same pipe as [0-args0] and [10-args1], with -q: a process and a critical speed each
    "tests/test_users_cli.py::test_head_closing_the_pipe_prints_no_traceback[10-args0]": (
        "a subprocess computing the critical speed"
    ),
    "tests/test_users_cli.py::test_head_closing_the_pipe_prints_no_traceback[0-args2]": (
        "a subprocess computing the critical speed"
    ),
    "tests/test_users_cli.py::test_head_closing_the_pipe_prints_no_traceback[10-args2]": (
        "a subprocess computing the critical speed"
    ),
}


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "xdist_group(name): tests of one group run on one xdist worker"
    )


def pytest_sessionstart(session: pytest.Session) -> None:
    """Build the ahead-of-time kernels once, in the controller, before the xdist workers
    start (they would otherwise build them side by side on a cold cache)."""
    if os.environ.get("PYTEST_XDIST_WORKER") or not getattr(
        session.config.option, "numprocesses", 0
    ):
        return
    from hsrdyna.kernels.loader import prepare_kernels

    prepare_kernels()


#: test files whose tests start processes (Snakemake, the CLI): run first, so that the two
#: workers do not end on a long tail of them
_FIRST = ("test_workflow", "test_users_cli", "test_study_critical", "test_slurm", "test_train")


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    items.sort(key=lambda item: not item.path.name.startswith(_FIRST))  # stable: else unchanged
    for item in items:
        if item.nodeid in SLOW:
            item.add_marker(pytest.mark.slow)
        group = _module_fixture_group(item) or _JIT_GROUPS.get(item.path.name)
        if group:
            item.add_marker(pytest.mark.xdist_group(group))


#: test files that compile the same numba functions (on a cold cache: a fresh clone, or after
#: an edit of a kernel file): each group runs on one worker, so that each function is compiled
#: once, not by both workers side by side (about 20 s of compilation saved on a cold cache)
_JIT_GROUPS = {
    "test_soil_dispersion.py": "jit:soil",
    "test_soil_green.py": "jit:soil",
    "test_train_speed.py": "jit:train",
    "test_kernels.py": "jit:train",
}


def _module_fixture_group(item: pytest.Item) -> str | None:
    """The xdist group of a test that uses module-scoped fixtures (a Snakemake study, a local
    SLURM...): the tests sharing them run on one worker, so each is built once."""
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return None
    names = sorted(
        name for name, defs in info.name2fixturedefs.items() if defs and defs[-1].scope == "module"
    )
    return f"{item.path.stem}:{','.join(names)}" if names else None


@pytest.fixture(scope="session")
def cfg() -> hsrdyna.Config:
    """The default configuration (docs/model.md §8, with the study's converged mesh)."""
    return hsrdyna.load_config()


@pytest.fixture(scope="session")
def base_case() -> dict[str, float]:
    """The paper's base case."""
    return {"speed_kmh": 200.0, "wavelength_m": 1.0, "amplitude_mm": 0.5}
