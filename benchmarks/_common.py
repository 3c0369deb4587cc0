"""Helpers shared by the benchmark scripts (run them from the repository root)."""

from __future__ import annotations

import platform
from pathlib import Path

import numpy as np

import hsrdyna

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data"

#: the paper's base case and the corners of the default study grid
BASE = (200.0, 1.0, 0.5)
CORNERS = [(v, lam, a) for v in (100.0, 400.0) for lam in (0.5, 2.0) for a in (0.25, 1.0)]
COLUMNS = ["speed_kmh", "wavelength_m", "amplitude_mm", "wheel", "daf_default", "daf_refined",
           "rel_diff", "tolerance"]  # fmt: skip


def machine() -> str:
    """One line describing this machine and software."""
    import os

    return (f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
            f"Python {platform.python_version()}, numpy {np.__version__}, "
            f"hsrdyna {hsrdyna.__version__}")  # fmt: skip


def daf_rows(case, ds_default, ds_refined, tolerance, wheels=(1, 4)):
    """Rows of a comparison table for wheels 1 and 4."""
    rows = []
    for w in wheels:
        a = float(ds_default.daf.sel(wheel=w))
        b = float(ds_refined.daf.sel(wheel=w))
        rows.append(dict(zip(COLUMNS, [*case, w, a, b, abs(a / b - 1), tolerance], strict=True)))
    return rows
