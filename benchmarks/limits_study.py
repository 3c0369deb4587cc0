"""Convergence studies behind the resolution limits of docs/limits.md (reliability issue, item 6).

Three small studies, each comparing the DAF of every wheel with a refined reference run:

* ``dt``: time steps per shortest period ``T = min(lambda / V, T_H)`` (excitation period at
  the wheel and period of a wheel on the linearised Hertz spring);
* ``h``: fine elements per irregularity wavelength, ``lambda / h``;
* ``margin``: clearance between the outer wheels and the ends of the mesh (window and fixed
  mode), and the fine-zone margin;
* ``coarse``: the coarse element size towards the window ends, with a long and a short fine
  zone.

Every run uses ``solver.allow_unresolved: true`` so that unresolved settings run.

    python benchmarks/limits_study.py [dt|h|margin ...]

writes ``docs/data/limits_<study>.csv``.
"""

from __future__ import annotations

import sys
import time

import numpy as np
import pandas as pd
from _common import DATA, machine

import hsrdyna
from hsrdyna.model.limits import hertz_period, rail_wavelength

#: a short rough zone keeps the study at a few minutes on a busy machine
BASE = {"irregularity.rough_length": 10.0, "solver.allow_unresolved": True}


def run(cfg, case) -> tuple[np.ndarray, float]:
    t0 = time.perf_counter()
    ds = hsrdyna.simulate(
        cfg, speed_kmh=case[0], wavelength_m=case[1], amplitude_mm=case[2], progress=False
    )
    return ds.daf.values, time.perf_counter() - t0


def study_dt(cfg) -> list[dict]:
    rows = []
    t_h = hertz_period(cfg)
    for case in [(400.0, 0.5, 0.5), (200.0, 1.0, 0.5), (100.0, 2.0, 0.5), (300.0, 0.25, 0.25)]:
        period = min(case[1] / (case[0] / 3.6), t_h)
        ref, _ = run(cfg.replace({"solver.time_step": period / 320}), case)
        for n in (3, 5, 10, 20, 25, 30, 40, 80, 160):
            dt = period / n
            daf, wall = run(cfg.replace({"solver.time_step": dt}), case)
            rows.append(
                {
                    "speed_kmh": case[0],
                    "wavelength_m": case[1],
                    "amplitude_mm": case[2],
                    "time_step": dt,
                    "steps_per_excitation_period": case[1] / (case[0] / 3.6) / dt,
                    "steps_per_hertz_period": t_h / dt,
                    "steps_per_shortest_period": n,
                    "max_daf_rel_diff": float(np.abs(daf / ref - 1).max()),
                    "wall_s": wall,
                }
            )
            print(rows[-1], flush=True)
    return rows


def study_h(cfg) -> list[dict]:
    rows = []
    t_h = hertz_period(cfg)
    for case in [(100.0, 0.25, 0.25), (300.0, 0.5, 0.5), (200.0, 1.0, 0.5), (400.0, 2.0, 1.0)]:
        period = min(case[1] / (case[0] / 3.6), t_h)
        c = cfg.replace({"solver.time_step": period / 80})
        ref, _ = run(c.replace({"track.mesh.fine_element_size": case[1] / 8}), case)
        for per in (0.25, 0.5, 1.0, 2.0, 4.0):
            h = case[1] / per
            if h > 4.0:  # the 60 m window has no room for longer elements
                continue
            daf, wall = run(
                c.replace(
                    {
                        "track.mesh.fine_element_size": h,
                        "track.mesh.coarse_element_size": max(h, 1.0),
                        "solver.reinjection_interval": max(h, 1.0),
                    }
                ),
                case,
            )
            rows.append(
                {
                    "speed_kmh": case[0],
                    "wavelength_m": case[1],
                    "amplitude_mm": case[2],
                    "time_step": period / 80,
                    "fine_element_size": h,
                    "elements_per_wavelength": per,
                    "elements_per_rail_wavelength": rail_wavelength(cfg, case[0], case[1]) / h,
                    "max_daf_rel_diff": float(np.abs(daf / ref - 1).max()),
                    "wall_s": wall,
                }
            )
            print(rows[-1], flush=True)
    return rows


def study_margin(cfg) -> list[dict]:
    rows = []
    half_vehicle = cfg.vehicle.bogie_half_distance + cfg.vehicle.wheelbase_half
    ri = cfg.solver.reinjection_interval
    for case in [(400.0, 0.5, 1.0), (400.0, 2.0, 1.0), (100.0, 0.5, 1.0), (200.0, 1.0, 0.5)]:
        refs = {
            mode: run(cfg.replace({"solver.mode": mode}), case)[0] for mode in ("window", "fixed")
        }
        for c in (0.25, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0):
            for mode in ("window", "fixed"):
                ov = {"solver.mode": mode, "track.mesh.end_margin": c}
                if mode == "window":
                    ov["track.mesh.window_length"] = 2 * (half_vehicle + ri + c)
                daf, wall = run(cfg.replace(ov), case)
                rows.append(
                    {
                        "speed_kmh": case[0],
                        "wavelength_m": case[1],
                        "amplitude_mm": case[2],
                        "parameter": f"end clearance ({mode})",
                        "value_m": c,
                        "max_daf_rel_diff": float(np.abs(daf / refs[mode] - 1).max()),
                        "wall_s": wall,
                    }
                )
                print(rows[-1], flush=True)
        for f in (0.0, 0.5, 1.0, 2.0, 4.0, 8.0):
            daf, wall = run(cfg.replace({"track.mesh.fine_zone_margin": f}), case)
            rows.append(
                {
                    "speed_kmh": case[0],
                    "wavelength_m": case[1],
                    "amplitude_mm": case[2],
                    "parameter": "fine_zone_margin (window)",
                    "value_m": f,
                    "max_daf_rel_diff": float(np.abs(daf / refs["window"] - 1).max()),
                    "wall_s": wall,
                }
            )
            print(rows[-1], flush=True)
    return rows


def study_coarse(cfg) -> list[dict]:
    rows = []
    for case in [(400.0, 0.5, 1.0), (400.0, 2.0, 1.0), (100.0, 0.5, 1.0), (200.0, 1.0, 0.5)]:
        ref, _ = run(cfg, case)
        for margin in (16.0, 8.0, 4.0, 2.0, 1.0, 0.0):
            for hc in (1.0, 2.0, 4.0, 8.0):
                ov = {"track.mesh.fine_zone_margin": margin, "track.mesh.coarse_element_size": hc}
                daf, wall = run(cfg.replace(ov), case)
                rows.append(
                    {
                        "speed_kmh": case[0],
                        "wavelength_m": case[1],
                        "amplitude_mm": case[2],
                        "fine_zone_margin": margin,
                        "coarse_element_size": hc,
                        "max_daf_rel_diff": float(np.abs(daf / ref - 1).max()),
                        "wall_s": wall,
                    }
                )
                print(rows[-1], flush=True)
    return rows


def main(argv: list[str]) -> None:
    cfg = hsrdyna.load_config(overrides=BASE)
    print(machine())
    studies = {"dt": study_dt, "h": study_h, "margin": study_margin, "coarse": study_coarse}
    for name in argv or list(studies):
        rows = studies[name](cfg)
        DATA.mkdir(parents=True, exist_ok=True)
        pd.DataFrame(rows).to_csv(DATA / f"limits_{name}.csv", index=False)
        print(f"wrote {DATA / f'limits_{name}.csv'}")


if __name__ == "__main__":
    main(sys.argv[1:])
