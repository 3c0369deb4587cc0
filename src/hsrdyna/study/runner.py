"""Solving study cases: one :func:`hsrdyna.simulate` call and one NetCDF file per case."""

from __future__ import annotations

import logging
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

from hsrdyna.config.loader import Config
from hsrdyna.errors import SolverError
from hsrdyna.fileio import TMP_SUFFIX, check_output_path
from hsrdyna.study.cases import Case, parse_case_path
from hsrdyna.study.membership import CaseFileError, ForeignCaseFileError, check_case_file

__all__ = ["run_cases", "solve_case_files"]

log = logging.getLogger(__name__)


def run_cases(
    cfg: Config,
    cases: Iterable[Case],
    paths: Iterable[str | Path] | None = None,
    results: str | Path = "results",
    skip_existing: bool = False,
    keep_going: bool = False,
    rows: str | Path | None = None,
) -> list[Path]:
    """Solve cases and write one NetCDF file per case.

    The cases that share everything but their irregularity (a study batch: one speed) run
    together in the batched kernel (:func:`hsrdyna.solver.batch.integrate_batch`), with results
    bitwise those of :func:`hsrdyna.simulate` one case at a time; a group is capped so that
    its histories stay within :data:`BATCH_MEMORY_BYTES`.

    Every output path is checked before the first case is solved
    (:func:`hsrdyna.fileio.check_output_path`). Each file is written atomically
    (:func:`hsrdyna.outputs.dataset.write_case`), so an interrupted batch leaves only complete
    files;
    the temporary files a killed earlier write of these same outputs left behind are removed
    first. Each case is solved with its own config (:meth:`Case.config`: the extra-axis
    values of ``study.axes`` applied).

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
        Leave cases whose file already exists and belongs to the study alone (the CLI's
        ``--missing``); an existing file of other physics or a damaged one is refused
        (:func:`~hsrdyna.study.membership.check_case_file`) before anything runs.
    keep_going : bool
        After a case fails, solve the others of the batch before raising the first error
        (the workflow's batches: one bad case costs no neighbour).
    rows : path, optional
        Where to keep the study table's values of the files written, after the last one
        (:func:`hsrdyna.study.rows.write_rows`; the workflow's solver jobs name it as their
        last output, written even when empty); default :func:`hsrdyna.study.rows.rows_file`
        of the files written, when any.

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
    hsrdyna.study.CaseFileError
        With ``skip_existing``, for an existing file that does not belong to the study; in
        any case for an existing file of other physics (a finished study is never
        overwritten by a different one), before anything runs.
    """
    from hsrdyna.model.build import build_model

    cases = list(cases)
    out_paths = [Path(p) for p in paths] if paths is not None else [c.path(results) for c in cases]
    if len(out_paths) != len(cases):
        raise ValueError(f"{len(cases)} cases but {len(out_paths)} output paths")
    for path in out_paths:
        check_output_path(path, "case file")
    done = set()
    for case, path in zip(cases, out_paths, strict=True):
        if not path.exists():
            continue
        if skip_existing:
            check_case_file(path, cfg, case)
            done.add(path)
            continue
        # recomputing a case is fine, overwriting another study's case is not
        try:
            check_case_file(path, cfg, case)
        except ForeignCaseFileError:
            raise
        except CaseFileError:
            pass  # a damaged file: recompute it
    for path in out_paths:
        _remove_stale_temporaries_of(path)
    written: list[Path] = []
    failures: list[SolverError] = []
    todo = [
        (i, case, path)
        for i, (case, path) in enumerate(zip(cases, out_paths, strict=True), start=1)
    ]
    for i, case, path in todo:
        if path in done:
            log.info("[%d/%d] %s: %s exists, skipped", i, len(cases), case.label(), path)
    todo = [item for item in todo if item[2] not in done]
    # every case is checked by the model before anything is solved (ConfigError)
    models = [build_model(case.config(cfg), **case.kwargs) for _, case, _ in todo]
    # the study table's values of each file written (hsrdyna.study.rows), kept beside them
    records: list = []
    try:
        _solve(models, todo, len(cases), keep_going, written, failures, records)
    finally:
        from hsrdyna.study.rows import rows_file, write_rows

        if rows is not None:  # a declared output (the workflow): written, if empty
            write_rows(records, rows)
        elif records:  # named by the files written (an earlier job's rows stay)
            write_rows(records, rows_file([rec[0] for rec in records]))
    if failures:
        log.error(
            "%d of %d cases failed; the %d others are written",
            len(failures),
            len(cases),
            len(written),
        )
        raise failures[0]
    return written


