"""Time of ``hsrdyna critical-speed`` and of the soil's Green's-function table, one core.

Every measurement runs in a fresh subprocess pinned to one core (``sched_setaffinity``) with
one BLAS/OpenMP thread. Printed as JSON lines:

* ``critical-speed``: the wall and CPU time of the whole command ``hsrdyna critical-speed --json``
  for the default configuration (interpreter start, imports, configuration, 46 speeds
  50:500:10 km/h, ``c_min`` and the critical-speed search), and the CPU time of the
  ``critical_speed_report`` call alone, best and median of ``--repeat`` runs;
* ``soil-table``: ``surface_green`` on ``f = 1..250 Hz`` (step 1) x ``r = 0.5..200 m``
  (step 0.5; ``r = 0`` is singular and refused), 100 000 values, the default half-space and a
  layered soil (1 m of ``C_s`` 100 over 3 m of ``C_s`` 200 over ``C_s`` 400), no cache.

    python benchmarks/bench_soil.py              # both, 3 repeats
    python benchmarks/bench_soil.py --repeat 5 --only critical-speed

Results go to stdout; the latest figures are copied by hand into docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

LAYERED = [
    {
        "thickness": 1.0,
        "shear_wave_speed": 100.0,
        "compression_wave_speed": 250.0,
        "density": 1800.0,
        "damping_ratio": 0.02,
    },
    {
        "thickness": 3.0,
        "shear_wave_speed": 200.0,
        "compression_wave_speed": 400.0,
        "density": 1900.0,
        "damping_ratio": 0.02,
    },
    {
        "thickness": None,
        "shear_wave_speed": 400.0,
        "compression_wave_speed": 800.0,
        "density": 2000.0,
        "damping_ratio": 0.01,
    },
]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
        env[name] = "1"
    return env


def _pin() -> None:
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})


def _report_cpu() -> None:
    """In a pinned subprocess: CPU and wall time of critical_speed_report(default config)."""
    _pin()
    from hsrdyna.config import load_config
    from hsrdyna.soil.moving_load import critical_speed_report

    cfg = load_config()
    c0, w0 = time.process_time(), time.perf_counter()
    r = critical_speed_report(cfg)
    print(
        json.dumps(
            {
                "cpu_s": time.process_time() - c0,
                "wall_s": time.perf_counter() - w0,
                "critical_speed_kmh": r["critical_speed_kmh"],
                "speeds": len(r["speed_kmh"]),
            }
        )
    )


def _table(which: str) -> None:
    """In a pinned subprocess: time of surface_green on the study grid."""
    _pin()
    import numpy as np

    from hsrdyna.config import load_config
    from hsrdyna.soil import Soil, surface_green

    soil = Soil.from_config(load_config().soil if which == "default" else LAYERED)
    r = np.arange(0.5, 200.0 + 1e-9, 0.5)
    f = np.arange(1.0, 250.0 + 1e-9, 1.0)
    surface_green(soil, r[:2], f[:2])  # the numba kernel loaded from its cache
    c0, w0 = time.process_time(), time.perf_counter()
    h = surface_green(soil, r, f)
    print(
        json.dumps(
            {
                "cpu_s": time.process_time() - c0,
                "wall_s": time.perf_counter() - w0,
                "values": int(h.size),
            }
        )
    )


def _run(args: list[str]) -> tuple[float, str]:
    """Wall time [s] and stdout of ``args`` pinned to one core (its CPU time in
    ``_LAST_CPU``)."""
    import resource

    cpu = min(os.sched_getaffinity(0))
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(
        ["taskset", "-c", str(cpu), *args],
        env=_env(),
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    _LAST_CPU[0] = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall, out


_LAST_CPU = [0.0]


def _summary(name: str, values: list[float]) -> dict[str, float]:
    return {f"{name}_best": min(values), f"{name}_median": statistics.median(values)}


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--only", choices=["critical-speed", "soil-table"])
    p.add_argument("--_child", help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a._child == "report":
        return _report_cpu()
    if a._child:
        return _table(a._child)
    me = [sys.executable, __file__]
    if a.only in (None, "critical-speed"):
        command, command_cpu, cpu, inner = [], [], [], []
        for _ in range(a.repeat):
            wall, out = _run([sys.executable, "-m", "hsrdyna.cli", "critical-speed", "--json"])
            command.append(wall)
            command_cpu.append(_LAST_CPU[0])
            vcr = json.loads(out)["critical_speed_kmh"]
            _, out = _run([*me, "--_child", "report"])
            d = json.loads(out)
            cpu.append(d["cpu_s"])
            inner.append(d["wall_s"])
        print(
            json.dumps(
                {
                    "bench": "critical-speed",
                    "config": "default",
                    "critical_speed_kmh": round(vcr, 2),
                    **_summary("command_wall_s", command),
                    **_summary("command_cpu_s", command_cpu),
                    **_summary("report_cpu_s", cpu),
                    **_summary("report_wall_s", inner),
                    "load_1min": os.getloadavg()[0],
                }
            ),
            flush=True,
        )
    if a.only in (None, "soil-table"):
        for which in ("default", "layered"):
            cpu, wall = [], []
            for _ in range(a.repeat):
                _, out = _run([*me, "--_child", which])
                d = json.loads(out)
                cpu.append(d["cpu_s"])
                wall.append(d["wall_s"])
            print(
                json.dumps(
                    {
                        "bench": "soil-table",
                        "soil": which,
                        "values": d["values"],
                        **_summary("cpu_s", cpu),
                        **_summary("wall_s", wall),
                        "load_1min": os.getloadavg()[0],
                    }
                ),
                flush=True,
            )


if __name__ == "__main__":
    main()
