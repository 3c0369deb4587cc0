"""The rail deflection under a point load between nodes: IIE mesh vs the continuous beam.

Writes ``docs/figures/timoshenko_contact.png`` and prints the measured tables (Markdown).
Run from the repository root: ``PYTHONPATH=src python3 docs/examples/timoshenko_contact.py``
(about half a minute).

UIC60 Timoshenko rail on the continuous-track Kelvin layer (k_f = 6e7 N/m^2, c_f = 6e4
N s/m^2), meshed uniformly (h) over +-20 m (static) or +-60 m (harmonic), load at local
coordinate xi of the element at the origin. Reference: the infinite beam's receptance by
residues (``point_load_receptance``). "corrected" adds ``in_element_compliance(h, xi)``.

(a) static error under the load against h (xi = 0.5, 0.25 and at a node);
(b) harmonic receptance error under the load (xi = 0.5) against frequency;
(c) the contact-force transfer |F / eta| of a wheel (unsprung mass 1001.5 kg, linearised
    Hertz spring at the static wheel load) on the rail, the quantity a short irregularity
    excites; the Euler-Bernoulli rail's transfer for comparison.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.linalg import solveh_banded

from hsrdyna.physics.timoshenko import (
    TimoshenkoRail,
    assemble,
    harmonic_point_receptance,
    in_element_compliance,
    interpolation_vector,
    point_load_receptance,
)

RAIL = TimoshenkoRail(2.1e11, 3.055e-5, 60.34)
EB = TimoshenkoRail(2.1e11, 3.055e-5, 60.34, area=7.687e15)  # the Euler-Bernoulli limit
KF, CF = 6.0e7, 6.0e4
WHEEL_MASS = 2003.0 / 2  # per wheel [kg]
WHEEL_LOAD = (24000.0 / 8 + 3040.0 / 4 + 2003.0 / 2) * 9.81  # static, per wheel [N]
K_HERTZ = 1.5 * 8.6e10 ** (2 / 3) * WHEEL_LOAD ** (1 / 3)  # linearised [N/m]
OUT = Path(__file__).resolve().parents[1] / "figures" / "timoshenko_contact.png"


def static_fe(h: float, xi: float) -> tuple[float, float, float]:
    """(uncorrected, corrected, bending+shear-only corrected) static receptance [m/N]."""
    n = round(20.0 / h)
    nodes = np.arange(-n, n + 1) * h
    _, _, K = assemble(nodes, RAIL, KF)
    dofs, Nw, hh, x = interpolation_vector(nodes, xi * h, RAIL)
    F = np.zeros(K.shape[1])
    F[dofs] = Nw
    w = float(Nw @ solveh_banded(K, F)[dofs])
    p = x * (1 - x)
    approx = p**3 * hh**3 / (3 * RAIL.bending_stiffness) + p * hh / RAIL.shear_stiffness
    return w, w + in_element_compliance(RAIL, hh, x), w + approx


def harmonic_fe(h: float, xi: float, f: float, correct: bool, mass: str = "consistent"):
    n = round(60.0 / h)
    nodes = np.arange(-n, n + 1) * h
    return harmonic_point_receptance(nodes, RAIL, xi * h, f, KF, CF, correct, mass)


def transfer(alpha_rail: np.ndarray, f: np.ndarray) -> np.ndarray:
    """|F / eta| [N/m]: contact force per unit irregularity, wheel mass on Hertz on rail."""
    om = 2 * np.pi * f
    return 1.0 / np.abs(alpha_rail + 1.0 / K_HERTZ - 1.0 / (WHEEL_MASS * om * om))


def main() -> None:
    a0 = float(point_load_receptance(0.0, 0.0, RAIL, KF).real)
    a0_eb = float(point_load_receptance(0.0, 0.0, EB, KF).real)
    soft = (a0 / a0_eb - 1) * 100
    print(f"static point receptance: Timoshenko {a0:.5e} m/N, Euler-Bernoulli {a0_eb:.5e} m/N "
          f"(+{soft:.2f} %); k_H = {K_HERTZ:.4e} N/m at P0 = {WHEEL_LOAD:.0f} N")  # fmt: skip
    hs = np.array([0.6, 0.5, 0.3, 0.25, 0.15, 0.1, 0.05, 0.025])
    print("\n(a) static deflection under the load, error vs the continuous beam")
    print("| h [m] | node | xi = 0.25 uncorr. | xi = 0.25 corr. | xi = 0.5 uncorr. | "
          "xi = 0.5 corr. | xi = 0.25 bending+shear only |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    st = {}
    for h in hs:
        node = static_fe(h, 0.0)[0] / a0 - 1
        q = [v / a0 - 1 for v in static_fe(h, 0.25)]
        m = [v / a0 - 1 for v in static_fe(h, 0.5)]
        st[h] = (node, q, m)
        print(f"| {h} | {node * 100:+.4f} % | {q[0] * 100:+.3f} % | {q[1] * 100:+.4f} % | "
              f"{m[0] * 100:+.3f} % | {m[1] * 100:+.4f} % | {q[2] * 100:+.4f} % |")  # fmt: skip

    freqs = np.array([100, 300, 500, 750, 1000, 1500, 2000])
    ex = np.array([complex(point_load_receptance(0.0, f, RAIL, KF, CF)) for f in freqs])
    ex_eb = np.array([complex(point_load_receptance(0.0, f, EB, KF, CF)) for f in freqs])
    print("\n(b) harmonic receptance under the load (xi = 0.5), |alpha_FE / alpha - 1|, "
          "consistent mass: uncorrected / corrected")  # fmt: skip
    print("| h [m] | " + " | ".join(f"{f} Hz" for f in freqs) + " |")
    print("|---|" + "---|" * freqs.size)
    dyn = {}
    for h in (0.3, 0.25, 0.15, 0.1, 0.05):
        u = np.array([harmonic_fe(h, 0.5, f, False) for f in freqs])
        c = np.array([harmonic_fe(h, 0.5, f, True) for f in freqs])
        dyn[h] = (u, c)
        eu, ec = np.abs(u / ex - 1) * 100, np.abs(c / ex - 1) * 100
        print(
            f"| {h} | "
            + " | ".join(f"{a:.2f} / {b:.2f} %" for a, b in zip(eu, ec, strict=True))
            + " |"
        )
    print("\n(b') the same at a node (xi = 0), consistent / averaged mass")
    print("| h [m] | " + " | ".join(f"{f} Hz" for f in freqs) + " |")
    print("|---|" + "---|" * freqs.size)
    for h in (0.3, 0.25, 0.1, 0.05):
        c = np.array([harmonic_fe(h, 0.0, f, False) for f in freqs])
        a = np.array([harmonic_fe(h, 0.0, f, False, "averaged") for f in freqs])
        ec, ea = np.abs(c / ex - 1) * 100, np.abs(a / ex - 1) * 100
        print(
            f"| {h} | "
            + " | ".join(f"{p:.2f} / {q:.2f} %" for p, q in zip(ec, ea, strict=True))
            + " |"
        )

    print("\n(c) contact-force transfer |F/eta| (wheel mass on Hertz on rail): error of the "
          "mesh (xi = 0.5) uncorrected / corrected;")  # fmt: skip
    print("last rows: Euler-Bernoulli vs Timoshenko")
    Tx = transfer(ex, freqs)
    print("| h [m] | " + " | ".join(f"{f} Hz" for f in freqs) + " |")
    print("|---|" + "---|" * freqs.size)
    for h, (u, c) in dyn.items():
        eu = (transfer(u, freqs) / Tx - 1) * 100
        ec = (transfer(c, freqs) / Tx - 1) * 100
        print(
            f"| {h} | "
            + " | ".join(f"{a:+.2f} / {b:+.2f} %" for a, b in zip(eu, ec, strict=True))
            + " |"
        )
    print(
        "| EB / T - 1, receptance magnitude | "
        + " | ".join(
            f"{(abs(e) / abs(t) - 1) * 100:+.1f} %" for e, t in zip(ex_eb, ex, strict=True)
        )
        + " |"
    )
    Teb = transfer(ex_eb, freqs)
    cells = [f"{(b / a - 1) * 100:+.1f} %" for a, b in zip(Tx, Teb, strict=True)]
    print("| EB / T - 1, transfer | " + " | ".join(cells) + " |")

    # figure
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.2))
    a = axs[0]
    hh = np.array(list(st))
    for j, (xi, mk) in enumerate(((0.25, "s"), (0.5, "o"))):
        un = np.array([abs(st[h][1 + j][0]) for h in hh]) * 100
        co = np.array([abs(st[h][1 + j][1]) for h in hh]) * 100
        a.loglog(hh, un, mk + "-", color="C3", label=f"xi = {xi}, uncorrected")
        a.loglog(hh, co, mk + "-", color="C0", label=f"xi = {xi}, corrected")
    a.loglog(hh, [abs(st[h][0]) * 100 for h in hh], "k^-", label="at a node")
    a.loglog(hh, 4 * hh, "k:", lw=0.8, label="~ h")
    a.loglog(hh, 4 * hh**2, "k--", lw=0.8, label="~ h²")
    a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    a.set_xticks([0.025, 0.05, 0.1, 0.25, 0.5], ["0.025", "0.05", "0.1", "0.25", "0.5"])
    a.set_xlabel("element size h [m]")
    a.set_ylabel("|w_FE / w - 1| under the load [%]")
    a.set_title("(a) static point load, Winkler")
    a.legend(fontsize=7)
    ff = np.linspace(20, 2500, 100)
    exf = np.array([complex(point_load_receptance(0.0, f, RAIL, KF, CF)) for f in ff])
    a = axs[1]
    for h, c in ((0.25, "C1"), (0.1, "C2"), (0.05, "C4")):
        u = np.array([harmonic_fe(h, 0.5, f, False) for f in ff])
        k = np.array([harmonic_fe(h, 0.5, f, True) for f in ff])
        a.semilogy(ff, np.abs(u / exf - 1) * 100, c + ":", label=f"h = {h} m uncorrected")
        a.semilogy(ff, np.abs(k / exf - 1) * 100, c + "-", label=f"h = {h} m corrected")
    a.set_xlabel("frequency [Hz]")
    a.set_ylabel("|alpha_FE / alpha - 1| [%]")
    a.set_title("(b) harmonic point receptance, xi = 0.5")
    a.legend(fontsize=7)
    a = axs[2]
    exf_eb = np.array([complex(point_load_receptance(0.0, f, EB, KF, CF)) for f in ff])
    a.semilogy(ff, transfer(exf, ff), "k", label="Timoshenko (continuous)")
    a.semilogy(ff, transfer(exf_eb, ff), "C3--", label="Euler-Bernoulli (continuous)")
    for h, c in ((0.25, "C1"), (0.1, "C2")):
        k = np.array([harmonic_fe(h, 0.5, f, True) for f in ff])
        u = np.array([harmonic_fe(h, 0.5, f, False) for f in ff])
        a.semilogy(ff, transfer(u, ff), c + ":", lw=1, label=f"mesh h = {h} m uncorrected")
        a.semilogy(ff, transfer(k, ff), c + "-", lw=1, label=f"mesh h = {h} m corrected")
    a.set_xlabel("frequency [Hz]")
    a.set_ylabel("|F / eta| [N/m]")
    a.set_title("(c) contact force per unit irregularity")
    a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT, dpi=120)


if __name__ == "__main__":
    main()
