"""Speed and memory of the base case on discrete track against continuous track.

Runs in one process pinned to one core (``sched_setaffinity``): the integrator alone
(``hsrdyna.solver.newmark.integrate`` on a built model and its static equilibrium), warm, in
interleaved rounds continuous / discrete so that the machine's drift hits both alike; then
the case's own allocations (``tracemalloc`` around a warm ``simulate``) for rough zones of 25,
100 and 400 m, to show that memory does not grow with the run length beyond the recorded
histories.

    python3 benchmarks/bench_discrete.py            # speed, 7 rounds
    python3 benchmarks/bench_discrete.py --memory   # also memory vs run length

Results go to stdout; the figures are copied by hand into docs/performance.md.
"""

from __future__ import annotations

import argparse
import os
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
from _common import interleaved_integrate_times

ROOT = Path(__file__).resolve().parents[1]
CASE = (200.0, 1.0, 0.5)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--memory", action="store_true")
    args = ap.parse_args()
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    from hsrdyna.config.loader import load_config
    from hsrdyna.model.build import build_model
    from hsrdyna.simulation import simulate

    cfgs = {
        "continuous": load_config(None),
        "discrete": load_config(ROOT / "config" / "examples" / "discrete_track.yaml"),
    }
    models = {k: build_model(c, *CASE) for k, c in cfgs.items()}
    times = interleaved_integrate_times(models, args.rounds)
    print(f"base case {CASE}, integrate alone, warm, one core, {args.rounds} interleaved rounds")
    for k, m in models.items():
        n, bw = m.track.K.shape[1], m.track.K.shape[0] - 1
        t = np.array(times[k])
        print(
            f"  {k:10s} track DOFs {n:4d} (rail {m.mesh.n_dof}), half-bandwidth {bw}, "
            f"steps {m.n_steps}: min {t.min():.3f} s, median {np.median(t):.3f} s, "
            f"{t.min() / m.n_steps * 1e6:.2f} us/step"
        )
    r_min = min(times["discrete"]) / min(times["continuous"])
    r_med = np.median(times["discrete"]) / np.median(times["continuous"])
    print(f"  discrete / continuous: {r_min:.2f} (min), {r_med:.2f} (median); target <= 2")
    if not args.memory:
        return
    print("memory of one case vs run length (tracemalloc peak of a warm simulate):")
    for k, cfg in cfgs.items():
        for length in (25.0, 100.0, 400.0):
            c = cfg.replace({"irregularity.rough_length": length})
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                simulate(
                    c, speed_kmh=CASE[0], wavelength_m=CASE[1], amplitude_mm=CASE[2], progress=False
                )
                tracemalloc.start()
                ds = simulate(
                    c, speed_kmh=CASE[0], wavelength_m=CASE[1], amplitude_mm=CASE[2], progress=False
                )
                _, peak = tracemalloc.get_traced_memory()
                tracemalloc.stop()
            hist = sum(v.nbytes for v in ds.data_vars.values() if "time" in v.dims)
            print(
                f"  {k:10s} rough zone {length:5.0f} m: {int(ds.attrs['n_steps']):7d} steps, "
                f"peak {peak / 2**20:6.1f} MB, of which histories {hist / 2**20:6.1f} MB, "
                f"rest {(peak - hist) / 2**20:5.1f} MB"
            )


if __name__ == "__main__":
    main()
