"""The figure of a study over the top layer's shear wave speed (docs/critical_speed.md).

Run from the repository root::

    PYTHONPATH=src python docs/examples/critical_speed_study_figure.py

computes the critical speed of each soil of the study (3 m of a soft layer over the default
half-space, the top layer's shear wave speed an axis; what the workflow's rule
``critical_speeds`` does) and writes ``docs/figures/critical_speed_vs_top_layer.png``.
"""

from __future__ import annotations

import json
from pathlib import Path

import hsrdyna
from hsrdyna.plot.critical_speed import critical_speed_axis_figure
from hsrdyna.study.critical import critical_speed_lines, critical_speed_rows

OUT = Path(__file__).resolve().parents[1] / "figures"
KEY = "soil.layers[0].shear_wave_speed"
LAYERS = [
    {
        "thickness": 3.0,
        "shear_wave_speed": 100.0,
        "compression_wave_speed": 500.0,
        "density": 1700.0,
        "damping_ratio": 0.04,
    },
    {
        "thickness": None,
        "shear_wave_speed": 250.0,
        "compression_wave_speed": 500.0,
        "density": 1900.0,
        "damping_ratio": 0.03,
    },
]


def main() -> None:
    cfg = hsrdyna.load_config(
        overrides={
            "soil.layers": LAYERS,
            "study.speeds_kmh": [200, 250, 300, 350],
            "study.axes": {KEY: [60, 80, 100, 130, 160, 200]},
        }
    )
    rows = critical_speed_rows(cfg)
    print("\n".join(critical_speed_lines(rows)))
    print(json.dumps(rows))
    fig = critical_speed_axis_figure(rows, KEY)
    fig.savefig(OUT / "critical_speed_vs_top_layer.png", dpi=130)


if __name__ == "__main__":
    main()
