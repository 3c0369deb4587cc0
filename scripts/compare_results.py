"""Compare two study result folders case file by case file, bitwise.

``python scripts/compare_results.py BASELINE/results results`` opens every NetCDF file under
``BASELINE/cases`` and its namesake under ``NEW/cases`` and checks that both hold the same
variables, each with ``numpy.array_equal`` values (NaN equal to NaN), the same dimensions and
the same attributes, and the same global attributes (except those that name the software's
version or build, ``IGNORED_ATTRS``). Prints one line per difference and a summary; the exit
status is 1 when anything differs or a file is missing.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import xarray as xr

#: global attributes that may legitimately differ between two builds of the same results
IGNORED_ATTRS = frozenset({"date_created", "date_modified"})


def _same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype.kind in "fc":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def compare_files(old: Path, new: Path) -> list[str]:
    """The differences between two case files (empty if they are bitwise the same)."""
    out: list[str] = []
    with xr.open_dataset(old, decode_cf=False) as a, xr.open_dataset(new, decode_cf=False) as b:
        if set(a.variables) != set(b.variables):
            out.append(f"variables differ: {sorted(set(a.variables) ^ set(b.variables))}")
        for name in sorted(set(a.variables) & set(b.variables)):
            va, vb = a[name], b[name]
            if va.dims != vb.dims or not _same(va.values, vb.values):
                out.append(f"variable {name}: values differ")
            if set(va.attrs) != set(vb.attrs) or any(
                not _same(va.attrs[k], vb.attrs[k]) for k in va.attrs
            ):
                out.append(f"variable {name}: attributes differ")
        keys = (set(a.attrs) | set(b.attrs)) - IGNORED_ATTRS
        for key in sorted(keys):
            if key not in a.attrs or key not in b.attrs or not _same(a.attrs[key], b.attrs[key]):
                out.append(f"global attribute {key} differs")
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("baseline", type=Path, help="the baseline results folder")
    p.add_argument("new", type=Path, help="the results folder to check")
    args = p.parse_args(argv)
    old_files = sorted(args.baseline.glob("cases/**/*.nc"))
    new_files = sorted(args.new.glob("cases/**/*.nc"))
    rel_old = {f.relative_to(args.baseline) for f in old_files}
    rel_new = {f.relative_to(args.new) for f in new_files}
    bad = 0
    for rel in sorted(rel_old ^ rel_new):
        print(f"{rel}: only in {'baseline' if rel in rel_old else 'new'}")
        bad += 1
    for rel in sorted(rel_old & rel_new):
        diffs = compare_files(args.baseline / rel, args.new / rel)
        for d in diffs:
            print(f"{rel}: {d}")
        bad += bool(diffs)
    n = len(rel_old & rel_new)
    print(f"{n} case files compared, {bad} differ or missing")
    return 1 if bad or not n else 0


if __name__ == "__main__":
    sys.exit(main())
