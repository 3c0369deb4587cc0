# Helpers shared by the rules: the grid, its batches, paths and the config subtrees each rule
# receives as params. The logic lives in hsrdyna.study; this file only wires it up.
import math

from hsrdyna import study as hs
from hsrdyna.config import config_from_dict
from hsrdyna.figures import FIGURE_NAMES

# The config as the package resolves it (defaults filled, numbers normalised), so a value
# written as 24000 or 24000.0 or left at its default gives the same params and no rerun.
CFG = config_from_dict(config)
# What a case depends on: every physics section, not the study grid.
PHYSICS = hs.physics_config(CFG)

RESULTS = "results"
CASE = f"{RESULTS}/{hs.CASE_PATTERN}"
GRID = hs.study_grid(CFG)
CASE_FILES = [str(case.path(RESULTS)) for case in GRID]
CHUNKS = hs.pair_chunks(CFG)
BASE = hs.base_case(CFG)
BASE_FILE = str(BASE.path(RESULTS))
# Figure 4 draws the stored rail snapshot nearest to t = 0.55 s (paper fig. 4b)
SNAPSHOT_TIME = hs.nearest(CFG.output.snapshot_times or [0.55], 0.55)
REPRO = hs.repro_cases(CFG)
REPRO_DIR = f"{RESULTS}/repro"
FIGURE_FILES = [
    f"{RESULTS}/figures/{stem}.{ext}"
    for stem in FIGURE_NAMES.values()
    for ext in ("png", "pdf")
]

# Measured solver cost (docs/performance.md, "Study pipeline"), used for the resources of the
# solver jobs: wall time per Newmark step of the default mesh and peak memory of one job.
# The runtime asked for is twice the estimate plus the job start, rounded up to minutes.
SECONDS_PER_STEP = 2.5e-5
JOB_START_S = 5.0
SOLVE_MEM_MB = 1000


def case_steps(case):
    """Newmark steps of one case: car centre from x = 0 until the trailing wheel is past."""
    veh, irr, scen = CFG.vehicle, CFG.irregularity, CFG.scenario
    trailing = veh.bogie_half_distance + veh.wheelbase_half
    distance = irr.rough_start + irr.rough_length + scen.run_out + trailing
    return distance / (case.speed_kmh / 3.6) / CFG.solver.time_step


def runtime_min(cases):
    """Runtime [min] to request for solving ``cases`` in one job."""
    seconds = JOB_START_S + 2.0 * SECONDS_PER_STEP * sum(case_steps(c) for c in cases)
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