def _solve(models, todo, n_cases: int, keep_going: bool, written, failures, records) -> None:
    """The batched solves of :func:`run_cases` and their files (``written``, ``failures``
    and ``records`` filled in)."""
    from hsrdyna.outputs.dataset import write_case
    from hsrdyna.solver.batch import batch_groups, integrate_batch

    for group in batch_groups(models, max_size=_max_batch(models)):
        start = time.perf_counter()
        runs = integrate_batch([models[k] for k in group], chunk_steps=CHUNK_STEPS)
        share = (time.perf_counter() - start) / len(group)
        for k, run in zip(group, runs, strict=True):
            i, case, path = todo[k]
            if isinstance(run, SolverError):
                if not keep_going:
                    raise run
                log.error("[%d/%d] %s: FAILED: %s", i, n_cases, case.label(), run)
                failures.append(run)
                continue
            # write_netcdf(to_dataset(...)), without building the Dataset (no xarray import)
            daf = write_case(models[k], run, path, records)
            daf = ", ".join(f"{float(x):.4f}" for x in daf)
            log.info("[%d/%d] %s: DAF %s, %.2f s -> %s", i, n_cases, case.label(), daf, share, path)
            written.append(path)


#: memory for the arrays of one batched kernel call that grow with its cases: the recorded
#: histories and the irregularity under the wheels of a chunk of steps
BATCH_MEMORY_BYTES = 48 * 2**20
#: steps of the irregularity chunk (hsrdyna.solver.newmark.integrate's default chunk_steps)
CHUNK_STEPS = 20000


def _max_batch(models) -> int:
    """The largest group whose growing arrays fit in :data:`BATCH_MEMORY_BYTES`: per case its
    histories (samples x wheels x 4 rows), the irregularity of a chunk (held and stacked:
    twice) and its track state."""
    from hsrdyna.solver.packing import sample_stride

    if not models:
        return 1
    per_case = 1
    for m in models:
        nw = 4 if m.train is None else m.train.wheel_offsets.size
        samples = m.n_steps // sample_stride(m) + 1
        chunk = min(CHUNK_STEPS, m.n_steps)
        size = 8 * (samples * nw * 4 + 2 * chunk * nw + 3 * 4 * m.track_layout.n_dof)
        per_case = max(per_case, size)
    return max(1, min(len(models), BATCH_MEMORY_BYTES // per_case))


def _remove_stale_temporaries_of(path: Path) -> None:
    """Remove the temporaries ``.NAME.XXXX.tmp`` a killed write of ``path`` left behind.

    Only this file's own temporaries: another job may be writing a neighbour in the same
    folder right now (:func:`hsrdyna.fileio.remove_stale_temporaries` clears a whole folder,
    for steps that run when no writer does).
    """
    if path.parent.is_dir():
        for tmp in path.parent.glob(f".{path.name}.*{TMP_SUFFIX}"):
            log.info("removing %s, left by a killed write", tmp)
            tmp.unlink(missing_ok=True)


def solve_case_files(
    cfg: Config,
    paths: Sequence[str | Path],
    keep_going: bool = False,
    rows: str | Path | None = None,
) -> list[Path]:
    """The "solve a batch" step: solve the cases named by their file paths, in this order.

    Parameters
    ----------
    cfg : Config
        The configuration (e.g. :func:`~hsrdyna.study.cases.config_from_physics`).
    paths : sequence of path
        Case files to write (:meth:`Case.path`); the case is read from each path.
    keep_going : bool
        Solve every case of the batch even after one failed (see :func:`run_cases`).
    rows : path, optional
        The rows file to write (see :func:`run_cases`).
    """
    cases = [parse_case_path(p) for p in paths]
    return run_cases(cfg, cases, paths, keep_going=keep_going, rows=rows)
