"""The study subcommands: ``study-grid``, ``study-solve``, ``study-table``, ``study-stats``,
``study-summary``, ``figures`` and ``repro-check``.

Each calls the same package function as the workflow's script for that step (see
:mod:`hsrdyna.study`), with its paths from :class:`hsrdyna.study.StudyLayout`.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hsrdyna.cli.common import (
    UNITS,
    add_config_arguments,
    add_results_argument,
    config_from_args,
    positive_int,
    positive_number,
    status,
)

if TYPE_CHECKING:
    from hsrdyna.config.loader import Config
    from hsrdyna.study import StudyLayout

__all__ = ["register"]


def _layout(args: argparse.Namespace, cfg: Config) -> StudyLayout:
    from hsrdyna.study import StudyLayout

    return StudyLayout.of(cfg.study, None if args.results is None else Path(args.results))


def _grid_paths(cfg: Config, layout: StudyLayout) -> list[Path]:
    from hsrdyna.errors import ConfigError
    from hsrdyna.study import study_grid

    paths = [layout.case(c) for c in study_grid(cfg)]
    missing = [p for p in paths if not p.exists()]
    if missing:
        raise ConfigError(
            f"{len(missing)} of {len(paths)} case files missing under {layout.results} (first: "
            f"{missing[0]}); run `hsrdyna study-solve --missing` or `snakemake` first"
        )
    return paths


def _cmd_grid(args: argparse.Namespace) -> int:
    from hsrdyna.study import batches, check_cases, study_grid

    cfg = config_from_args(args)
    layout = _layout(args, cfg)
    grid = study_grid(cfg)
    check_cases(cfg, grid)
    missing = [c for c in grid if not layout.case(c).exists()]
    batch_of = {
        c: k for k, batch in enumerate(batches(missing, cfg.study.batch_size)) for c in batch
    }
    for case in grid:
        path = layout.case(case)
        state = f"solve_{batch_of[case]}\tmissing" if case in batch_of else "-\tdone"
        print(f"{path}\t{state}")
    return 0


def _cmd_solve(args: argparse.Namespace) -> int:
    from hsrdyna.study import check_cases, run_cases, study_grid

    cfg = config_from_args(args)
    layout = _layout(args, cfg)
    cases = study_grid(cfg)
    if args.speed_kmh:
        wanted = set(args.speed_kmh)
        cases = [c for c in cases if c.speed_kmh in wanted]
    check_cases(cfg, cases)
    written = run_cases(cfg, cases, [layout.case(c) for c in cases], skip_existing=args.missing)
    status(f"{len(written)} case files written under {layout.results}")
    return 0


def _cmd_table(args: argparse.Namespace) -> int:
    from hsrdyna.study import make_table

    cfg = config_from_args(args)
    layout = _layout(args, cfg)
    df = make_table(_grid_paths(cfg, layout), layout.table_parquet, layout.table_csv, cfg)
    status(f"wrote {layout.table_parquet} and {layout.table_csv} ({len(df)} rows)")
    return 0


def _paper_study(cfg: Config, what: str) -> None:
    """Refuse ``what`` (the summary, the figures) for a study other than the paper's (extra
    axes, or an irregularity kind other than sinusoidal)."""
    from hsrdyna.errors import ConfigError

    key = "study.axes" if cfg.study.axes else "irregularity.kind"
    if cfg.study.axes:
        value = ", ".join(cfg.study.axes)
    else:
        value = cfg.irregularity.kind
    if cfg.study.axes or cfg.irregularity.kind != "sinusoidal":
        raise ConfigError(
            f"config key '{key}' = {value}: {what} draw(s) the paper's speed x wavelength x "
            "amplitude study of a sinusoid only; the table has one column per axis (a seed "
            "axis: `hsrdyna study-stats`)"
        )


def _cmd_stats(args: argparse.Namespace) -> int:
    from hsrdyna.errors import ConfigError
    from hsrdyna.plot.daf_speed import draw_axis_figure, draw_stats_figure
    from hsrdyna.study import SEED_AXIS, axis_figure_keys, make_stats, write_stats_summary

    cfg = config_from_args(args)
    layout = _layout(args, cfg)
    keys = axis_figure_keys(cfg)
    if SEED_AXIS not in cfg.study.axes and not keys:
        raise ConfigError(
            f"config key 'study.axes' = {dict(cfg.study.axes)!r}: study-stats needs a seed axis "
            f"(study.axes.{SEED_AXIS}) or a numeric axis to draw the DAF against"
        )
    if not layout.table_parquet.exists():
        raise ConfigError(
            f"{layout.table_parquet} is missing; run `hsrdyna study-table` or `snakemake` first"
        )
    if SEED_AXIS in cfg.study.axes:
        stats = make_stats(layout.table_parquet, layout.stats_parquet, layout.stats_csv, cfg)
        status(f"wrote {layout.stats_parquet} and {layout.stats_csv} ({len(stats)} rows)")
        for path in draw_stats_figure(layout.stats_parquet, layout.stats_figure()):
            print(path)
        write_stats_summary(layout.stats_parquet, layout.summary, cfg)
        status(f"wrote {layout.summary}")
    for key in keys:
        for path in draw_axis_figure(layout.table_parquet, key, layout.axis_figure(key)):
            print(path)
    return 0


def _need_results(*paths_and_command: Any) -> None:
    """Refuse in one line a step over results that are not there (no study run yet)."""
    from hsrdyna.errors import ConfigError

    *paths, command = paths_and_command
    missing = [p for p in paths if not Path(p).is_file()]
    if missing:
        raise ConfigError(
            f"hsrdyna {command}: no results to read: {missing[0]} does not exist; solve the "
            "study first (snakemake --cores 2, or hsrdyna study-solve then study-table, with "
            "the same --config and --results)"
        )


def _cmd_summary(args: argparse.Namespace) -> int:
    from hsrdyna.study import (
        SEED_AXIS,
        base_case,
        write_axis_summary,
        write_stats_summary,
        write_summary,
    )

    cfg = config_from_args(args)
    layout = _layout(args, cfg)
    if SEED_AXIS in cfg.study.axes:  # a seed study: the statistics beside Eisenmann's factor
        _need_results(layout.stats_parquet, "study-summary (after study-stats)")
        text = write_stats_summary(layout.stats_parquet, layout.summary, cfg)
    elif cfg.study.axes or cfg.irregularity.kind != "sinusoidal":  # any other axes
        _need_results(layout.table_parquet, "study-summary")
        text = write_axis_summary(layout.table_parquet, layout.summary, cfg)
    else:  # the paper's study: the headline numbers
        base = layout.case(base_case(cfg.study))
        _need_results(layout.table_parquet, base, "study-summary")
        text = write_summary(layout.table_parquet, base, layout.summary, cfg)
    print(text, end="")
    status(f"wrote {layout.summary}")
    return 0


def _cmd_figures(args: argparse.Namespace) -> int:
    from hsrdyna.plot.paper import study_figures
    from hsrdyna.study import base_case

    cfg = config_from_args(args)
    _paper_study(cfg, "Figures 3-6")
    layout = _layout(args, cfg)
    base = layout.case(base_case(cfg.study))
    _need_results(layout.table_parquet, base, "figures")
    for path in study_figures(layout.table_parquet, base, layout.figures, cfg):
        print(path)
    return 0


def _cmd_repro(args: argparse.Namespace) -> int:
    from hsrdyna.study import ReproError, repro_cases, repro_solve, write_repro_report

    cfg = config_from_args(args)
    layout = _layout(args, cfg)
    cases = repro_cases(cfg, args.sample)
    repro_solve(cfg, [layout.repro_case(c) for c in cases])
    pairs = [(layout.case(c), layout.repro_case(c)) for c in cases]
    try:
        lines = write_repro_report(pairs, layout.repro_report)
    except ReproError as exc:
        print(exc)
        return 1
    print("\n".join(lines))
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the study subcommands."""

    def add(
        name: str, func: Callable[[argparse.Namespace], int], help_: str
    ) -> argparse.ArgumentParser:
        p = subparsers.add_parser(name, help=help_, description=help_)
        add_config_arguments(p)
        add_results_argument(p)
        p.set_defaults(func=func)
        return p

    add("study-grid", _cmd_grid, "list the study's case files, their batch and whether done")
    p = add("study-solve", _cmd_solve, "solve study cases into one NetCDF file each")
    p.add_argument(
        "--speed-kmh",
        type=positive_number,
        action="append",
        metavar="V",
        help=f"only this {UNITS['speed_kmh']} (repeatable)",
    )
    p.add_argument(
        "--missing",
        action="store_true",
        help="skip cases whose file exists and belongs to the study (other files are refused)",
    )
    add(
        "study-table",
        _cmd_table,
        "build the study table daf.parquet and daf.csv from the case files",
    )
    add(
        "study-stats",
        _cmd_stats,
        "seed axis: DAF statistics over the seeds (daf_stats.parquet, .csv), their figure "
        "against speed beside Eisenmann's factor and summary.md; numeric axes: DAF vs axis",
    )
    add(
        "study-summary",
        _cmd_summary,
        "write results/[NAME/]summary.md from the study table (any kind of study)",
    )
    add("figures", _cmd_figures, "draw Figures 3-6 (PNG and PDF) under results/figures/")
    p = add(
        "repro-check",
        _cmd_repro,
        "recompute a sample of cases into results/repro/ and compare them bitwise",
    )
    p.add_argument(
        "--sample",
        type=positive_int,
        default=None,
        metavar="N",
        help="number of cases (default: study.repro_sample)",
    )
    p = subparsers.add_parser(
        "build-kernels",
        help="compile the time-stepping kernels for this machine now (the install step)",
        description=(
            "Compile the ahead-of-time kernels for this machine into the cache folder "
            "(HSRDYNA_CACHE_DIR or the user's cache), if they are not built yet: about 80 s on "
            "2 cores, once, so that the first study does not wait for it (docs/kernel.md)."
        ),
    )
    p.set_defaults(func=_cmd_build_kernels)


def _cmd_build_kernels(args: argparse.Namespace) -> int:
    """``hsrdyna build-kernels``: :func:`hsrdyna.kernels.loader.prepare_kernels`; 0 when the
    kernels are built (or ``HSRDYNA_KERNEL=jit``), 1 when the build failed (the JIT is used)."""
    import os
    import sys

    from hsrdyna.kernels.loader import AOT_MODULES, aot_path, prepare_kernels

    prepare_kernels()
    if os.environ.get("HSRDYNA_KERNEL", "auto") == "jit":
        return 0
    missing = [kind for kind in AOT_MODULES if not aot_path(kind).is_file()]
    for kind in missing:
        print(f"hsrdyna: the {kind} kernel is not built", file=sys.stderr)
    if not missing:
        print(f"hsrdyna: kernels built in {aot_path().parent}", file=sys.stderr)
    return 1 if missing else 0
