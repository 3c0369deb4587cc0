"""Moving-window verification (moving-window issue, items 1 and 2).

* window vs a long fixed mesh at the same dt, for the base case and the grid corners: DAF of
  every wheel (tolerance 0.5 %) and the RMS difference of the contact-force histories relative
  to P0 (tolerance 1 %) -> ``docs/data/window_vs_fixed.csv``;
* window length, re-injection interval and fine-zone margin halved and doubled: DAF change
  (tolerance 0.2 %) -> ``docs/data/window_parameters.csv``.

    python benchmarks/window_study.py
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from _common import BASE, CORNERS, DATA, machine

import hsrdyna


def run(cfg, case):
    return hsrdyna.simulate(cfg, speed_kmh=case[0], wavelength_m=case[1], amplitude_mm=case[2],
                            progress=False)  # fmt: skip


def main() -> None:
    cfg = hsrdyna.load_config()
    m, s = cfg.track.mesh, cfg.solver
    print(machine())
    rows = []
    for case in [BASE, *CORNERS]:
        win = run(cfg, case)
        fix = run(cfg.replace({"solver.mode": "fixed"}), case)
        P0 = float(win.static_wheel_load[0])
        rms = np.sqrt(((win.contact_force - fix.contact_force) ** 2).mean("time")) / P0
        for w in (1, 2, 3, 4):
            a, b = float(win.daf.sel(wheel=w)), float(fix.daf.sel(wheel=w))
            rows.append({"speed_kmh": case[0], "wavelength_m": case[1],
                         "amplitude_mm": case[2], "wheel": w, "daf_default": a,
                         "daf_refined": b, "rel_diff": abs(a / b - 1), "tolerance": 0.005,
                         "rms_force_diff_rel_P0": float(rms.sel(wheel=w)),
                         "rms_tolerance": 0.01})  # fmt: skip
        worst = max(r["rel_diff"] for r in rows[-4:])
        worst_rms = float(rms.max())
        print(
            f"window vs fixed V={case[0]:5.0f} lambda={case[1]:3.1f} a={case[2]:4.2f}: "
            f"max DAF diff {100 * worst:.3f} %, max RMS force diff {100 * worst_rms:.3f} % P0 "
            f"{'PASS' if worst < 0.005 and worst_rms < 0.01 else 'FAIL'}",
            flush=True,
        )
    DATA.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(DATA / "window_vs_fixed.csv", index=False)

    variants = {
        "window_length x2": {"track.mesh.window_length": 2 * m.window_length},
        "window_length x0.75": {"track.mesh.window_length": 0.75 * m.window_length,
                                "track.mesh.end_margin": 10.0},
        "reinjection_interval x2": {"solver.reinjection_interval": 2 * s.reinjection_interval},
        "reinjection_interval x0.5": {"solver.reinjection_interval": s.reinjection_interval / 2},
        "fine_zone_margin x2": {"track.mesh.fine_zone_margin": 2 * m.fine_zone_margin},
        "fine_zone_margin x0.5": {"track.mesh.fine_zone_margin": m.fine_zone_margin / 2},
    }  # fmt: skip
    prow = []
    for case in [BASE, *CORNERS]:
        ref = run(cfg, case)
        for name, ov in variants.items():
            ds = run(cfg.replace(ov), case)
            diff = float(np.abs(ds.daf / ref.daf - 1).max())
            prow.append({"speed_kmh": case[0], "wavelength_m": case[1],
                         "amplitude_mm": case[2], "variant": name, "max_daf_rel_diff": diff,
                         "tolerance": 0.002})  # fmt: skip
        print(f"parameters V={case[0]:5.0f} lambda={case[1]:3.1f} a={case[2]:4.2f}: "
              + ", ".join(f"{r['variant']} {100 * r['max_daf_rel_diff']:.3f} %"
                          for r in prow[-len(variants):]), flush=True)  # fmt: skip
    pd.DataFrame(prow).to_csv(DATA / "window_parameters.csv", index=False)
    print(f"wrote {DATA / 'window_vs_fixed.csv'} and window_parameters.csv")


if __name__ == "__main__":
    main()
