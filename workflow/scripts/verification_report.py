"""Render docs/verification.md and its figures from the checks and docs/data/*.csv."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.config.loader import config_from_dict  # noqa: E402
from hsrdyna.verification import tables  # noqa: E402
from hsrdyna.verification.discrete import (  # noqa: E402
    DISCRETE_SLEEPER_PASSING,
    DISCRETE_WINDOW_VS_FIXED,
)
from hsrdyna.verification.report import gather, render_report  # noqa: E402
from hsrdyna.verification.settings import settings_from_dict  # noqa: E402
from hsrdyna.verification.solver_checks import td_fd_check  # noqa: E402
from hsrdyna.verification.trains import TRAINS_TABLE  # noqa: E402

cfg = config_from_dict(snakemake.params["config"])  # noqa: F821
settings = settings_from_dict(snakemake.params["settings"])  # noqa: F821
inp = snakemake.input  # noqa: F821
paths = {
    tables.CONVERGENCE_DAF: inp["convergence_daf"],
    tables.CONVERGENCE_LADDER: inp["convergence_ladder"],
    tables.WINDOW_VS_FIXED: inp["window_vs_fixed"],
    tables.WINDOW_PARAMETERS: inp["window_parameters"],
    tables.TD_VS_FD: inp["td_vs_fd"],
    tables.TRACKS_CONVERGENCE: inp["tracks_convergence"],
    tables.TRACKS_DIPPED_JOINT: inp["tracks_dipped_joint"],
    tables.TRACKS_WHEEL_FLAT: inp["tracks_wheel_flat"],
    DISCRETE_WINDOW_VS_FIXED: inp["discrete_window"],
    DISCRETE_SLEEPER_PASSING: inp["discrete_sleeper_passing"],
    # written by `hsrdyna verify-trains` (about a minute); the section is shown when it exists
    TRAINS_TABLE: Path(snakemake.output["report"]).parent / "data" / TRAINS_TABLE,  # noqa: F821
}
td = td_fd_check(tables.read_table(inp["td_vs_fd"]), cfg, settings)
path = render_report(
    gather(cfg, paths, td_fd=td),
    Path(snakemake.output["report"]).parent,  # noqa: F821
    generator="snakemake --cores 2 verification",
    config_note="The workflow's configuration (`config/config.yaml`)",
)
print(f"wrote {path}", file=sys.stderr)
