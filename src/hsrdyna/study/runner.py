"""Solving study cases: one :func:`hsrdyna.simulate` call and one NetCDF file per case."""

from __future__ import annotations

import logging
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from ..config import Config
from ..fileio import check_output_path
from .cases import Case, parse_case_path

__all__ = ["run_cases", "solve_case_files"]

log = logging.getLogger(__name__)


def run_cases(
    cfg: Config,
    cases: Iterable[Case],
    paths: Iterable[str | Path] | None = None,
    results: str | Path = "results",
    skip_existing: bool = False,
) -> list[Path]:
    """Solve cases one after the other and write one NetCDF file per case.

    Every output path is checked before the first case is solved
    (:func:`hsrdyna.fileio.check_output_path`). Each file is written atomically
    (:func:`hsrdyna.results.write_netcdf`), so an interrupted batch leaves only complete files.

    Parameters
    ----------
    cfg : Config
        The configuration (only :data:`~hsrdyna.study.cases.PHYSICS_SECTIONS` matter).
    cases : iterable of Case
        What to solve, in this order.
    paths : iterable of path, optional
        Output file of each case; default ``case.path(results)``.
    results : path
        Results directory for the default paths.
    skip_existing : bool
        Leave cases whose file already exists alone (the CLI's ``--missing``).

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    hsrdyna.ConfigError
        For a case the model refuses or an output path that cannot be written.
    hsrdyna.errors.SolverError
        When a run fails (the files of the cases solved before stay).
    """
    from ..results import write_netcdf
    from ..simulation import simulate

    cases = list(cases)
    out_paths = [Path(p) for p in paths] if paths is not None else [c.path(results) for c in cases]
    if len(out_paths) != len(cases):
        raise ValueError(f"{len(cases)} cases but {len(out_paths)} output paths")
    for path in out_paths:
        check_output_path(path, "case file")
    written = []
    for i, (case, path) in enumerate(zip(cases, out_paths, strict=True), start=1):
        if skip_existing and path.exists():
            log.info("[%d/%d] %s: %s exists, skipped", i, len(cases), case.label(), path)
            continue
        start = time.perf_counter()
        ds = simulate(cfg, **case.kwargs)
        write_netcdf(ds, path)
        daf = ", ".join(f"{float(x):.4f}" for x in np.asarray(ds["daf"].values))
        log.info(
            "[%d/%d] %s: DAF %s, %.2f s -> %s",
            i,
            len(cases),
            case.label(),
            daf,
            time.perf_counter() - start,
            path,
        )
        written.append(path)
    return written


def solve_case_files(cfg: Config, paths: Sequence[str | Path]) -> list[Path]:
    """The "solve a batch" step: solve the cases named by their file paths, in this order.

    Parameters
    ----------
    cfg : Config
        The configuration (e.g. :func:`~hsrdyna.study.cases.config_from_physics`).
    paths : sequence of path
        Case files to write (:data:`~hsrdyna.study.cases.CASE_PATTERN`); the case is read
        from each path.
    """
    cases = [parse_case_path(p) for p in paths]
    return run_cases(cfg, cases, paths)
