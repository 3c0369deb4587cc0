"""The parametric study: grid, case files, batches, the DAF table, the summary, repro check.

One module per job:

- :mod:`~hsrdyna.study.cases`: :class:`Case`, case file paths, the grid, batches, and what a
  case depends on (:func:`physics_config`);
- :mod:`~hsrdyna.study.layout`: where every file of a study lives (:class:`StudyLayout`);
- :mod:`~hsrdyna.study.membership`: whether a case file belongs to the study
  (:func:`check_case_file`);
- :mod:`~hsrdyna.study.configfiles`: the workflow's config files read as the CLI reads them;
- :mod:`~hsrdyna.study.runner`: solving cases into case files (:func:`run_cases`);
- :mod:`~hsrdyna.study.table`: the DAF table, Parquet and CSV (:func:`make_table`);
- :mod:`~hsrdyna.study.analysis`: resonant speeds, wheel-on-track frequency, base case;
- :mod:`~hsrdyna.study.summary`: the Markdown summary (:func:`write_summary`);
- :mod:`~hsrdyna.study.axis_summary`: the summary of any other study, over other axes
  (:func:`write_axis_summary`);
- :mod:`~hsrdyna.study.seeds`: the DAF statistics over seeds and their summary beside
  Eisenmann's factor (:func:`make_stats`, :func:`write_stats_summary`);
- :mod:`~hsrdyna.study.repro`: the reproducibility sample and the bitwise check.

Each study step is one function here, called by both the Snakemake scripts and the
``hsrdyna`` subcommands: :func:`solve_case_files`, :func:`make_table`, :func:`write_summary`,
:func:`hsrdyna.plot.paper.draw_figure`, :func:`repro_solve`, :func:`write_repro_report`.
"""

from __future__ import annotations

from hsrdyna.study.analysis import (
    BASE_CASE,
    base_case,
    nearest,
    resonant_speeds,
    rough_zone_step_mm,
    wheel_track_frequency,
)
from hsrdyna.study.axis_summary import axis_summary_markdown, write_axis_summary
from hsrdyna.study.cases import (
    AXES,
    CASE_PATTERN,
    PHYSICS_SECTIONS,
    SEED_AXIS,
    SPEED_PATTERN,
    WILDCARD_CONSTRAINTS,
    Case,
    batch_key,
    batches,
    case_path,
    case_physics,
    case_steps,
    check_cases,
    check_seed_axis,
    chunk_cases,
    config_from_physics,
    format_value,
    open_case,
    pair_chunks,
    parse_case_path,
    parse_value,
    physics_config,
    study_axes,
    study_grid,
)
from hsrdyna.study.configfiles import merge_config_data, read_config_files, workflow_config_data
from hsrdyna.study.critical import (
    critical_speed_config,
    critical_speed_rows,
    soil_axis_figure_keys,
    write_critical_speeds,
)
from hsrdyna.study.layout import LOGS, RESULTS, StudyLayout
from hsrdyna.study.membership import (
    CaseFileError,
    ForeignCaseFileError,
    check_case_file,
    existing_case_files,
    read_case_config,
)
from hsrdyna.study.repro import (
    ReproError,
    compare_datasets,
    repro_cases,
    repro_check,
    repro_solve,
    write_repro_report,
)
from hsrdyna.study.runner import run_cases, solve_case_files
from hsrdyna.study.seeds import (
    axis_figure_keys,
    eisenmann_quality,
    make_stats,
    paper_study_reason,
    read_stats,
    seed_statistics,
    stats_summary_markdown,
    write_stats,
    write_stats_summary,
)
from hsrdyna.study.summary import summary_markdown, write_summary
from hsrdyna.study.table import (
    DAF_COLUMNS,
    axis_column,
    case_coordinates,
    daf_table,
    make_table,
    read_daf_table,
    read_table_metadata,
    write_daf_table,
)

__all__ = [
    "axis_summary_markdown",
    "write_axis_summary",
    "AXES",
    "BASE_CASE",
    "CASE_PATTERN",
    "DAF_COLUMNS",
    "LOGS",
    "PHYSICS_SECTIONS",
    "RESULTS",
    "SEED_AXIS",
    "SPEED_PATTERN",
    "WILDCARD_CONSTRAINTS",
    "Case",
    "CaseFileError",
    "ForeignCaseFileError",
    "ReproError",
    "StudyLayout",
    "axis_column",
    "axis_figure_keys",
    "base_case",
    "batch_key",
    "batches",
    "case_coordinates",
    "case_path",
    "case_physics",
    "case_steps",
    "check_case_file",
    "check_cases",
    "check_seed_axis",
    "eisenmann_quality",
    "make_stats",
    "paper_study_reason",
    "read_stats",
    "seed_statistics",
    "stats_summary_markdown",
    "write_stats",
    "write_stats_summary",
    "chunk_cases",
    "compare_datasets",
    "config_from_physics",
    "daf_table",
    "existing_case_files",
    "format_value",
    "make_table",
    "merge_config_data",
    "nearest",
    "open_case",
    "pair_chunks",
    "parse_case_path",
    "parse_value",
    "physics_config",
    "read_case_config",
    "read_config_files",
    "read_daf_table",
    "read_table_metadata",
    "repro_cases",
    "repro_check",
    "repro_solve",
    "resonant_speeds",
    "rough_zone_step_mm",
    "run_cases",
    "solve_case_files",
    "study_axes",
    "study_grid",
    "summary_markdown",
    "wheel_track_frequency",
    "workflow_config_data",
    "write_daf_table",
    "write_repro_report",
    "write_summary",
    "critical_speed_rows",
    "critical_speed_config",
    "soil_axis_figure_keys",
    "write_critical_speeds",
]
