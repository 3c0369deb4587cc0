"""Helpers shared by the benchmark scripts (run them from the repository root)."""

from __future__ import annotations

import os
import platform
from pathlib import Path

import numpy as np

import hsrdyna

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data"


def machine() -> str:
    """One line describing this machine and software."""
    return (
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, numpy {np.__version__}, "
        f"hsrdyna {hsrdyna.__version__}"
    )
