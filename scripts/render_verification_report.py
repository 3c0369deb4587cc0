"""Render docs/verification.md and its figures from the tables already in docs/data/.

What the workflow's rule ``verification_report`` does, without rerunning the solver studies
(the closed-form checks run here, in seconds): use it after regenerating only some tables,
e.g. the real-track section's (``snakemake --cores 2 docs/data/tracks_convergence.csv``),
when the whole ``snakemake --cores 2 verification`` is too slow for a busy machine.

Usage: ``python3 scripts/render_verification_report.py [DOCS]`` (default ``docs``), with the
workflow's configuration ``config/config.yaml`` and ``config/verification.yaml``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from hsrdyna.config.loader import load_config
from hsrdyna.verification import tables
from hsrdyna.verification.report import gather, render_report
from hsrdyna.verification.settings import read_settings
from hsrdyna.verification.solver_checks import td_fd_check

ROOT = Path(__file__).resolve().parent.parent


def main(docs: str = "docs") -> None:
    cfg = load_config(ROOT / "config" / "config.yaml")
    settings = read_settings(ROOT / "config" / "verification.yaml")
    data_dir = Path(docs) / "data"
    paths = {name: data_dir / name for name in tables.DATA_FILES}
    td = td_fd_check(tables.read_table(paths[tables.TD_VS_FD]), cfg, settings)
    path = render_report(
        gather(cfg, paths, td_fd=td),
        docs,
        generator="snakemake --cores 2 verification",
        config_note="The workflow's configuration (`config/config.yaml`)",
    )
    print(f"wrote {path}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
