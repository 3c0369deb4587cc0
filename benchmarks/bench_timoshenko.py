"""Per-step cost of the Timoshenko rail against the Euler-Bernoulli rail on the same mesh.

Runs in one process pinned to one core (``sched_setaffinity``): the integrator alone
(``hsrdyna.solver.newmark.integrate`` on a built model and its static equilibrium), warm, in
interleaved rounds Euler-Bernoulli / Timoshenko so that the machine's drift hits both alike,
for the base case (200 km/h, 1 m, 0.5 mm) on continuous and on discrete track, both beams on
the mesh the Timoshenko rail needs (0.1 m fine elements).

    python3 benchmarks/bench_timoshenko.py            # 7 rounds
    python3 benchmarks/bench_timoshenko.py --rounds 3

Results go to stdout; the figures are copied by hand into docs/performance.md. Target
(issue 22): Timoshenko / Euler-Bernoulli <= 1.15 per step.
"""

from __future__ import annotations

import argparse
import os

import numpy as np
from _common import interleaved_integrate_times

CASE = (200.0, 1.0, 0.5)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    from hsrdyna.config.loader import load_config
    from hsrdyna.model.build import build_model

    for support in ("continuous", "discrete"):
        models = {}
        for beam in ("euler_bernoulli", "timoshenko"):
            over = {
                "track.rail.beam": beam,
                "track.support": support,
                "track.mesh.fine_element_size": 0.1,
                "solver.reinjection_interval": 1.2,
            }
            models[beam] = build_model(load_config(overrides=over), *CASE)
        times = interleaved_integrate_times(models, args.rounds)
        print(
            f"{support} track, base case {CASE}, 0.1 m mesh, integrate alone, warm, one core, "
            f"{args.rounds} interleaved rounds"
        )
        for k, m in models.items():
            t = np.array(times[k])
            print(
                f"  {k:16s} track DOFs {m.track.K.shape[1]:5d}, steps {m.n_steps}: "
                f"min {t.min():.3f} s, median {np.median(t):.3f} s, "
                f"{t.min() / m.n_steps * 1e6:.2f} us/step"
            )
        r_min = min(times["timoshenko"]) / min(times["euler_bernoulli"])
        r_med = np.median(times["timoshenko"]) / np.median(times["euler_bernoulli"])
        print(f"  Timoshenko / Euler-Bernoulli: {r_min:.3f} (min), {r_med:.3f} (median); <= 1.15")
        # round by round (the two runs of a round are next to each other): the spread
        r = np.array(times["timoshenko"]) / np.array(times["euler_bernoulli"])
        q1, q2, q3 = np.percentile(r, [25, 50, 75])
        print(
            f"  per round: median {q2:.3f}, quartiles {q1:.3f}-{q3:.3f}, "
            f"range {r.min():.3f}-{r.max():.3f}"
        )


if __name__ == "__main__":
    main()
