"""Convergence of the critical speed and of the rail displacement at 0.6 of it on layered soils
(the table "Convergence on layered soils" of docs/critical_speed.md).

Run from the repository root::

    PYTHONPATH=src python docs/examples/critical_speed_convergence.py [SOIL ...]

prints one JSON line per soil: ``c_min``, the critical speed with the default grid and with
every resolution twice as fine (and a finer search), the best point of a dense scan, and the
unit-load and train displacements at 0.6 of the critical speed on both grids (about 25-60 s
per soil on one core).
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time

import numpy as np

from hsrdyna.config import load_config
from hsrdyna.physics.train import train_layout
from hsrdyna.soil import moving_load as ml
from hsrdyna.soil.layers import Soil


def layer(h, cs, cp, rho, beta):
    return {
        "thickness": h,
        "shear_wave_speed": cs,
        "compression_wave_speed": cp,
        "density": rho,
        "damping_ratio": beta,
    }


SOILS = {
    "soft_over_stiff": [layer(3.0, 100, 300, 1700, 0.04), layer(None, 300, 600, 2000, 0.03)],
    "stiff_crust_over_soft": [layer(2.0, 250, 500, 1900, 0.03), layer(None, 100, 300, 1700, 0.04)],
    "three_layers": [
        layer(2.0, 120, 350, 1800, 0.04),
        layer(4.0, 180, 450, 1900, 0.03),
        layer(None, 350, 700, 2000, 0.02),
    ],
    "clay5_over_default": [layer(5.0, 80, 400, 1600, 0.04), layer(None, 250, 500, 1900, 0.03)],
    "thin_soft_top": [layer(0.5, 50, 150, 1500, 0.05), layer(None, 300, 600, 2000, 0.03)],
    "low_damping": [layer(4.0, 90, 300, 1700, 0.01), layer(None, 250, 500, 1900, 0.01)],
}


def main(names: list[str]) -> None:
    cfg = load_config()
    train = train_layout(cfg)
    d, P = train.wheel_offsets, train.static_wheel_load
    for name in names or list(SOILS):
        t0 = time.perf_counter()
        base = ml.TrackOnSoil.from_config(cfg, soil=Soil.from_config(SOILS[name]))
        fine = dataclasses.replace(base, grid=base.grid.refined(2.0))
        c = ml.lowest_wave_speed_of(base.soil)
        rng = (0.3 * c, 2.0 * c)
        v0 = ml.critical_speed(base, speed_range_m_s=rng)
        v1 = ml.critical_speed(fine, speed_range_m_s=rng, n_scan=32, rtol=1e-4)
        scan = np.geomspace(rng[0], rng[1], 60)
        best = scan[int(np.argmax([ml.unit_load_peak(base, v) for v in scan]))]
        v = 0.6 * v1
        p0, p1 = ml.unit_load_peak(base, v), ml.unit_load_peak(fine, v)
        u0 = ml.max_rail_displacement(base, [v], d, P)[0]
        u1 = ml.max_rail_displacement(fine, [v], d, P)[0]
        out = {
            "soil": name,
            "c_min": c,
            "vcr": v0,
            "vcr_fine": v1,
            "vcr_rel": v0 / v1 - 1,
            "dense_scan_best": best,
            "unit_peak": p0,
            "unit_peak_rel": p0 / p1 - 1,
            "train_peak": u0,
            "train_rel": u0 / u1 - 1,
            "seconds": time.perf_counter() - t0,
        }
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
