"""Cost of a train: time per step per wheel and peak memory for 1, 2, 4 and 8 cars.

Run from the repository root on one core, e.g.::

    PYTHONPATH=src taskset -c 1 python3 benchmarks/bench_train.py            # per-wheel cost
    PYTHONPATH=src taskset -c 1 python3 benchmarks/bench_train.py --long     # 8 cars, 1 km

Each train count runs in a fresh subprocess (its peak resident memory is its own); the
integration alone is timed (warm kernel: one short run first), the best of ``--repeat`` runs.
Writes docs/data/bench_train.json.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time

from _common import DATA, machine

CASE = (300.0, 2.0, 0.5)  # speed [km/h], wavelength [m], amplitude [mm]


def one(cars: int, repeat: int, length: float, run_out: float, corrector: str) -> dict:
    """Time one train in this process."""
    import hsrdyna
    from hsrdyna.model.build import build_model
    from hsrdyna.solver.newmark import integrate

    over = {
        "train.cars": cars,
        "irregularity.rough_length": length,
        "scenario.run_out": run_out,
        "output.max_memory_mb": 1e5,
    }
    cfg = hsrdyna.load_config(overrides=over)
    warm = build_model(hsrdyna.load_config(overrides={"train.cars": cars}), *CASE)
    integrate(warm, corrector=corrector)
    m = build_model(cfg, *CASE)
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        integrate(m, corrector=corrector)
        best = min(best, time.perf_counter() - t0)
    nw = 4 * cars
    return {
        "cars": cars,
        "wheels": nw,
        "corrector": corrector,
        "rail_dofs": m.mesh.n_dof,
        "steps": m.n_steps,
        "seconds": best,
        "us_per_step": best / m.n_steps * 1e6,
        "us_per_step_per_wheel": best / m.n_steps / nw * 1e6,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def interleaved(cars: list[int], rounds: int) -> list[dict]:
    """Time every train count in one process, alternating, ``rounds`` times; the minimum per
    count (the least disturbed figure on a shared machine)."""
    import hsrdyna
    from hsrdyna.model.build import build_model
    from hsrdyna.solver.newmark import integrate

    models = {c: build_model(hsrdyna.load_config(overrides={"train.cars": c}), *CASE) for c in cars}
    for m in models.values():
        integrate(m)
    best = dict.fromkeys(cars, float("inf"))
    for _ in range(rounds):
        for c, m in models.items():
            t0 = time.perf_counter()
            integrate(m)
            best[c] = min(best[c], time.perf_counter() - t0)
    return [
        {
            "cars": c,
            "wheels": 4 * c,
            "rail_dofs": models[c].mesh.n_dof,
            "steps": models[c].n_steps,
            "seconds": best[c],
            "us_per_step": best[c] / models[c].n_steps * 1e6,
            "us_per_step_per_wheel": best[c] / models[c].n_steps / (4 * c) * 1e6,
        }
        for c in cars
    ]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cars", type=int, nargs="*", default=[1, 2, 4, 8])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--long", action="store_true", help="8 cars over 300 m and 1 km (memory)")
    p.add_argument("--corrector", default="auto", choices=["auto", "columns", "solve"])
    p.add_argument("--child", type=int, default=0, help=argparse.SUPPRESS)
    p.add_argument("--length", type=float, default=25.0, help=argparse.SUPPRESS)
    p.add_argument("--run-out", type=float, default=5.0, help=argparse.SUPPRESS)
    p.add_argument(
        "--interleaved",
        type=int,
        default=0,
        metavar="ROUNDS",
        help="time all counts alternately in one process, ROUNDS rounds",
    )
    a = p.parse_args()
    if a.interleaved:
        rows = interleaved(a.cars, a.interleaved)
        for r in rows:
            print(
                f"{r['cars']} cars: {r['us_per_step']:.2f} us/step, "
                f"{r['us_per_step_per_wheel']:.3f} us/step/wheel",
                flush=True,
            )
        doc = {
            "machine": machine(),
            "case": CASE,
            "interleaved_rounds": a.interleaved,
            "runs": rows,
        }
        (DATA / "bench_train_interleaved.json").write_text(json.dumps(doc, indent=1) + "\n")
        return
    if a.child:
        print(json.dumps(one(a.child, a.repeat, a.length, a.run_out, a.corrector)))
        return
    runs = [(c, a.repeat, 25.0, 5.0) for c in a.cars]
    if a.long:
        runs = [(8, 1, 300.0, 5.0), (8, 1, 1000.0, 5.0)]
    rows = []
    for cars, repeat, length, run_out in runs:
        cmd = [
            sys.executable,
            __file__,
            "--child",
            str(cars),
            "--repeat",
            str(repeat),
            "--length",
            str(length),
            "--run-out",
            str(run_out),
            "--corrector",
            a.corrector,
        ]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        row = json.loads(out.strip().splitlines()[-1])
        rows.append(row)
        print(
            f"{row['cars']} cars ({row['corrector']}): {row['rail_dofs']} rail DOFs, "
            f"{row['steps']} steps, {row['seconds']:.2f} s, {row['us_per_step']:.2f} us/step, "
            f"{row['us_per_step_per_wheel']:.3f} us/step/wheel, "
            f"peak RSS {row['peak_rss_mb']:.0f} MB",
            flush=True,
        )
    name = "bench_train_long.json" if a.long else f"bench_train_{a.corrector}.json"
    DATA.mkdir(parents=True, exist_ok=True)
    (DATA / name).write_text(
        json.dumps({"machine": machine(), "case": CASE, "runs": rows}, indent=1)
    )


if __name__ == "__main__":
    main()
