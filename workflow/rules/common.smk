# Helpers shared by the rules: the grid, its batches, paths and the config subtrees each rule
# receives as params. The logic lives in hsrdyna.study (paths: hsrdyna.study.StudyLayout, the
# one place that names them); this file only wires it up.
import math

from hsrdyna import study as hs
from hsrdyna.config import config_from_dict
from hsrdyna.figures import FIGURE_NAMES, FIGURE_SOURCES, figure_options

# The config as the package resolves it (defaults filled, numbers normalised), so a value
# written as 24000 or 24000.0 or left at its default gives the same params and no rerun.
CFG = config_from_dict(config)
# What a case depends on: every physics section, not the study grid.
PHYSICS = hs.physics_config(CFG)

LAYOUT = hs.StudyLayout()
RESULTS = str(LAYOUT.results)
CASE = f"{RESULTS}/{hs.CASE_PATTERN}"
GRID = hs.study_grid(CFG.study)
CASE_FILES = [str(LAYOUT.case(case)) for case in GRID]
CHUNKS = hs.pair_chunks(CFG.study)
BASE = hs.base_case(CFG.study)
BASE_FILE = str(LAYOUT.case(BASE))
REPRO = hs.repro_cases(CFG.study)
FIGURE_FILES = [str(path) for number in FIGURE_NAMES for path in LAYOUT.figure(number)]

# Measured solver cost (docs/performance.md, "Study pipeline"), used for the resources of the
# solver jobs: wall time per Newmark step of the default mesh and peak memory of one job.
# The runtime asked for is twice the estimate plus the job start, rounded up to minutes.
SECONDS_PER_STEP = 2.5e-5
JOB_START_S = 5.0
SOLVE_MEM_MB = 1000


def runtime_min(cases):
    """Runtime [min] to request for solving ``cases`` in one job (steps: hs.case_steps)."""
    steps = sum(hs.case_steps(CFG, case) for case in cases)
    seconds = JOB_START_S + 2.0 * SECONDS_PER_STEP * steps
    return max(1, math.ceil(seconds / 60.0))


def chunk_outputs(chunk):
    """Named outputs (case_00, case_01, ...) of a solver batch, with the speed a wildcard."""
    outputs = {}
    for i, (lam, a) in enumerate(chunk):
        outputs[f"case_{i:02d}"] = CASE.format(
            speed_kmh="{speed_kmh}",
            wavelength_m=hs.format_value("wavelength_m", lam),
            amplitude_mm=hs.format_value("amplitude_mm", a),
        )
    return outputs


wildcard_constraints:
    speed_kmh=hs.WILDCARD_CONSTRAINTS["speed_kmh"],
