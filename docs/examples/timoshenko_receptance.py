"""Point receptance of the discrete track: Euler-Bernoulli against Timoshenko rail.

Writes ``docs/figures/timoshenko_receptance.png`` and prints the resonances (Markdown).
Run from the repository root: ``PYTHONPATH=src python3 docs/examples/timoshenko_receptance.py``
(about half a minute).

Discrete track with the default pads, sleepers (0.6 m), ballast and subgrade, 0.1 m
elements, a 120 m fixed mesh (``hsrdyna.physics.receptance.track_receptance``: the matrices the
time integrator uses; for the Timoshenko rail with the in-element compliance at the load),
above a sleeper and at mid-span, 50 Hz to 2.5 kHz. The pinned-pinned resonance (mid-span
peak / above-sleeper dip) and the closed forms of the rail on rigid supports are marked.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import hsrdyna
from hsrdyna.physics import timoshenko as T
from hsrdyna.physics.receptance import track_receptance
from hsrdyna.physics.track import timoshenko_rail

OUT = Path(__file__).resolve().parents[1] / "figures" / "timoshenko_receptance.png"
F = np.geomspace(50.0, 2500.0, 400)


def main() -> None:
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    base = {
        "track.support": "discrete",
        "track.mesh.fine_element_size": 0.1,
        "solver.reinjection_interval": 1.2,
    }
    first = hsrdyna.load_config(overrides=base).track.sleepers.first
    positions = {"above a sleeper": first, "mid-span": first + 0.3}
    head = "| beam | position | peak above 500 Hz [Hz] | |alpha| at 100 / 500 / 1000 Hz [m/N] |"
    print(head)
    print("|---|---|---|---|")
    for beam, ls in (("euler_bernoulli", "--"), ("timoshenko", "-")):
        cfg = hsrdyna.load_config(overrides={**base, "track.rail.beam": beam})
        rec = track_receptance(cfg, F, positions)
        for (name, a), c in zip(rec.items(), ("C0", "C3"), strict=True):
            ax.loglog(F, np.abs(a), ls, color=c, label=f"{beam}, {name}")
            hi = F > 500
            fpk = F[hi][np.argmax(np.abs(a[hi]))]
            at = [np.abs(np.interp(f, F, np.abs(a))) for f in (100.0, 500.0, 1000.0)]
            print(f"| {beam} | {name} | {fpk:.0f} | " + " / ".join(f"{x:.3g}" for x in at) + " |")
    t = timoshenko_rail(cfg.track.rail)
    for f, lab in (
        (T.pinned_pinned_frequency(0.6, t), "Timoshenko pinned-pinned (closed form)"),
        (T.euler_bernoulli_pinned_pinned_frequency(0.6, t), "Euler-Bernoulli pinned-pinned"),
    ):
        ax.axvline(f, color="0.5", lw=0.8, ls=":")
        ax.text(f, ax.get_ylim()[1], lab, rotation=90, va="top", ha="right", fontsize=7)
        print(f"closed form: {lab}: {f:.1f} Hz")
    ax.set(xlabel="frequency [Hz]", ylabel="|receptance| [m/N]", title="discrete track, 0.1 m")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, dpi=110)


if __name__ == "__main__":
    main()
