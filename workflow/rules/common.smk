# Helpers shared by the rules: the grid, its batches, paths and the config subtrees each rule
# receives as params. The logic lives in hsrdyna.study (paths: hsrdyna.study.StudyLayout, the
# one place that names them); this file only wires it up. Everything here runs when
# Snakemake plans the jobs, so a bad value stops the workflow before any job runs.
import math
import re
import sys

from hsrdyna import study as hs
from hsrdyna.config import config_from_dict
from hsrdyna.plot.paper import FIGURE_NAMES, FIGURE_SOURCES, figure_options

# The config as the package resolves it (defaults filled, numbers normalised), so a value
# written as 24000 or 24000.0 or left at its default gives the same params and no rerun.
CFG = config_from_dict(config)
# What a case depends on: every physics section, not the study grid.
PHYSICS = hs.physics_config(CFG)

# results/ for the default study, results/NAME/ (logs/NAME/) for study.name: NAME
LAYOUT = hs.StudyLayout.of(CFG.study)
RESULTS = str(LAYOUT.results)
LOGS = str(LAYOUT.logs)
# Every case (extra axes of study.axes validated and resolved), checked with the model's
# own validation (hsrdyna.model.build.check_model): a case the model refuses stops the workflow
# here, naming the case and the key. STEPS: Newmark steps per case, for the job runtimes.
GRID = hs.study_grid(CFG)
STEPS = hs.check_cases(CFG, GRID)
CASE_FILES = [str(LAYOUT.case(case)) for case in GRID]
# Existing case files must belong to this study (readable, computed with its physics):
# a damaged file or one of another study stops the workflow here, naming the file. The
# others are done; only the missing cases are batched, so a finished case never reruns.
DONE, MISSING = hs.existing_case_files(CFG, GRID, CASE_FILES)
BATCHES = hs.batches(MISSING, CFG.study.batch_size)

# The paper's figures and summary need the paper's study: a sinusoid, no extra axes
# (hsrdyna.study.paper_study_reason says why not). A seed axis adds the DAF statistics over
# the seeds, their figure against speed and a summary beside Eisenmann's factor.
SKIPPED = hs.paper_study_reason(CFG)
PAPER_STUDY = not SKIPPED
SEED_STUDY = hs.SEED_AXIS in CFG.study.axes
BASE = hs.base_case(CFG.study)
BASE_FILE = str(LAYOUT.case(BASE))
REPRO = hs.repro_cases(CFG)
FIGURE_FILES = [str(path) for number in FIGURE_NAMES for path in LAYOUT.figure(number)]
PAPER_OUTPUTS = [str(LAYOUT.summary), *FIGURE_FILES] if PAPER_STUDY else []

# Measured solver cost (docs/performance.md, "Study pipeline"), used for the resources of the
# solver jobs: wall time per Newmark step of the default mesh and peak memory of one job.
# The runtime asked for is twice the estimate plus the job start, rounded up to minutes.
SECONDS_PER_STEP = 2.5e-5
JOB_START_S = 5.0
SOLVE_MEM_MB = 1000


def runtime_min(cases):
    """Runtime [min] to request for solving ``cases`` in one job (steps: hs.check_cases)."""
    steps = sum(
        STEPS[case] if case in STEPS else hs.case_steps(CFG, case) for case in cases
    )
    seconds = JOB_START_S + 2.0 * SECONDS_PER_STEP * steps
    return max(1, math.ceil(seconds / 60.0))


def batch_priority(batch):
    """Scheduling priority of a batch: its time steps in units of 10^5 (longest first)."""
    steps = sum(
        STEPS[case] if case in STEPS else hs.case_steps(CFG, case) for case in batch
    )
    return int(steps // 100000)


def batch_label(batch):
    """Name of a batch's log and benchmark: its shared axis values and its first case."""
    first = batch[0]
    shared, _ = hs.batch_key(first)
    folders = [f"{k}~{hs.format_value(k, v)}" for k, v in shared]
    rest = first.wildcards
    if not first.sinusoidal:
        # the first case's other axis values (the seed, ...), then the speed
        own = [
            f"{k}~{hs.format_value(k, v)}"
            for k, v in first.settings
            if (k, v) not in shared
        ]
        first_label = "from_" + ("_".join(own) or "first")
        parts = [*folders, f"speed_kmh~{rest['speed_kmh']}", first_label]
        return "/".join(parts)
    return "/".join(
        [
            *folders,
            f"speed_kmh~{rest['speed_kmh']}",
            f"from_wavelength_m~{rest['wavelength_m']}_amplitude_mm~{rest['amplitude_mm']}",
        ]
    )


def figure_source(number):
    """The input of figure ``number``: the base case file or the study table."""
    if FIGURE_SOURCES[number] == "case":
        return BASE_FILE
    return rules.daf_table.output.parquet
