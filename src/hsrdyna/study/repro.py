"""Reproducibility: recompute a sample of cases and compare them bitwise with the study's."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.config.params import StudyParams
from hsrdyna.fileio import atomic_write
from hsrdyna.study.cases import Case, open_case, study_grid
from hsrdyna.study.runner import solve_case_files

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "ReproError",
    "repro_cases",
    "compare_datasets",
    "repro_check",
    "repro_solve",
    "write_repro_report",
]


class ReproError(RuntimeError):
    """A recomputed case differs from the study's file (names the case and the variable)."""


def repro_cases(study: Config | StudyParams, n: int | None = None) -> list[Case]:
    """The deterministic sample of cases the reproducibility check recomputes.

    ``n`` cases (default ``study.repro_sample``) spread evenly over the sorted grid, first and
    last case included; all cases if ``n`` is at least the grid size. ``study`` is the Config
    (needed for a study with ``study.axes``) or its ``study`` section.
    """
    grid = study_grid(study)
    if n is None:
        params = study.study if isinstance(study, Config) else study
        n = int(params.repro_sample)
    if n >= len(grid):
        return grid
    idx = np.unique(np.round(np.linspace(0, len(grid) - 1, max(n, 1))).astype(int))
    return [grid[i] for i in idx]


def _bits(values: np.ndarray) -> bytes:
    return np.ascontiguousarray(values).tobytes()


def compare_datasets(reference: xr.Dataset, other: xr.Dataset) -> list[str]:
    """Bitwise comparison of every data variable and coordinate of two case datasets.

    Global attributes are ignored (run metadata lives there); dtypes, dimensions, shapes and
    every bit of the values must agree (NaN equals NaN bitwise).

    Returns
    -------
    list of str
        One message per differing variable; empty when identical.
    """
    diffs = []
    names = sorted(set(reference.variables) | set(other.variables))
    for name in names:
        if name not in reference.variables or name not in other.variables:
            where = "recomputed" if name not in other.variables else "study"
            diffs.append(f"{name}: missing from the {where} file")
            continue
        a, b = reference.variables[name], other.variables[name]
        if a.dims != b.dims or a.shape != b.shape or a.dtype != b.dtype:
            diffs.append(
                f"{name}: layout differs: {a.dims} {a.shape} {a.dtype} vs "
                f"{b.dims} {b.shape} {b.dtype}"
            )
            continue
        va, vb = np.asarray(a.values), np.asarray(b.values)
        if _bits(va) != _bits(vb):
            if va.dtype.kind in "fc":
                neq = ~((va == vb) | (np.isnan(va) & np.isnan(vb)))
                worst = np.nanmax(np.abs(va - vb)) if neq.any() else 0.0
                diffs.append(
                    f"{name}: {int(neq.sum())} of {va.size} values differ "
                    f"(max |difference| {worst:.3e})"
                )
            else:
                diffs.append(f"{name}: {int((va != vb).sum())} of {va.size} values differ")
    return diffs


def _timestamp_variables(ds: xr.Dataset) -> list[str]:
    return [n for n, v in ds.variables.items() if np.asarray(v.values).dtype.kind in "Mm"]


def repro_check(pairs: Iterable[tuple[str | Path, str | Path]]) -> list[str]:
    """Compare recomputed case files with the study's, bitwise.

    Parameters
    ----------
    pairs : iterable of (path, path)
        ``(study file, recomputed file)`` per case.

    Returns
    -------
    list of str
        Report lines (one per case).

    Raises
    ------
    ReproError
        Naming every case and variable that differs (after checking all pairs), or a
        variable holding wall-clock timestamps.
    """
    report, failures = [], []
    for study_path, repro_path in pairs:
        ref, new = open_case(study_path), open_case(repro_path)
        diffs = compare_datasets(ref, new)
        stamps = _timestamp_variables(ref)
        if stamps:
            diffs.append(f"holds timestamps in data variable(s) {', '.join(stamps)}")
        if diffs:
            failures += [f"{study_path}: {d}" for d in diffs]
            report.append(f"DIFFERENT {study_path} vs {repro_path}: " + "; ".join(diffs))
        else:
            report.append(
                f"identical {study_path} vs {repro_path} ({len(ref.variables)} variables)"
            )
    if failures:
        raise ReproError(
            "reproducibility check failed:\n  " + "\n  ".join(failures) + "\n" + "\n".join(report)
        )
    return report


def repro_solve(cfg: Config, paths: Sequence[str | Path]) -> list[Path]:
    """The "repro solve" step: recompute the sample cases named by their file paths.

    They are solved in reverse order: a case must not depend on what the same process solved
    before it.
    """
    return solve_case_files(cfg, list(paths)[::-1])


def write_repro_report(
    pairs: Iterable[tuple[str | Path, str | Path]], output: str | Path
) -> list[str]:
    """The "repro check" step: compare the pairs bitwise (:func:`repro_check`) and, when all
    are identical, write the report to ``output`` (atomically).

    Raises
    ------
    ReproError
        Naming every case and variable that differs; no report is written then.
    """
    lines = repro_check(pairs)
    text = "reproducibility check: all variables bitwise identical\n" + "\n".join(lines) + "\n"
    atomic_write(output, lambda tmp: tmp.write_text(text, encoding="utf-8"))
    return lines
