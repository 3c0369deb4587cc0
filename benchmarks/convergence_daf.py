"""DAF convergence in time step and element size (solver-core issue, item 6).

For the base case and the grid corners, compares the DAF of wheels 1 and 4 at the default
settings with a refined run (dt/4 and fine elements/2), and records the whole refinement
ladder so that the choice of the default is visible. Writes
``docs/data/convergence_daf.csv`` (default vs refined, tolerance 1 %) and
``docs/data/convergence_ladder.csv``.

    python benchmarks/convergence_daf.py
"""

from __future__ import annotations

import time

import pandas as pd
from _common import BASE, CORNERS, DATA, daf_rows, machine

import hsrdyna

TOLERANCE = 0.01


def main() -> None:
    cfg = hsrdyna.load_config()
    dt0, h0 = cfg.solver.time_step, cfg.track.mesh.fine_element_size
    ladder = [(2 * dt0, h0), (dt0, 2 * h0), (dt0, h0), (dt0 / 2, h0), (dt0 / 4, h0 / 2)]
    rows, lad = [], []
    print(machine())
    print(f"default dt = {dt0:g} s, fine element = {h0:g} m; refined = dt/4, h/2")
    for case in [BASE, *CORNERS]:
        results = {}
        for dt, h in ladder:
            c = cfg.replace({"solver.time_step": dt, "track.mesh.fine_element_size": h,
                             "track.mesh.coarse_element_size": max(1.0, h)})  # fmt: skip
            t = time.perf_counter()
            ds = hsrdyna.simulate(c, speed_kmh=case[0], wavelength_m=case[1],
                                  amplitude_mm=case[2], progress=False)  # fmt: skip
            results[(dt, h)] = ds
            lad.append({"speed_kmh": case[0], "wavelength_m": case[1], "amplitude_mm": case[2],
                        "time_step": dt, "fine_element_size": h,
                        "daf_1": float(ds.daf.sel(wheel=1)), "daf_4": float(ds.daf.sel(wheel=4)),
                        "contact_loss_fraction_1": float(ds.contact_loss_fraction.sel(wheel=1)),
                        "wall_s": time.perf_counter() - t})  # fmt: skip
        r = daf_rows(case, results[(dt0, h0)], results[(dt0 / 4, h0 / 2)], TOLERANCE)
        rows += r
        worst = max(x["rel_diff"] for x in r)
        print(f"V={case[0]:5.0f} km/h lambda={case[1]:3.1f} m a={case[2]:4.2f} mm  "
              f"DAF1 {r[0]['daf_default']:.4f}/{r[0]['daf_refined']:.4f}  "
              f"DAF4 {r[1]['daf_default']:.4f}/{r[1]['daf_refined']:.4f}  "
              f"max rel diff {100 * worst:.2f} %  {'PASS' if worst < TOLERANCE else 'FAIL'}",
              flush=True)  # fmt: skip
    DATA.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(DATA / "convergence_daf.csv", index=False)
    pd.DataFrame(lad).to_csv(DATA / "convergence_ladder.csv", index=False)
    print(f"wrote {DATA / 'convergence_daf.csv'} and convergence_ladder.csv")


if __name__ == "__main__":
    main()
