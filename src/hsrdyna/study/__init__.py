"""The parametric study: grid, case files, batches, the DAF table, the summary, repro check.

One module per job:

- :mod:`~hsrdyna.study.cases`: :class:`Case`, case file paths, the grid, batches, and what a
  case depends on (:func:`physics_config`);
- :mod:`~hsrdyna.study.layout`: where every file of a study lives (:class:`StudyLayout`);
- :mod:`~hsrdyna.study.runner`: solving cases into case files (:func:`run_cases`);
- :mod:`~hsrdyna.study.table`: the DAF table, Parquet and CSV (:func:`make_table`);
- :mod:`~hsrdyna.study.analysis`: resonant speeds, wheel-on-track frequency, base case;
- :mod:`~hsrdyna.study.summary`: the Markdown summary (:func:`write_summary`);
- :mod:`~hsrdyna.study.repro`: the reproducibility sample and the bitwise check.

Each study step is one function here, called by both the Snakemake scripts and the
``hsrdyna`` subcommands: :func:`solve_case_files`, :func:`make_table`, :func:`write_summary`,
:func:`hsrdyna.figures.draw_figure`, :func:`repro_solve`, :func:`write_repro_report`.
"""

from __future__ import annotations

from .analysis import (
    BASE_CASE,
    base_case,
    nearest,
    resonant_speeds,
    rough_zone_step_mm,
    wheel_track_frequency,
)
from .cases import (
    AXES,
    CASE_PATTERN,
    PHYSICS_SECTIONS,
    WILDCARD_CONSTRAINTS,
    Case,
    case_path,
    case_steps,
    chunk_cases,
    config_from_physics,
    format_value,
    open_case,
    pair_chunks,
    parse_case_path,
    physics_config,
    study_grid,
)
from .layout import RESULTS, StudyLayout
from .repro import (
    ReproError,
    compare_datasets,
    repro_cases,
    repro_check,
    repro_solve,
    write_repro_report,
)
from .runner import run_cases, solve_case_files
from .summary import summary_markdown, write_summary
from .table import (
    DAF_COLUMNS,
    daf_table,
    make_table,
    read_daf_table,
    read_table_metadata,
    write_daf_table,
)

__all__ = [
    "AXES",
    "BASE_CASE",
    "CASE_PATTERN",
    "DAF_COLUMNS",
    "PHYSICS_SECTIONS",
    "RESULTS",
    "WILDCARD_CONSTRAINTS",
    "Case",
    "ReproError",
    "StudyLayout",
    "base_case",
    "case_path",
    "case_steps",
    "chunk_cases",
    "compare_datasets",
    "config_from_physics",
    "daf_table",
    "format_value",
    "make_table",
    "nearest",
    "open_case",
    "pair_chunks",
    "parse_case_path",
    "physics_config",
    "read_daf_table",
    "read_table_metadata",
    "repro_cases",
    "repro_check",
    "repro_solve",
    "resonant_speeds",
    "rough_zone_step_mm",
    "run_cases",
    "solve_case_files",
    "study_grid",
    "summary_markdown",
    "wheel_track_frequency",
    "write_daf_table",
    "write_repro_report",
    "write_summary",
]
