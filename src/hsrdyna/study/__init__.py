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
- :mod:`~hsrdyna.study.rows`: the table's values of the files a solver job wrote, kept by it
  (:func:`rows_file`);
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

The names are imported on first use (PEP 562): a solver job that only solves cases does not
import the table's, the summary's and the statistics' dependencies (pandas, pyarrow).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

#: where each public name lives
_EXPORTS: dict[str, tuple[str, ...]] = {
    "hsrdyna.study.analysis": (
        "BASE_CASE",
        "base_case",
        "nearest",
        "resonant_speeds",
        "rough_zone_step_mm",
        "wheel_track_frequency",
    ),
    "hsrdyna.study.cases": (
        "AXES",
        "CASE_PATTERN",
        "PHYSICS_SECTIONS",
        "SEED_AXIS",
        "SPEED_PATTERN",
        "WILDCARD_CONSTRAINTS",
        "Case",
        "batch_key",
        "batches",
        "case_path",
        "case_physics",
        "case_steps",
        "check_cases",
        "check_seed_axis",
        "chunk_cases",
        "config_from_physics",
        "format_value",
        "open_case",
        "pair_chunks",
        "parse_case_path",
        "parse_value",
        "physics_config",
        "study_axes",
        "study_grid",
    ),
    "hsrdyna.study.configfiles": (
        "merge_config_data",
        "read_config_files",
        "workflow_config_data",
    ),
    "hsrdyna.study.critical": (
        "critical_speed_config",
        "critical_speed_rows",
        "soil_axis_figure_keys",
        "write_critical_speeds",
    ),
    "hsrdyna.study.layout": (
        "LOGS",
        "RESULTS",
        "StudyLayout",
    ),
    "hsrdyna.study.membership": (
        "CaseFileError",
        "ForeignCaseFileError",
        "check_case_file",
        "existing_case_files",
        "read_case_config",
    ),
    "hsrdyna.study.repro": (
        "ReproError",
        "compare_datasets",
        "repro_cases",
        "repro_check",
        "repro_solve",
        "write_repro_report",
    ),
    "hsrdyna.study.runner": (
        "run_cases",
        "solve_case_files",
    ),
    "hsrdyna.study.rows": ("rows_file",),
    "hsrdyna.study.seeds": (
        "axis_figure_keys",
        "eisenmann_quality",
        "make_stats",
        "paper_study_reason",
        "read_stats",
        "seed_statistics",
        "stats_summary_markdown",
        "write_stats",
        "write_stats_summary",
    ),
    "hsrdyna.study.summary": (
        "summary_markdown",
        "write_summary",
    ),
    "hsrdyna.study.axis_summary": (
        "axis_summary_markdown",
        "write_axis_summary",
    ),
    "hsrdyna.study.table": (
        "DAF_COLUMNS",
        "axis_column",
        "case_coordinates",
        "daf_table",
        "make_table",
        "read_daf_table",
        "read_table_metadata",
        "write_daf_table",
    ),
}
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = [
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
    "rows_file",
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
    "axis_summary_markdown",
    "write_axis_summary",
]

if TYPE_CHECKING:  # the names for static tools; at run time: __getattr__
    from hsrdyna.study.analysis import (
        BASE_CASE,
        base_case,
        nearest,
        resonant_speeds,
        rough_zone_step_mm,
        wheel_track_frequency,
    )  # noqa: F401
    from hsrdyna.study.axis_summary import (
        axis_summary_markdown,
        write_axis_summary,
    )  # noqa: F401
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
    )  # noqa: F401
    from hsrdyna.study.configfiles import merge_config_data, read_config_files, workflow_config_data  # noqa: F401
    from hsrdyna.study.critical import (
        critical_speed_config,
        critical_speed_rows,
        soil_axis_figure_keys,
        write_critical_speeds,
    )  # noqa: F401
    from hsrdyna.study.layout import LOGS, RESULTS, StudyLayout  # noqa: F401
    from hsrdyna.study.membership import (
        CaseFileError,
        ForeignCaseFileError,
        check_case_file,
        existing_case_files,
        read_case_config,
    )  # noqa: F401
    from hsrdyna.study.repro import (
        ReproError,
        compare_datasets,
        repro_cases,
        repro_check,
        repro_solve,
        write_repro_report,
    )  # noqa: F401
    from hsrdyna.study.rows import rows_file  # noqa: F401
    from hsrdyna.study.runner import run_cases, solve_case_files  # noqa: F401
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
    )  # noqa: F401
    from hsrdyna.study.summary import summary_markdown, write_summary  # noqa: F401
    from hsrdyna.study.table import (
        DAF_COLUMNS,
        axis_column,
        case_coordinates,
        daf_table,
        make_table,
        read_daf_table,
        read_table_metadata,
        write_daf_table,
    )  # noqa: F401


def __getattr__(name: str):
    """Import the module of a public name when the name is first used."""
    try:
        module = _MODULE_OF[name]
    except KeyError:
        raise AttributeError(f"module 'hsrdyna.study' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
