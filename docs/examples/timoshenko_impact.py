"""Wheel-flat impact and short-wave DAF: Euler-Bernoulli against Timoshenko rail, over speed.

Writes ``docs/figures/timoshenko_impact.png`` and prints the measured table (Markdown).
Run from the repository root: ``PYTHONPATH=src python3 docs/examples/timoshenko_impact.py``
(about two minutes on one core).

Every case runs the time-domain solver (window mode, 0.1 m fine elements, the largest the
Timoshenko rail accepts, for both beams) on continuous and on discrete track (sleepers every
0.6 m, default pads, sleepers, ballast):

* left: the peak contact force of a 50 mm wheel flat on wheel 4 (time step 2e-5 s), per
  static wheel load, against speed;
* right: the DAF (peak contact force / static load, the largest of the four wheels) of a
  0.2 mm sinusoid of 0.1, 0.2 and 0.3 m wavelength (time step 1e-5 s), against speed.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import hsrdyna
from hsrdyna.model.build import build_model
from hsrdyna.solver.newmark import integrate

OUT = Path(__file__).resolve().parents[1] / "figures" / "timoshenko_impact.png"
BEAMS = ("euler_bernoulli", "timoshenko")
SUPPORTS = ("continuous", "discrete")
FLAT_SPEEDS = (40.0, 80.0, 120.0, 160.0, 200.0, 250.0, 300.0)
WAVE_SPEEDS = (100.0, 150.0, 200.0, 250.0, 300.0)
WAVELENGTHS = (0.1, 0.2, 0.3)


def config(beam: str, support: str, **extra: object) -> hsrdyna.Config:
    over = {
        "track.rail.beam": beam,
        "track.support": support,
        "track.mesh.fine_element_size": 0.1,
        "solver.reinjection_interval": 1.2,
    }
    over.update(extra)
    return hsrdyna.load_config(overrides=over)


def flat_peak(beam: str, support: str, speed: float) -> float:
    cfg = config(
        beam,
        support,
        **{
            "irregularity.kind": "none",
            "irregularity.wheel_flats": [{"wheel": 4, "length": 0.05, "first_contact": -9.0}],
            "solver.time_step": 2e-5,
        },
    )
    m = build_model(cfg, speed)
    return float(integrate(m).max_contact_force[3] / m.vehicle.static_wheel_load)


def wave_daf(beam: str, support: str, speed: float, wavelength: float) -> float:
    cfg = config(
        beam,
        support,
        **{
            "irregularity.rough_start": 11.0,
            "irregularity.rough_length": 4.0,
            "solver.time_step": 1e-5,
        },
    )
    m = build_model(cfg, speed, wavelength, 0.2)
    return float(integrate(m).max_contact_force.max() / m.vehicle.static_wheel_load)


def main() -> None:
    flat = {
        (b, s): np.array([flat_peak(b, s, v) for v in FLAT_SPEEDS]) for b in BEAMS for s in SUPPORTS
    }
    wave = {
        (b, s, lam): np.array([wave_daf(b, s, v, lam) for v in WAVE_SPEEDS])
        for b in BEAMS
        for s in SUPPORTS
        for lam in WAVELENGTHS
    }
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    style = {"euler_bernoulli": "--", "timoshenko": "-"}
    colour = {"continuous": "C0", "discrete": "C3"}
    for (b, s), y in flat.items():
        ax[0].plot(FLAT_SPEEDS, y, style[b], color=colour[s], marker="o", label=f"{b}, {s}")
    ax[0].set(xlabel="speed [km/h]", ylabel="peak force / static load", title="50 mm wheel flat")
    ax[0].legend(fontsize=8)
    for (b, s, lam), y in wave.items():
        c = {0.1: "C0", 0.2: "C1", 0.3: "C2"}[lam]
        mk = "o" if s == "continuous" else "s"
        lab = f"{lam:g} m, {s}" if b == "timoshenko" else None
        ax[1].plot(WAVE_SPEEDS, y, style[b], color=c, marker=mk, ms=4, label=lab)
    ax[1].set(
        xlabel="speed [km/h]",
        ylabel="DAF",
        title="0.2 mm sinusoid (solid: Timoshenko, dashed: Euler-Bernoulli)",
    )
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, dpi=110)
    print("| wheel flat, speed [km/h] | " + " | ".join(f"{v:g}" for v in FLAT_SPEEDS) + " |")
    print("|---" * (len(FLAT_SPEEDS) + 1) + "|")
    for (b, s), y in flat.items():
        print(f"| {b}, {s} | " + " | ".join(f"{x:.3f}" for x in y) + " |")
    for s in SUPPORTS:
        r = flat[("timoshenko", s)] / flat[("euler_bernoulli", s)] - 1
        print(f"| T/EB - 1, {s} | " + " | ".join(f"{100 * x:+.1f} %" for x in r) + " |")
    print()
    print("| DAF, speed [km/h] | " + " | ".join(f"{v:g}" for v in WAVE_SPEEDS) + " |")
    print("|---" * (len(WAVE_SPEEDS) + 1) + "|")
    for (b, s, lam), y in wave.items():
        print(f"| {lam:g} m, {b}, {s} | " + " | ".join(f"{x:.3f}" for x in y) + " |")
    for s in SUPPORTS:
        for lam in WAVELENGTHS:
            r = wave[("timoshenko", s, lam)] / wave[("euler_bernoulli", s, lam)] - 1
            print(
                f"| T/EB - 1, {lam:g} m, {s} | " + " | ".join(f"{100 * x:+.1f} %" for x in r) + " |"
            )


if __name__ == "__main__":
    main()
