"""Extra cost of receivers: sources, receivers, samples, seconds and memory.

    PYTHONPATH=src python3 benchmarks/bench_receivers.py [--config FILE] [--speed-kmh V]

Runs the case without receivers and with them (same config otherwise), the soil table without
the disk cache, and the propagation; prints one line per figure (docs/performance.md).
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

from hsrdyna.config.loader import config_from_dict, load_config
from hsrdyna.model.build import build_model
from hsrdyna.outputs.receivers import receiver_dataset, receiver_table, split_sources
from hsrdyna.soil.layers import Soil
from hsrdyna.solver.newmark import integrate


def _rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--config", default="config/examples/ground_vibration.yaml")
    p.add_argument("--speed-kmh", type=float, default=300.0)
    args = p.parse_args()
    cfg = load_config(args.config)
    plain = config_from_dict({**cfg.to_dict(), "ground": {"receivers": []}})
    integrate(build_model(plain, args.speed_kmh))  # warm the kernel
    t = time.perf_counter()
    r0 = integrate(build_model(plain, args.speed_kmh))
    t_plain = time.perf_counter() - t
    t = time.perf_counter()
    model = build_model(cfg, args.speed_kmh)
    r1 = integrate(model)
    t_src = time.perf_counter() - t
    n_pts = len(cfg.output.observation_points)
    run, force = split_sources(r1, n_pts, len(model.source_x))
    assert np.array_equal(run.contact_force, r0.contact_force)
    sx = np.asarray(model.source_x)
    rx = np.array([r.x for r in cfg.ground.receivers])
    ry = np.array([r.y for r in cfg.ground.receivers])
    dmax = float(np.hypot(rx[:, None] - sx[None, :], ry[:, None]).max())
    soil = Soil.from_config(cfg.soil)
    from hsrdyna.soil.table import green_table

    tab = receiver_table(soil, dmax)
    t = time.perf_counter()
    green_table(soil, tab.distance_m, tab.frequency_hz, use_cache=False)
    t_table = time.perf_counter() - t
    t = time.perf_counter()
    ds = receiver_dataset(model, run.time, force)
    t_prop = time.perf_counter() - t
    print(f"sources                      {sx.size}")
    print(f"receivers                    {rx.size}")
    print(f"stored samples               {run.time.size}")
    print(f"extended record samples      {ds.sizes['receiver_time']}")
    print(f"solve without receivers [s]  {t_plain:.2f}")
    print(f"solve with the sources [s]   {t_src:.2f}  (+{t_src - t_plain:.2f})")
    print(f"soil table {tab.green.shape} uncached [s] {t_table:.2f}")
    print(f"propagation + measures [s]   {t_prop:.2f}")
    print(f"source forces [MB]           {force.nbytes / 2**20:.1f}")
    print(f"peak RSS of this process [MB] {_rss_mb():.0f}")


if __name__ == "__main__":
    main()
