"""Time and memory of a long random zone: one case per process, at 300 km/h, German low.

Usage: ``python benchmarks/long_random_zone.py LENGTH_M [SAMPLE_INTERVAL|null]``. Prints one
line: length, steps, stored samples, seconds to build the model (the profile's harmonic grid
included), seconds to integrate, seconds to write the NetCDF file, its size, and the peak
resident memory of the process (``resource.getrusage``, kB). docs/performance.md has the
numbers; run each length in its own process (the peak RSS of a process only grows).
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time
from pathlib import Path

import hsrdyna
from hsrdyna.model.build import build_model
from hsrdyna.outputs.dataset import to_dataset, write_netcdf
from hsrdyna.solver.newmark import integrate


def main(length: float, sample_interval: str = "default") -> None:
    over = {"irregularity.kind": "random", "irregularity.random.length": length}
    if sample_interval != "default":
        over["output.sample_interval"] = (
            None if sample_interval == "null" else float(sample_interval)
        )
    cfg = hsrdyna.load_config(overrides=over)
    t0 = time.perf_counter()
    model = build_model(cfg, 300.0)
    _ = model.irregularity.grid  # the harmonic grid, computed once
    t1 = time.perf_counter()
    run = integrate(model)
    t2 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        path = write_netcdf(to_dataset(model, run), Path(tmp) / "case.nc")
        size = path.stat().st_size
    t3 = time.perf_counter()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(
        f"length_m={length:g} sample_interval={sample_interval} steps={model.n_steps} "
        f"samples={run.time.size} build_s={t1 - t0:.2f} integrate_s={t2 - t1:.2f} "
        f"write_s={t3 - t2:.2f} file_MB={size / 1e6:.2f} peak_rss_MB={rss / 1024:.0f}"
    )


if __name__ == "__main__":
    main(float(sys.argv[1]), *(sys.argv[2:3] or ["default"]))
