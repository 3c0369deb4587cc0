"""Side by side: the default grid's solver work one case at a time and batched, in one process.

    taskset -c 1 python benchmarks/bench_batch.py            # the whole default grid
    taskset -c 1 python benchmarks/bench_batch.py --speeds 100 250 400

For every speed of the study grid (or the ones given) the 16 cases of that speed (4
wavelengths x 4 amplitudes, the default config) are solved twice: one at a time with
``hsrdyna.solver.newmark.integrate`` (the reference kernel) and together with
``hsrdyna.solver.batch.integrate_batch`` (the batched kernel). Both get the same models and the same
static equilibria, so the times are the time-stepping work alone. The script then checks
that every output of every case is bitwise equal between the two, and prints both times and
the throughput ratio. Pin it to one core (``taskset -c 1``) so that the ratio is per core.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _common import machine

from hsrdyna import load_config
from hsrdyna.kernels.loader import load_batch_kernels, load_kernels
from hsrdyna.model.build import build_model
from hsrdyna.solver.batch import integrate_batch
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate

FIELDS = (
    "contact_force",
    "wheel_displacement",
    "rail_displacement_at_wheel",
    "irregularity_at_wheel",
    "max_contact_force",
    "min_contact_force",
    "loss_fraction",
    "observation",
)


def differences(a, b) -> int:
    """Number of outputs of two RunResults that are not bitwise equal."""
    bad = sum(not np.array_equal(getattr(a, k), getattr(b, k)) for k in FIELDS)
    bad += sum(
        not np.array_equal(getattr(a.final, k), getattr(b.final, k))
        for k in ("u", "v", "a", "q", "qd", "qdd", "f")
    )
    bad += a.newton_iterations != b.newton_iterations
    return bad


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=float, nargs="*", help="speeds [km/h]; default: the grid")
    args = ap.parse_args()
    cfg = load_config(None)
    st = cfg.study
    speeds = args.speeds or list(st.speeds_kmh)
    print(machine())
    print(f"kernels: one at a time {load_kernels().kind}, batched {load_batch_kernels().kind}")
    t_one = t_batch = 0.0
    n_cases = n_steps = bad = 0
    for v in speeds:
        models = [build_model(cfg, v, wl, am) for wl in st.wavelengths_m for am in st.amplitudes_mm]
        statics = [static_equilibrium(m) for m in models]
        t0 = time.perf_counter()
        one = [integrate(m, static=s) for m, s in zip(models, statics, strict=True)]
        t1 = time.perf_counter()
        batch = integrate_batch(models, statics)
        t2 = time.perf_counter()
        t_one += t1 - t0
        t_batch += t2 - t1
        n_cases += len(models)
        n_steps += sum(m.n_steps for m in models)
        bad += sum(differences(a, b) for a, b in zip(one, batch, strict=True))
        print(
            f"  {v:5.0f} km/h: {len(models)} cases, one at a time {t1 - t0:6.3f} s, "
            f"batched {t2 - t1:6.3f} s, ratio {(t1 - t0) / (t2 - t1):4.2f}"
        )
    print(f"{n_cases} cases, {n_steps} case-steps")
    print(f"one at a time: {t_one:7.2f} s ({t_one / n_steps * 1e6:.2f} us per case-step)")
    print(f"batched:       {t_batch:7.2f} s ({t_batch / n_steps * 1e6:.2f} us per case-step)")
    print(f"throughput ratio (one at a time / batched): {t_one / t_batch:.2f}")
    print(f"outputs not bitwise equal: {bad}")


if __name__ == "__main__":
    main()
