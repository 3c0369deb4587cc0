"""Mesh convergence of the impact force and the DAF on the Timoshenko rail (the element rule).

Prints a Markdown table. Run from the repository root:
``PYTHONPATH=src python3 docs/examples/timoshenko_convergence.py`` (about a minute).

The solver refuses a Timoshenko mesh coarser than 0.1 m; this study lifts that limit
(``hsrdyna.config.consistency.TIMOSHENKO_MAX_ELEMENT``) to show why it is there. Cases
(time step 1e-5 s, window mode, 1.2 m coarse elements and shifts so that every size fits,
the in-element contact compliance on):

* a 50 mm wheel flat on wheel 4 at 100 km/h, continuous track;
* the same flat at 160 km/h on discrete track (sleepers every 0.6 m);
* a 0.2 mm sinusoid of 0.2 m wavelength at 200 km/h, continuous track (DAF, largest wheel).

Each against the finest mesh (0.025 m).
"""

from __future__ import annotations

import hsrdyna
import hsrdyna.config.consistency as consistency
from hsrdyna.model.build import build_model
from hsrdyna.solver.newmark import integrate

SIZES = (0.3, 0.2, 0.15, 0.1, 0.05, 0.025)


def case(kind: str, h: float) -> float:
    over = {
        "track.rail.beam": "timoshenko",
        "track.mesh.fine_element_size": h,
        "solver.time_step": 1e-5,
        "solver.reinjection_interval": 1.2,
        "track.mesh.coarse_element_size": 1.2,
        "solver.allow_unresolved": True,  # 0.3 m is below 5 elements per rail wavelength
    }
    flat = {
        "irregularity.kind": "none",
        "irregularity.wheel_flats": [{"wheel": 4, "length": 0.05, "first_contact": -9.0}],
    }
    if kind == "flat, continuous, 100 km/h":
        m = build_model(hsrdyna.load_config(overrides={**over, **flat}), 100.0)
        return float(integrate(m).max_contact_force[3] / m.vehicle.static_wheel_load)
    if kind == "flat, discrete, 160 km/h":
        over["track.support"] = "discrete"
        m = build_model(hsrdyna.load_config(overrides={**over, **flat}), 160.0)
        return float(integrate(m).max_contact_force[3] / m.vehicle.static_wheel_load)
    over.update({"irregularity.rough_start": 11.0, "irregularity.rough_length": 4.0})
    m = build_model(hsrdyna.load_config(overrides=over), 200.0, 0.2, 0.2)
    return float(integrate(m).max_contact_force.max() / m.vehicle.static_wheel_load)


def main() -> None:
    consistency.TIMOSHENKO_MAX_ELEMENT = 1.0  # lift the refusal for the study
    kinds = ("flat, continuous, 100 km/h", "flat, discrete, 160 km/h", "0.2 m wave, 200 km/h")
    res = {k: [case(k, h) for h in SIZES] for k in kinds}
    print("| h [m] | " + " | ".join(kinds) + " |")
    print("|---" * (len(kinds) + 1) + "|")
    for i, h in enumerate(SIZES):
        cells = []
        for k in kinds:
            v, ref = res[k][i], res[k][-1]
            cells.append(f"{v:.4f} ({100 * (v / ref - 1):+.2f} %)")
        print(f"| {h:g} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
