"""Pinned-pinned frequency of the UIC60 rail on rigid supports: Timoshenko vs Euler-Bernoulli.

Writes ``docs/figures/timoshenko_pinned_pinned.png`` and prints the measured table (Markdown).
Run from the repository root: ``PYTHONPATH=src python3 docs/examples/timoshenko_pinned_pinned.py``
(a few seconds).

Left: the closed forms against the sleeper spacing s (Timoshenko: the lower root of the
simply supported span's frequency equation; Euler-Bernoulli: ``(pi / 2 s^2) sqrt(EI/m)``).
Right: the mesh's pinned-pinned frequency (20 bays of rigid supports every 0.6 m, w = 0 at
each support node; the lowest eigenfrequency, the mode with alternate bays in anti-phase, which
is the single span's first mode) against elements per bay:
the IIE with consistent and with averaged mass, and hsrdyna's Hermite element.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.linalg import eigh

from hsrdyna.physics.timoshenko import (
    TimoshenkoRail,
    assemble,
    euler_bernoulli_pinned_pinned_frequency,
    pinned_pinned_frequency,
)
from hsrdyna.physics.track import banded_to_dense
from hsrdyna.physics.track import element_matrices as eb_element_matrices

RAIL = TimoshenkoRail(2.1e11, 3.055e-5, 60.34)
S = 0.6
N_BAYS = 20
OUT = Path(__file__).resolve().parents[1] / "figures" / "timoshenko_pinned_pinned.png"


def _lowest(K: np.ndarray, M: np.ndarray, keep: np.ndarray) -> float:
    w2 = eigh(
        K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True, subset_by_index=[0, 0]
    )
    return float(np.sqrt(w2[0]) / (2 * np.pi))


def fe_timoshenko(n_el: int, mass: str, s: float = S, n_bays: int = N_BAYS) -> float:
    nodes = np.linspace(0.0, n_bays * s, n_bays * n_el + 1)
    M, _, K = assemble(nodes, RAIL, mass=mass)
    keep = np.setdiff1d(np.arange(2 * nodes.size), 2 * n_el * np.arange(n_bays + 1))
    return _lowest(banded_to_dense(K), banded_to_dense(M), keep)


def fe_euler_bernoulli(n_el: int, s: float = S, n_bays: int = N_BAYS) -> float:
    h = s / n_el
    HtH, BtB = eb_element_matrices(h)
    n = 2 * (n_bays * n_el + 1)
    M, K = np.zeros((n, n)), np.zeros((n, n))
    for e in range(n_bays * n_el):
        sl = slice(2 * e, 2 * e + 4)
        M[sl, sl] += RAIL.mass_per_length * HtH
        K[sl, sl] += RAIL.bending_stiffness * BtB
    keep = np.setdiff1d(np.arange(n), 2 * n_el * np.arange(n_bays + 1))
    return _lowest(K, M, keep)


def main() -> None:
    f_t = pinned_pinned_frequency(S, RAIL)
    f_eb = euler_bernoulli_pinned_pinned_frequency(S, RAIL)
    per_bay = np.array([1, 2, 3, 4, 6, 8, 12])
    rows = []
    for n in per_bay:
        rows.append(
            (n, S / n, fe_timoshenko(n, "consistent"), fe_timoshenko(n, "averaged"),
             fe_euler_bernoulli(n))
        )  # fmt: skip
    print(f"closed forms, s = {S} m: Timoshenko {f_t:.2f} Hz, Euler-Bernoulli {f_eb:.2f} Hz "
          f"({(f_t / f_eb - 1) * 100:.1f} %)")  # fmt: skip
    print("\n| elements per bay | h [m] | IIE consistent [Hz] (err) | IIE averaged [Hz] (err) "
          "| Hermite EB [Hz] (err vs EB) |")  # fmt: skip
    print("|---|---|---|---|---|")
    for n, h, fc, fa, fe in rows:
        ec, ea, ee = (fc / f_t - 1) * 100, (fa / f_t - 1) * 100, (fe / f_eb - 1) * 100
        print(f"| {n} | {h:.3f} | {fc:.2f} ({ec:+.3f} %) | {fa:.2f} ({ea:+.3f} %) | "
              f"{fe:.2f} ({ee:+.3f} %) |")  # fmt: skip

    s = np.linspace(0.45, 0.8, 36)
    ft = np.array([pinned_pinned_frequency(x, RAIL) for x in s])
    fe = np.array([euler_bernoulli_pinned_pinned_frequency(x, RAIL) for x in s])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    a1.plot(s, fe, label="Euler-Bernoulli closed form")
    a1.plot(s, ft, label="Timoshenko closed form")
    sp = np.array([0.5, 0.55, 0.6, 0.65, 0.7, 0.75])
    a1.plot(sp, [fe_euler_bernoulli(2, x, 4) for x in sp], "C0^", label="Hermite EB, 2 per bay")
    a1.plot(sp, [fe_timoshenko(2, "consistent", x, 4) for x in sp], "C1o", mfc="none",
            label="IIE consistent, 2 per bay")  # fmt: skip
    a1.plot(sp, [fe_timoshenko(6, "consistent", x, 4) for x in sp], "C1x",
            label="IIE consistent, 6 per bay")  # fmt: skip
    a1.plot(sp, [fe_timoshenko(2, "averaged", x, 4) for x in sp], "C1+", ms=9,
            label="IIE averaged, 2 per bay")  # fmt: skip
    a1.axvline(S, color="0.7", lw=0.8)
    a1.set_xlabel("support spacing s [m]")
    a1.set_ylabel("pinned-pinned frequency [Hz]")
    a1.set_title("UIC60 on rigid supports")
    a1.legend(fontsize=8)
    r = np.array(rows)
    a2.semilogy(r[:, 0], np.abs(r[:, 2] / f_t - 1) * 100, "o-", label="IIE, consistent mass")
    a2.semilogy(r[:, 0], np.abs(r[:, 3] / f_t - 1) * 100, "s-", label="IIE, averaged mass")
    a2.semilogy(r[:, 0], np.abs(r[:, 4] / f_eb - 1) * 100, "^-", label="Hermite EB (vs EB)")
    a2.axhline(0.5, color="k", lw=0.8, ls="--", label="0.5 %")
    a2.axvline(2, color="0.7", lw=0.8)
    a2.set_xlabel("elements per 0.6 m bay")
    a2.set_ylabel("|f_FE / f_closed form - 1| [%]")
    a2.set_title(f"mesh vs closed form ({f_t:.0f} Hz, EB {f_eb:.0f} Hz)")
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT, dpi=120)


if __name__ == "__main__":
    main()
