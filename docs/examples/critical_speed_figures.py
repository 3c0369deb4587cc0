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
from hsrdyna.physics.train import train_layout
from hsrdyna.soil import moving_load as ml
from hsrdyna.soil.critical_speed_figure import amplification_figure, critical_speed_figure

OUT = Path(__file__).resolve().parents[1] / "figures"


def layer(thickness, cs, cp, rho, beta):
    return {
        "thickness": thickness,
        "shear_wave_speed": cs,
        "compression_wave_speed": cp,
        "density": rho,
        "damping_ratio": beta,
    }


HALF_SPACE = dict(ml.DEFAULT_SOIL_LAYERS[0])
CLAY = (80.0, 400.0, 1600.0, 0.04)
#: soils of the amplification figure: (file tag, label, layers)
SOILS = [
    ("default", "default soil (half-space, $C_s$ = 250 m/s)", None),
    ("soft", "5 m of clay ($C_s$ = 80 m/s) over the default", [layer(5.0, *CLAY), HALF_SPACE]),
    ("clay", "clay half-space ($C_s$ = 80 m/s)", [layer(None, *CLAY)]),
]
SPEEDS_KMH = {
    "default": np.arange(50.0, 1000.0 + 1e-9, 10.0),
    "soft": np.arange(20.0, 500.0 + 1e-9, 5.0),
}
#: the one-way receivers' limit recommended in docs/critical_speed.md, and the former default
RECOMMENDED_RATIO = 0.4
FORMER_RATIO = 0.5


def main() -> None:
    cfg = load_config()
    train = train_layout(cfg)
    d, P = train.wheel_offsets, train.static_wheel_load
    curves = []
    for tag, label, soil in SOILS:
        track = ml.TrackOnSoil.from_config(cfg, soil=soil)
        c_min = ml.lowest_wave_speed_of(track.soil)
        if tag in SPEEDS_KMH:
            t0 = time.perf_counter()
            report = ml.critical_speed_report(cfg, SPEEDS_KMH[tag], soil=soil)
            took = time.perf_counter() - t0
            fig = critical_speed_figure(report, title=f"{label}: one car of the default vehicle")
            fig.savefig(OUT / f"critical_speed_{tag}.png", dpi=130)
            i = int(np.argmax(report["rail_displacement_max_m"]))
            summary = {
                "soil": tag,
                "speeds": len(report["speed_kmh"]),
                "seconds": round(took, 2),
                "c_min_m_s": round(c_min, 2),
                "critical_speed_kmh": round(report["critical_speed_kmh"], 1),
                "V_cr / c_min": round(report["critical_speed_kmh"] / 3.6 / c_min, 4),
                "train peak at kmh": report["speed_kmh"][i],
                "train peak mm": round(1e3 * report["rail_displacement_max_m"][i], 3),
                "lowest-speed mm": round(1e3 * report["rail_displacement_max_m"][0], 3),
            }
            print(json.dumps(summary))
        # amplification against V / c_min: coupled and one-way, relative to V = 0.02 c_min
        ratio = np.concatenate([[0.02], np.arange(0.05, 1.3001, 0.05)])
        V = ratio * c_min
        coupled = ml.max_rail_displacement(track, V, d, P)
        one_way = ml.kelvin_only_max_rail_displacement(track, V, d, P)
        a_c, a_o = coupled / coupled[0], one_way / one_way[0]
        curves.append({"label": label, "speed_ratio": ratio, "coupled": a_c, "one_way": a_o})
        print(
            f"  {tag}: c_min {c_min:.2f} m/s; displacement at 0.02 c_min: coupled "
            f"{1e3 * coupled[0]:.3f} mm, one-way {1e3 * one_way[0]:.3f} mm"
        )
        for r, x, y in zip(ratio, a_c, a_o, strict=True):
            if round(r, 2) in (0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2):
                print(
                    f"  {tag}: V/c_min = {r:.2f}  A_coupled = {x:.4f}  A_one_way = {y:.4f}"
                    f"  one-way misses {100 * (1 - y / x):.1f} %"
                )
    fig = amplification_figure(
        curves,
        speed_ratio_marks=[
            (RECOMMENDED_RATIO, f"recommended limit {RECOMMENDED_RATIO}"),
            (FORMER_RATIO, f"former default {FORMER_RATIO}"),
        ],
    )
    fig.savefig(OUT / "critical_speed_amplification.png", dpi=130)


if __name__ == "__main__":
    main()
