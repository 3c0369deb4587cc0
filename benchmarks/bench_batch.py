"""Side by side: the default grid's solver work one case at a time, batched case by case, and
batched as SIMD lanes, in one process.

    taskset -c 1 OPENBLAS_NUM_THREADS=1 python benchmarks/bench_batch.py      # the default grid
    taskset -c 1 python benchmarks/bench_batch.py --speeds 100 250 400 --rounds 3

For every speed of the study grid (or the ones given) the 16 cases of that speed (4
wavelengths x 4 amplitudes, the default config) are solved three ways: one at a time with
``hsrdyna.solver.newmark.integrate`` (the reference kernel), together with
``hsrdyna.solver.batch.integrate_batch(..., lanes=False)`` (the batched kernel's case-by-case
path) and with ``integrate_batch`` (the lane kernel, ``hsrdyna.kernels.lanes``). All get the
same models and the same static equilibria, so the times are the time-stepping work alone.
With ``--rounds R`` each speed runs the three R times, interleaved, and the median of each
counts. The script checks that every output of every case is bitwise equal between the three,
and prints the times and the throughput ratios. Pin it to one core (``taskset -c 1``) so that
the ratios are per core.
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
    ap.add_argument("--rounds", type=int, default=1, help="interleaved rounds per speed")
    args = ap.parse_args()
    cfg = load_config(None)
    st = cfg.study
    speeds = args.speeds or list(st.speeds_kmh)
    print(machine())
    print(f"kernels: one at a time {load_kernels().kind}, batched {load_batch_kernels().kind}")
    print(time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), f"rounds {args.rounds}")
    runs = {
        "one": lambda ms, ss: [integrate(m, static=s) for m, s in zip(ms, ss, strict=True)],
        "cases": lambda ms, ss: integrate_batch(ms, ss, lanes=False),
        "lanes": lambda ms, ss: integrate_batch(ms, ss),
    }
    total = dict.fromkeys(runs, 0.0)
    n_cases = n_steps = bad = 0
    for v in speeds:
        models = [build_model(cfg, v, wl, am) for wl in st.wavelengths_m for am in st.amplitudes_mm]
        statics = [static_equilibrium(m) for m in models]
        times: dict[str, list[float]] = {k: [] for k in runs}
        results = {}
        for _ in range(args.rounds):
            for name, run in runs.items():
                t0 = time.perf_counter()
                results[name] = run(models, statics)
                times[name].append(time.perf_counter() - t0)
        med = {k: float(np.median(t)) for k, t in times.items()}
        for k in runs:
            total[k] += med[k]
        n_cases += len(models)
        n_steps += sum(m.n_steps for m in models)
        for name in ("cases", "lanes"):
            bad += sum(
                differences(a, b) for a, b in zip(results["one"], results[name], strict=True)
            )
        print(
            f"  {v:5.0f} km/h: {len(models)} cases, one at a time {med['one']:6.3f} s, "
            f"case by case {med['cases']:6.3f} s, lanes {med['lanes']:6.3f} s, "
            f"ratios {med['one'] / med['cases']:4.2f} {med['one'] / med['lanes']:4.2f}"
        )
    print(f"{n_cases} cases, {n_steps} case-steps")
    for name, label in (
        ("one", "one at a time"),
        ("cases", "case by case "),
        ("lanes", "lanes        "),
    ):
        t = total[name]
        print(f"{label}: {t:7.2f} s ({t / n_steps * 1e6:.2f} us per case-step)")
    for name, label in (("cases", "batched case by case"), ("lanes", "lanes")):
        print(f"throughput ratio, one at a time / {label}: {total['one'] / total[name]:.2f}")
    print(f"outputs not bitwise equal to one at a time: {bad}")


if __name__ == "__main__":
    main()
