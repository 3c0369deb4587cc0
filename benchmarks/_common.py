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


def interleaved_integrate_times(models: dict, rounds: int) -> dict[str, list[float]]:
    """Wall times [s] of ``integrate`` for each model, warm (one untimed run each first) and
    interleaved over ``rounds``, so that a drift of the machine hits every model alike."""
    import time

    from hsrdyna.solver.equilibrium import static_equilibrium
    from hsrdyna.solver.newmark import integrate

    statics = {k: static_equilibrium(m) for k, m in models.items()}
    for k, m in models.items():
        integrate(m, statics[k])  # warm: kernels loaded, assembly cached
    times: dict[str, list[float]] = {k: [] for k in models}
    for _ in range(rounds):
        for k, m in models.items():
            t = time.perf_counter()
            integrate(m, statics[k])
            times[k].append(time.perf_counter() - t)
    return times
