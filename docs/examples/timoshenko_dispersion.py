"""Dispersion of the UIC60 rail on a Winkler foundation: closed forms and the IIE mesh.

Writes ``docs/figures/timoshenko_dispersion.png`` and prints the measured tables (Markdown).
Run from the repository root: ``PYTHONPATH=src python3 docs/examples/timoshenko_dispersion.py``
(a few seconds).

Left: frequency against wavenumber: Timoshenko (both branches) and Euler-Bernoulli closed
forms, and the Bloch waves of meshes of IIE elements (0.3 and 0.25 m; consistent mass).
Right: the mesh's frequency error against elements per Timoshenko bending wavelength, for
several element sizes, consistent and averaged mass. Tables: the error at given elements per
wavelength, and the largest element that keeps every flexural wave up to f_max within 0.5 %
and 1 % (the limit rule).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.optimize import brentq

from hsrdyna.physics.timoshenko import (
    MASS_KINDS,
    TimoshenkoRail,
    bending_wavenumber,
    bloch_frequencies,
    dispersion_frequencies,
)

RAIL = TimoshenkoRail(2.1e11, 3.055e-5, 60.34)
KF = 6.0e7
OUT = Path(__file__).resolve().parents[1] / "figures" / "timoshenko_dispersion.png"


def max_error(h: float, f_max: float, mass: str) -> float:
    """Largest |relative frequency error| of the mesh's flexural Bloch waves up to f_max."""
    k_max = float(bending_wavenumber(f_max, RAIL, KF))
    mu = np.linspace(1e-3, min(k_max * h, np.pi), 200)
    wb = bloch_frequencies(mu, h, RAIL, KF, mass)[:, 0]
    we = dispersion_frequencies(mu / h, RAIL, KF)[0]
    return float(np.abs(wb / we - 1).max())


def largest_element(f_max: float, tol: float, mass: str) -> float:
    """Largest h [m] (<= 1 m) whose flexural waves up to f_max are all within tol."""
    g = lambda h: max_error(h, f_max, mass) - tol  # noqa: E731
    hs = np.geomspace(0.005, 1.0, 60)
    ok = [g(h) <= 0 for h in hs]
    if all(ok):
        return 1.0
    i = ok.index(False)
    return brentq(g, hs[i - 1], hs[i], xtol=1e-5) if i > 0 else float("nan")


def main() -> None:
    k = np.linspace(0.0, 16.0, 400)
    w1, w2 = dispersion_frequencies(k, RAIL, KF)
    eb = TimoshenkoRail(2.1e11, 3.055e-5, 60.34, area=7.687e15)
    web = dispersion_frequencies(k, eb, KF)[0]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    a1.plot(k, w1 / 2 / np.pi, "k", label="Timoshenko, flexural")
    a1.plot(k, w2 / 2 / np.pi, "k:", label="Timoshenko, shear branch")
    a1.plot(k, web / 2 / np.pi, "C3--", label="Euler-Bernoulli")
    for h, st in ((0.3, "C0"), (0.25, "C2")):
        mu = np.linspace(1e-3, np.pi, 200)
        wb = bloch_frequencies(mu, h, RAIL, KF)
        a1.plot(mu / h, wb[:, 0] / 2 / np.pi, st, lw=1, label=f"IIE mesh h = {h} m (Bloch)")
        a1.plot(mu / h, wb[:, 1] / 2 / np.pi, st, lw=0.6)
    a1.set_ylim(0, 8000)
    a1.set_xlim(0, 16)
    a1.set_xlabel("wavenumber k [rad/m]")
    a1.set_ylabel("frequency [Hz]")
    a1.set_title("UIC60 on k_f = 6e7 N/m²")
    a1.legend(fontsize=7)

    print("\n| elements per wavelength | mass | h = 0.5 m: f [Hz], err | h = 0.3 m | h = 0.1 m |")
    print("|---|---|---|---|---|")
    for mass in MASS_KINDS:
        for nper in (4, 6, 8, 10, 12, 16, 20):
            cells = []
            for h in (0.5, 0.3, 0.1):
                mu = 2 * np.pi / nper
                wb = bloch_frequencies([mu], h, RAIL, KF, mass)[0, 0]
                we = float(dispersion_frequencies(mu / h, RAIL, KF)[0])
                cells.append(f"{we / 2 / np.pi:.0f}, {(wb / we - 1) * 100:+.3f} %")
            print(f"| {nper} | {mass} | " + " | ".join(cells) + " |")

    for mass, ls in (("consistent", "-"), ("averaged", "--")):
        for h, c in ((0.5, "C0"), (0.3, "C1"), (0.1, "C2"), (0.05, "C4")):
            mu = np.linspace(2 * np.pi / 40, np.pi / 2, 100)
            wb = bloch_frequencies(mu, h, RAIL, KF, mass)[:, 0]
            we = dispersion_frequencies(mu / h, RAIL, KF)[0]
            a2.loglog(2 * np.pi / mu, np.abs(wb / we - 1) * 100, c + ls, lw=1,
                      label=f"h = {h} m, {mass}")  # fmt: skip
    a2.axhline(0.5, color="k", lw=0.8, ls=":")
    a2.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    a2.set_xticks(
        [4, 6, 8, 10, 12, 16, 20, 30, 40], ["4", "6", "8", "10", "12", "16", "20", "30", "40"]
    )
    a2.set_xlabel("elements per Timoshenko bending wavelength")
    a2.set_ylabel("|frequency error| [%]")
    a2.set_title("IIE mesh vs dispersion relation")
    a2.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(OUT, dpi=120)

    print("\n| f_max [Hz] | lambda_T [m] | lambda_EB [m] | consistent: h for 0.5 % / 1 % "
          "[m] (elements per lambda_T) | averaged: h for 0.5 % / 1 % [m] |")  # fmt: skip
    print("|---|---|---|---|---|")
    for f in (500, 1000, 1500, 2000, 3000):
        lt = 2 * np.pi / float(bending_wavenumber(f, RAIL, KF))
        le = 2 * np.pi / float(bending_wavenumber(f, eb, KF))
        hc = [largest_element(f, t, "consistent") for t in (0.005, 0.01)]
        ha = [largest_element(f, t, "averaged") for t in (0.005, 0.01)]
        print(f"| {f} | {lt:.3f} | {le:.3f} | {hc[0]:.3f} / {hc[1]:.3f} "
              f"({lt / hc[0]:.1f} / {lt / hc[1]:.1f}) | {ha[0]:.3f} / {ha[1]:.3f} "
              f"({lt / ha[0]:.1f} / {lt / ha[1]:.1f}) |")  # fmt: skip


if __name__ == "__main__":
    main()
