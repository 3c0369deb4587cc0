"""Wall time and peak memory of single cases, window vs fixed mode (moving-window issue).

Every measurement runs in a fresh subprocess pinned to one core (``sched_setaffinity``) with
one BLAS thread, so that the peak resident memory is that of one case and other work on the
machine does not share the core. Printed per case and mode: the first call (includes loading
the compiled kernels from numba's cache), the best of three warm calls of ``hsrdyna.simulate``,
the process peak RSS, and the DAF of every wheel, window and fixed side by side.

    python benchmarks/bench_case.py            # base case + three grid corners
    python benchmarks/bench_case.py --long     # also a 500 m rough zone (memory vs length)
    python benchmarks/bench_case.py --grid     # solver work of the whole default grid

Results go to stdout; the latest figures are copied by hand into docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

CASES = [(200.0, 1.0, 0.5), (100.0, 0.5, 1.0), (400.0, 0.5, 1.0), (400.0, 2.0, 0.25)]


def _one(speed: float, lam: float, amp: float, mode: str, overrides: str) -> None:
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    t0 = time.perf_counter()
    import resource

    import hsrdyna

    t_import = time.perf_counter() - t0
    cfg = hsrdyna.load_config(overrides={"solver.mode": mode, **json.loads(overrides)})
    kw = {"speed_kmh": speed, "wavelength_m": lam, "amplitude_mm": amp, "progress": False}
    t = time.perf_counter()
    ds = hsrdyna.simulate(cfg, **kw)
    first = time.perf_counter() - t
    best = float("inf")
    for _ in range(3):
        t = time.perf_counter()
        ds = hsrdyna.simulate(cfg, **kw)
        best = min(best, time.perf_counter() - t)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        json.dumps(
            {
                "import_s": t_import,
                "first_s": first,
                "best_s": best,
                "rss_mb": rss,
                "daf": ds.daf.values.tolist(),
                "steps": int(ds.attrs["n_steps"]),
                "dofs": int(ds.attrs["rail_dofs"]),
            }
        )
    )


def _measure(case, mode, overrides="{}"):
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    out = subprocess.run(
        [sys.executable, __file__, "--one", *map(str, case), mode, overrides],
        check=True,
        capture_output=True,
        text=True,
        env=env,
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def _grid() -> None:
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    import hsrdyna

    cfg = hsrdyna.load_config()
    st = cfg.study
    cases = [
        (v, lam, a) for v in st.speeds_kmh for lam in st.wavelengths_m for a in st.amplitudes_mm
    ]
    hsrdyna.simulate(cfg, speed_kmh=200, wavelength_m=1, amplitude_mm=0.5, progress=False)
    t = time.perf_counter()
    for v, lam, a in cases:
        hsrdyna.simulate(cfg, speed_kmh=v, wavelength_m=lam, amplitude_mm=a, progress=False)
    total = time.perf_counter() - t
    print(
        f"default grid: {len(cases)} cases in {total:.1f} s on one core "
        f"({total / len(cases):.3f} s per case; target 120 s -> ratio {total / 120:.2f})"
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--one", nargs=5, metavar=("V", "L", "A", "MODE", "OVERRIDES"), help=argparse.SUPPRESS
    )
    p.add_argument("--long", action="store_true", help="also a 500 m rough zone")
    p.add_argument("--grid", action="store_true", help="time the whole default grid")
    args = p.parse_args()
    if args.one:
        v, lam, a, mode, ov = args.one
        _one(float(v), float(lam), float(a), mode, ov)
        return
    if args.grid:
        _grid()
        return
    from _common import machine

    import hsrdyna

    print(machine())
    cfg = hsrdyna.load_config()
    print(
        f"defaults: dt = {cfg.solver.time_step:g} s, fine element "
        f"{cfg.track.mesh.fine_element_size:g} m, window {cfg.track.mesh.window_length:g} m"
    )
    print(
        f"{'case':>22} {'mode':>6} {'dofs':>5} {'steps':>6} {'first [s]':>9} "
        f"{'warm [s]':>8} {'peak MB':>7}  DAF wheels 1-4"
    )
    for case in CASES:
        res = {mode: _measure(case, mode) for mode in ("window", "fixed")}
        for mode, r in res.items():
            print(
                f"{case[0]:>6.0f} km/h {case[1]:>3.1f} m {case[2]:>4.2f} mm {mode:>6} "
                f"{r['dofs']:>5} {r['steps']:>6} {r['first_s']:>9.3f} {r['best_s']:>8.3f} "
                f"{r['rss_mb']:>7.0f}  " + " ".join(f"{d:.4f}" for d in r["daf"])
            )
        w, f = res["window"], res["fixed"]
        diff = max(abs(a / b - 1) for a, b in zip(w["daf"], f["daf"], strict=True))
        print(
            f"{'':>22} window/fixed wall ratio {w['best_s'] / f['best_s']:.2f}, "
            f"max DAF diff {diff * 100:.3f} %"
        )
        if case == CASES[0]:
            print(
                f"{'':>22} base case target 0.5 s: ratio {w['best_s'] / 0.5:.2f}; "
                f"memory target 200 MB: ratio {w['rss_mb'] / 200:.2f}; "
                f"import {w['import_s']:.2f} s"
            )
    if args.long:
        sampled = '{"output.sample_interval": 1e-3}'
        every = '{"output.sample_interval": null}'
        for label, ov in (("every step", every), ("1 ms samples", sampled)):
            r = _measure(
                (200.0, 1.0, 0.5),
                "window",
                json.dumps({"irregularity.rough_length": 500.0, **json.loads(ov)}),
            )
            print(
                f"500 m rough zone, window, {label}: {r['steps']} steps, "
                f"warm {r['best_s']:.2f} s, peak {r['rss_mb']:.0f} MB"
            )


if __name__ == "__main__":
    main()
