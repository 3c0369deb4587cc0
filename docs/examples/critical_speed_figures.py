"""Make the figures of docs/critical_speed.md (the track on the soil and its critical speed).

Run from the repository root::

    PYTHONPATH=src python docs/examples/critical_speed_figures.py

writes ``docs/figures/critical_speed_default.png``, ``critical_speed_soft.png`` and
``critical_speed_amplification.png`` and prints the numbers quoted in the page (about a
minute on one core).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from hsrdyna.config import load_config
from hsrdyna.soil import moving_load as ml
from hsrdyna.soil.critical_speed_figure import amplification_figure, critical_speed_figure
from hsrdyna.train import train_layout

OUT = Path(__file__).resolve().parents[1] / "figures"

#: a soft clay-like top layer (5 m, C_s = 80 m/s) over the default half-space
SOFT = [
    {
        "thickness": 5.0,
        "shear_wave_speed": 80.0,
        "compression_wave_speed": 400.0,
        "density": 1600.0,
        "damping_ratio": 0.04,
    },
    dict(ml.DEFAULT_SOIL_LAYERS[0]),
]

#: the one-way receivers' limit recommended in docs/critical_speed.md
RECOMMENDED_RATIO = 0.3


def main() -> None:
    cfg = load_config()
    train = train_layout(cfg)
    d, P = train.wheel_offsets, train.static_wheel_load
    curves = []
    for name, soil, speeds in (
        ("default", None, np.arange(50.0, 1000.0 + 1e-9, 10.0)),
        ("soft", SOFT, np.arange(20.0, 500.0 + 1e-9, 5.0)),
    ):
        t0 = time.perf_counter()
        report = ml.critical_speed_report(cfg, speeds, soil=soil)
        took = time.perf_counter() - t0
        label = (
            "default soil (half-space, $C_s$ = 250 m/s)"
            if soil is None
            else "soft soil (5 m of $C_s$ = 80 m/s over the default half-space)"
        )
        fig = critical_speed_figure(report, title=f"{label}: one car of the default vehicle")
        fig.savefig(OUT / f"critical_speed_{name}.png", dpi=130)
        c_min = report["c_min_m_s"]
        i = int(np.argmax(report["rail_displacement_max_m"]))
        print(
            json.dumps(
                {
                    "soil": name,
                    "seconds": round(took, 2),
                    "c_min_m_s": round(c_min, 2),
                    "critical_speed_kmh": round(report["critical_speed_kmh"], 1),
                    "V_cr / c_min": round(report["critical_speed_kmh"] / 3.6 / c_min, 4),
                    "train peak at kmh": report["speed_kmh"][i],
                    "train peak mm": round(1e3 * report["rail_displacement_max_m"][i], 3),
                    "low-speed mm": round(1e3 * report["rail_displacement_max_m"][0], 3),
                }
            )
        )
        # amplification against V / c_min: coupled and one-way, relative to a low speed
        track = ml.TrackOnSoil.from_config(cfg, soil=soil)
        ratio = np.concatenate([[0.02], np.arange(0.05, 1.3001, 0.05)])
        V = ratio * c_min
        coupled = ml.max_rail_displacement(track, V, d, P)
        one_way = ml.kelvin_only_max_rail_displacement(track, V, d, P)
        a_c, a_o = coupled / coupled[0], one_way / one_way[0]
        curves.append(
            {"label": name + " soil", "speed_ratio": ratio, "coupled": a_c, "one_way": a_o}
        )
        for r, x, y in zip(ratio, a_c, a_o, strict=True):
            if round(r, 2) in (0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0):
                print(
                    f"  {name}: V/c_min = {r:.2f}  A_coupled = {x:.4f}  A_one_way = {y:.4f}"
                    f"  one-way misses {100 * (1 - y / x):.1f} %"
                )
        print(
            f"  {name}: low-speed displacement coupled {1e3 * coupled[0]:.3f} mm, "
            f"one-way {1e3 * one_way[0]:.3f} mm"
        )
    fig = amplification_figure(curves, max_speed_ratio=RECOMMENDED_RATIO)
    fig.savefig(OUT / "critical_speed_amplification.png", dpi=130)


if __name__ == "__main__":
    main()
