"""Verification report: every independent reference beside the code that it checks.

``hsrdyna verify [--outdir docs]`` (or :func:`write_report`) regenerates
``<outdir>/verification.md`` and its figures under ``<outdir>/figures/``. Sections:

1. static rail deflection: Hermite finite elements (:mod:`hsrdyna.track`) vs Winkler;
2. constant moving load: residue solution vs Frýba's closed form, the Fourier integral and
   the critical-speed formula;
3. moving harmonic load receptance: Omega = 0 limit and convergence of the Fourier integral;
4. vehicle eigenfrequencies on rigid supports: code vs a hand derivation;
5. time domain (:func:`hsrdyna.simulate`) vs frequency domain (:mod:`hsrdyna.steady`);
6. DAF convergence in dt and mesh, and moving window vs fixed mesh, read from the CSV tables
   ``<outdir>/data/convergence_daf.csv`` and ``<outdir>/data/window_vs_fixed.csv``.

Every table states its tolerance and PASS/FAIL. Nothing in this module is timed or random, so
the report changes only when the code or the config does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import steady
from .config import Config, VehicleParams
from .vehicle import eigenfrequencies_rigid_rail, half_vehicle, wheel_offsets

__all__ = [
    "fe_static_deflection",
    "hand_eigenfrequencies",
    "fit_harmonic",
    "time_domain_amplitudes",
    "td_fd_comparison",
    "write_report",
    "TD_FD_SPEEDS_KMH",
    "TD_FD_WAVELENGTHS_M",
    "VERIFICATION_OVERRIDES",
    "TD_FD_SENSITIVITY",
]

TD_FD_SPEEDS_KMH = (100.0, 200.0, 300.0, 400.0)
TD_FD_WAVELENGTHS_M = (0.5, 1.0, 2.0)
TD_FD_AMPLITUDE_MM = 0.01
TD_FD_TOLERANCE = 0.01
# time-domain settings of the verification runs: a long rough zone, so that the response
# reaches its periodic steady state; everything else is the configuration's own
VERIFICATION_OVERRIDES: dict[str, Any] = {"irregularity.rough_length": 150.0}
# discretisation sensitivity of the time-domain vs frequency-domain check: fine element size
# [m] and time step as a fraction of the configured one
TD_FD_SENSITIVITY = ((0.5, 1.0), (0.25, 1.0), (0.125, 1.0), (0.125, 0.5))


def _mark(ok: bool) -> str:
    return "PASS" if ok else "**FAIL**"


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    def line(cells: Sequence[Any]) -> str:
        # a literal | (as in |F|) would split a Markdown cell
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    return "\n".join([line(header), "|" + "---|" * len(header), *(line(r) for r in rows)])


@dataclass
class _Section:
    title: str
    body: str
    passed: bool | None  # None: not yet produced


# --------------------------------------------------------------------------------------------
# 1. static Winkler vs FE
def fe_static_deflection(
    cfg: Config,
    load: float,
    x_load: float,
    element_size: float,
    x_eval: np.ndarray,
    half_length: float = 30.0,
) -> np.ndarray:
    """Static rail deflection [m] under a downward point load, by the project's Hermite FE.

    A uniform mesh on ``[-half_length, half_length]`` (free ends, far from the load) from
    :func:`hsrdyna.track.uniform_mesh`; the banded K of :func:`hsrdyna.track.assemble`
    (bending + consistent Winkler foundation) is solved with ``scipy.linalg.solveh_banded``;
    the load and the evaluation use :func:`hsrdyna.track.interpolation_vector`.

    Parameters
    ----------
    cfg : Config
        Rail and foundation.
    load : float
        P [N], positive downward.
    x_load : float
        Load position [m].
    element_size : float
        h [m].
    x_eval : array
        Positions where the deflection is returned [m].
    half_length : float
        Half the mesh length [m].
    """
    from scipy.linalg import solveh_banded

    from .track import assemble, interpolation_vector, uniform_mesh

    mesh = uniform_mesh(-half_length, half_length, element_size)
    K = assemble(mesh, cfg.track.rail, cfg.track.foundation).K
    f = np.zeros(mesh.n_dof)
    dofs, weights = interpolation_vector(mesh, x_load)
    f[dofs] -= load * weights
    u = solveh_banded(K, f)
    out = np.empty(np.size(x_eval))
    for i, x in enumerate(np.ravel(x_eval)):
        dofs, weights = interpolation_vector(mesh, float(x))
        out[i] = weights @ u[dofs]
    return out.reshape(np.shape(x_eval))


def _section_winkler(cfg: Config, figdir: Path) -> _Section:
    import matplotlib.pyplot as plt

    rail, fnd = cfg.track.rail, cfg.track.foundation
    EI, k = rail.bending_stiffness, fnd.stiffness
    P = 1.0e5
    beta = (k / (4 * EI)) ** 0.25
    xs = np.linspace(-8.0, 8.0, 321)
    sizes = (1.0, 0.5, 0.25, 0.125)
    h_default = cfg.track.mesh.fine_element_size
    rows, errs = [], {}
    ok = True
    for where in ("node", "mid-element"):
        for h in sizes:
            x_load = 0.0 if where == "node" else 0.5 * h
            w = fe_static_deflection(cfg, P, x_load, h, xs + x_load)
            ref = steady.winkler_deflection(xs, P, EI, k)
            err = float(np.abs(w - ref).max() / np.abs(ref).max())
            errs[(where, h)] = err
    tol_default = 0.01
    for where in ("node", "mid-element"):
        prev = None
        for h in sizes:
            err = errs[(where, h)]
            order = "" if prev is None else f"{math.log2(prev / err):.2f}"
            prev = err
            check = ""
            if math.isclose(h, h_default):
                good = err <= tol_default
                ok &= good
                check = f"≤ {tol_default:g}: {_mark(good)}"
            rows.append([where, f"{h:g}", f"{err:.3e}", order, check])
    # fourth-order convergence of the cubic elements (load at a node, finest two levels)
    order_fine = math.log2(errs[("node", 0.25)] / errs[("node", 0.125)])
    good_order = 3.5 <= order_fine <= 4.5
    ok &= good_order

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(
        xs,
        steady.winkler_deflection(xs, P, EI, k) * 1e3,
        "k-",
        lw=2.5,
        alpha=0.4,
        label="Winkler (exact)",
    )
    # the coarsest mesh with the load mid-element: the FE field interpolated between nodes
    ax1.plot(
        xs,
        fe_static_deflection(cfg, P, 0.5, 1.0, xs + 0.5) * 1e3,
        "C1--",
        label="FE, h = 1 m, load mid-element",
    )
    xn = np.arange(-8.0, 8.0 + 1e-9, h_default)
    ax1.plot(
        xn,
        fe_static_deflection(cfg, P, 0.0, h_default, xn) * 1e3,
        "o",
        color="C0",
        mfc="none",
        ms=4,
        label=f"FE nodes, h = {h_default:g} m, load at a node",
    )
    ax1.set_xlabel("x - x_load [m]")
    ax1.set_ylabel("rail deflection w [mm]")
    ax1.set_title(f"P = {P / 1e3:g} kN, k = {k:.3g} N/m², EI = {EI:.4g} N m²", fontsize=9)
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    for where, style in (("node", "o-"), ("mid-element", "s--")):
        ax2.loglog(sizes, [errs[(where, h)] for h in sizes], style, label=f"load at {where}")
    hh = np.array(sizes)
    ax2.loglog(hh, errs[("mid-element", 1.0)] * hh**4, "k:", label="slope 4")
    ax2.axhline(tol_default, color="r", lw=0.8, label="tolerance at the default h")
    ax2.set_xticks(sizes, [f"{h:g}" for h in sizes])
    ax2.minorticks_off()
    ax2.set_xlabel("element size h [m]")
    ax2.set_ylabel("max |w_FE - w| / |w(0)| [1]")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(figdir / "verification_winkler_fe.png", dpi=120)
    plt.close(fig)

    body = (
        f"Static deflection of the rail FE model (60 m uniform mesh, free ends, Hermite cubics, "
        f"consistent Winkler foundation) under P = {P / 1e3:g} kN against MODEL.md §9, "
        f"β = {beta:.4f} 1/m. Error = max over |x − x_load| ≤ 8 m of |w_FE − w| / |w(0)|, the "
        f"FE deflection interpolated with the element shape functions. Tolerance: 1 % at the "
        f"default fine element size h = {h_default:g} m; observed order between the two finest "
        f"meshes within 4 ± 0.5 for a load at a node (cubic elements; a load inside an "
        f"element puts its shear jump inside the element and converges at about third "
        f"order).\n\n"
        + _table(["load at", "h [m]", "rel. error", "order", "check"], rows)
        + f"\n\nObserved order (load at a node, h = 0.25 → 0.125 m): {order_fine:.2f} "
        f"(4 ± 0.5): {_mark(good_order)}.\n\n"
        "A load between nodes is the worse case: at h = 0.5 m the deflection under it is off "
        f"by {errs[('mid-element', 0.5)] * 100:.2f} % against {errs[('node', 0.5)] * 100:.2f} % "
        "under a load at a node, so the rail's point flexibility seen by a rolling wheel varies "
        "along each element and excites it at the mesh-passing frequency V/h (section 5).\n\n"
        "![FE vs Winkler](figures/verification_winkler_fe.png)\n"
    )
    return _Section("1. Static rail deflection: finite elements vs Winkler", body, ok)


# --------------------------------------------------------------------------------------------
# 2./3. moving load
def _beam(cfg: Config) -> tuple[float, float, float, float]:
    r, f = cfg.track.rail, cfg.track.foundation
    return r.bending_stiffness, r.mass_per_length, f.stiffness, f.damping


def _section_moving_load(cfg: Config, figdir: Path) -> _Section:
    import matplotlib.pyplot as plt

    EI, m, k, c = _beam(cfg)
    P = 1.0e5
    vcr = steady.critical_speed(EI, m, k)
    xi = np.linspace(-8.0, 8.0, 81)
    ok = True
    # (a) undamped: residue vs Fryba's closed form
    rows_a = []
    study = [v / 3.6 / vcr for v in (min(cfg.study.speeds_kmh), max(cfg.study.speeds_kmh))]
    for alpha in (0.0, *study, 0.25, 0.5, 0.75, 0.9, 0.99):
        W = steady.moving_load_deflection(xi, P, alpha * vcr, EI, m, k, 0.0)
        ref = steady.fryba_undamped_deflection(xi, P, alpha * vcr, EI, m, k)
        err = float(np.abs(W - ref).max() / np.abs(ref).max())
        good = err <= 1e-10
        ok &= good
        rows_a.append(
            [
                f"{alpha:.3g}",
                f"{alpha * vcr * 3.6:.0f}",
                f"{ref[40] * 1e3:.5f}",
                f"{err:.1e}",
                _mark(good),
            ]
        )
    # undamped at/above v_cr: no steady state, must be refused
    refused = []
    for alpha in (1.0, 1.2):
        try:
            steady.moving_load_deflection(0.0, P, alpha * vcr, EI, m, k, 0.0)
            refused.append(False)
        except ValueError:
            refused.append(True)
    ok &= all(refused)
    # (b) damped: residue vs Fourier integral, through and above v_cr
    rows_b = []
    for alpha in (0.0, 0.25, 0.5, 0.9, 1.0, 1.5):
        V = alpha * vcr
        W = steady.moving_load_deflection(xi, P, V, EI, m, k, c)
        Wf = steady.moving_load_deflection_fourier(xi, P, V, EI, m, k, c)
        err = float(np.abs(W - Wf).max() / np.abs(W).max())
        good = err <= 1e-6
        ok &= good
        rows_b.append(
            [
                f"{alpha:g}",
                f"{V * 3.6:.0f}",
                f"{np.abs(W).max() * 1e3:.5f}",
                f"{err:.1e}",
                _mark(good),
            ]
        )
    # (c) critical-speed formula vs the minimum phase velocity of free waves
    kappa = np.linspace(0.5, 2.0, 300001) * (k / EI) ** 0.25
    cmin = float(np.sqrt((EI * kappa**4 + k) / (m * kappa**2)).min())
    err_c = abs(cmin - vcr) / vcr
    good_c = err_c <= 1e-9
    ok &= good_c

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    xp = np.linspace(-8, 8, 801)
    for alpha in (0.0, 0.5, 0.9, 1.0):
        W = steady.moving_load_deflection(xp, P, alpha * vcr, EI, m, k, c)
        ax1.plot(xp, W.real * 1e3, label=f"V/v_cr = {alpha:g}")
    ax1.set_xlabel("ξ = x − V t [m] (load at 0, moving to +ξ)")
    ax1.set_ylabel("rail deflection [mm]")
    ax1.set_title(f"damped (c = {c:.3g} N s/m²), P = {P / 1e3:g} kN", fontsize=9)
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    al = np.linspace(0, 1.6, 161)
    w0 = P * ((k / (4 * EI)) ** 0.25) / (2 * k)
    peak_d = [
        np.abs(steady.moving_load_deflection(xp, P, a * vcr, EI, m, k, c)).max() / w0 for a in al
    ]
    au = al[al < 0.995]
    peak_u = [
        np.abs(steady.fryba_undamped_deflection(xp, P, a * vcr, EI, m, k)).max() / w0 for a in au
    ]
    ax2.plot(al, peak_d, label=f"damped, c = {c:.3g} N s/m² (residues)")
    ax2.plot(au, peak_u, "--", label="undamped (Frýba)")
    ax2.axvline(1.0, color="k", lw=0.8)
    ax2.set_ylim(0, 8)
    ax2.set_xlabel("V / v_cr [1]")
    ax2.set_ylabel("max |w| / static max |w| [1]")
    ax2.set_title(f"v_cr = {vcr:.1f} m/s = {vcr * 3.6:.0f} km/h", fontsize=9)
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(figdir / "verification_moving_load.png", dpi=120)
    plt.close(fig)

    body = (
        f"Constant load P = {P / 1e3:g} kN moving on the infinite rail (EI = {EI:.4g} N m², "
        f"m = {m:g} kg/m, k = {k:.3g} N/m², c = {c:.3g} N s/m²); critical speed "
        f"v_cr = (4kEI/m²)^¼ = {vcr:.2f} m/s = {vcr * 3.6:.0f} km/h, far above the study's "
        f"{max(cfg.study.speeds_kmh):g} km/h. Errors are max over |ξ| ≤ 8 m, relative to "
        f"max |w|.\n\n"
        "**(a) Undamped: residue solution vs Frýba's closed form** "
        "`w = −(Pβ/2k)(1−α²)^−½ e^{−p|ξ|}(cos qξ + (p/q) sin q|ξ|)`, "
        "p = β√(1−α²), q = β√(1+α²), α = V/v_cr. Tolerance 1e-10 (both closed forms).\n\n"
        + _table(["V/v_cr", "V [km/h]", "w(0) [mm]", "rel. error", "check"], rows_a)
        + f"\n\nUndamped at V/v_cr = 1.0 and 1.2 (no decaying steady state): refused with "
        f"ValueError: {_mark(all(refused))}.\n\n"
        "**(b) Damped: residue solution vs numerical Fourier integral** (section 3 for its "
        "convergence), including the critical speed and above it (with c > 0 the roots keep "
        "their 2 + 2 split). Tolerance 1e-6.\n\n"
        + _table(["V/v_cr", "V [km/h]", "max |W| [mm]", "rel. diff.", "check"], rows_b)
        + f"\n\n**(c) Critical-speed formula** vs the minimum over κ of the free-wave phase "
        f"velocity √((EIκ⁴ + k)/(mκ²)) on a grid of 5e-6 (k/EI)^¼: {cmin:.6f} m/s vs "
        f"{vcr:.6f} m/s, rel. diff. {err_c:.1e} (tolerance 1e-9): {_mark(good_c)}.\n\n"
        "![moving load](figures/verification_moving_load.png)\n"
    )
    return _Section("2. Constant moving load: residues vs Frýba, critical speed", body, ok)


def _section_receptance(cfg: Config) -> _Section:
    EI, m, k, c = _beam(cfg)
    xi = np.linspace(-10.0, 10.0, 41)
    ok = True
    rows = []
    cases = [(0.0, 1.0), (200.0, 1.0), (400.0, 0.5), (100.0, 2.0)]
    for v_kmh, lam in cases:
        V = v_kmh / 3.6
        om = 2 * np.pi * V / lam if v_kmh > 0 else 0.0
        levels = steady.fourier_convergence(xi, 1.0, V, EI, m, k, c, om)
        for i, row in enumerate(levels):
            last = i == len(levels) - 1
            good = (row["rel_change"] <= 1e-6 and row["rel_diff_residue"] <= 1e-6) if last else None
            if last:
                ok &= bool(good)
            rows.append(
                [
                    f"{v_kmh:g}" if i == 0 else "",
                    f"{om / (2 * np.pi):.1f}" if i == 0 else "",
                    f"{row['cutoff']:g}",
                    f"{row['resolution']:g}",
                    "–" if math.isnan(row["rel_change"]) else f"{row['rel_change']:.1e}",
                    f"{row['rel_diff_residue']:.1e}",
                    _mark(bool(good)) if last else "",
                ]
            )
    # Omega = 0 receptance == constant moving load; continuity as Omega -> 0
    rows0 = []
    for v_kmh in (100.0, 300.0):
        V = v_kmh / 3.6
        W0 = steady.moving_load_deflection(xi, 1.0, V, EI, m, k, 0.0, 0.0)
        ref = steady.fryba_undamped_deflection(xi, 1.0, V, EI, m, k)
        e_u = float(np.abs(W0 - ref).max() / np.abs(ref).max())
        Wd = steady.moving_load_deflection(xi, 1.0, V, EI, m, k, c, 0.0)
        Wd_eps = steady.moving_load_deflection(xi, 1.0, V, EI, m, k, c, 1e-6)
        e_d = float(np.abs(Wd_eps - Wd).max() / np.abs(Wd).max())
        good = e_u <= 1e-10 and e_d <= 1e-7
        ok &= good
        rows0.append([f"{v_kmh:g}", f"{e_u:.1e}", f"{e_d:.1e}", _mark(good)])
    body = (
        "The moving harmonic-load receptance W(ξ; Ω) used by the frequency-domain solution "
        "(`hsrdyna.steady.moving_load_deflection`, residues of the Fourier integral) against "
        "`moving_load_deflection_fourier`, a composite 8-point Gauss–Legendre integral over "
        "|κ| ≤ cutoff·β with panels of min(β, 2π/max|ξ|)/resolution. Each level doubles both "
        "parameters; *change* is max|W_level − W_previous| / max|W|, |ξ| ≤ 10 m. The error "
        "falls as cutoff⁻³ (the κ⁻⁴ tail). Tolerance: the last change and the difference to "
        "the residue solution both ≤ 1e-6.\n\n"
        + _table(
            ["V [km/h]", "f [Hz]", "cutoff", "resolution", "change", "diff. to residues", "check"],
            rows,
        )
        + "\n\n**Ω = 0 limit.** Undamped: the receptance at Ω = 0 equals Frýba's constant "
        "moving-load solution (tolerance 1e-10). Damped: W(Ω = 1e-6 rad/s) − W(0), "
        "relative (tolerance 1e-7; the receptance is smooth in Ω).\n\n"
        + _table(["V [km/h]", "undamped vs Frýba", "damped, Ω = 1e-6 vs 0", "check"], rows0)
        + "\n"
    )
    return _Section("3. Moving harmonic-load receptance: Ω → 0 and convergence", body, ok)


# --------------------------------------------------------------------------------------------
# 4. vehicle
def hand_eigenfrequencies(p: VehicleParams) -> dict[str, np.ndarray]:
    """Undamped frequencies [Hz] of the half vehicle on rigid wheels, derived by hand.

    With the wheels fixed, the fore-aft symmetric car splits into three uncoupled problems
    (half-model values ``M = Mc/2``, ``J = Jc/2``, ``m = Mt/2``, ``j = Jt/2``, ``k1 = Ks1/2``,
    ``k2 = Ks2/2``, ``Lc``, ``Lt``):

    * bounce, car and both bogies in phase (coordinates v_c, v_t):
      ``M = diag(M, 2m)``, ``K = [[2k2, -2k2], [-2k2, 2k2 + 4k1]]``;
    * pitch, car pitch with the bogies in antiphase (phi_c, u = v_t1 = -v_t2):
      ``M = diag(J, 2m)``, ``K = [[2k2 Lc^2, -2k2 Lc], [-2k2 Lc, 2k2 + 4k1]]``;
    * bogie pitch (each bogie, twice): ``omega^2 = 2 k1 Lt^2 / j`` (the secondary acts at the
      bogie centre, and the primary springs at +-Lt do not couple bounce and pitch).

    Returns
    -------
    dict
        ``bounce`` (2,), ``pitch`` (2,), ``bogie_pitch`` (2,) [Hz], each ascending.
    """
    M, J = p.car_body_mass / 2, p.car_body_pitch_inertia / 2
    mt, jt = p.bogie_mass / 2, p.bogie_pitch_inertia / 2
    k1, k2 = p.primary_stiffness / 2, p.secondary_stiffness / 2
    lc, lt = p.bogie_half_distance, p.wheelbase_half

    def two_dof(m1: float, m2: float, ka: float, kb: float, kd: float) -> np.ndarray:
        # det(K - w2 Mdiag) = 0 for K = [[ka, kb], [kb, kd]], Mdiag = diag(m1, m2)
        tr = ka / m1 + kd / m2
        det = (ka * kd - kb * kb) / (m1 * m2)
        disc = math.sqrt(tr * tr / 4 - det)
        w2 = np.array([tr / 2 - disc, tr / 2 + disc])
        return np.sqrt(w2) / (2 * np.pi)

    bounce = two_dof(M, 2 * mt, 2 * k2, -2 * k2, 2 * k2 + 4 * k1)
    pitch = two_dof(J, 2 * mt, 2 * k2 * lc**2, -2 * k2 * lc, 2 * k2 + 4 * k1)
    fb = math.sqrt(2 * k1 * lt**2 / jt) / (2 * np.pi)
    return {"bounce": bounce, "pitch": pitch, "bogie_pitch": np.array([fb, fb])}


def _section_vehicle(cfg: Config) -> _Section:
    code = eigenfrequencies_rigid_rail(cfg.vehicle)
    hand = hand_eigenfrequencies(cfg.vehicle)
    names = [
        ("bounce", 0, "car bounce"),
        ("bounce", 1, "bogie bounce (in phase)"),
        ("pitch", 0, "car pitch"),
        ("pitch", 1, "bogie bounce (antiphase)"),
        ("bogie_pitch", 0, "bogie pitch"),
        ("bogie_pitch", 1, "bogie pitch"),
    ]
    labelled = sorted((float(hand[g][i]), label) for g, i, label in names)
    rows, ok = [], True
    for (f_hand, label), f_code in zip(labelled, code, strict=True):
        err = abs(f_code - f_hand) / f_hand
        good = err <= 1e-6
        ok &= good
        rows.append([label, f"{f_code:.6f}", f"{f_hand:.6f}", f"{err:.1e}", _mark(good)])
    body = (
        "`hsrdyna.vehicle.eigenfrequencies_rigid_rail` (generalised eigenproblem of the 6 sprung "
        "DOFs of the assembled half vehicle) against a hand derivation "
        "(`hsrdyna.verification.hand_eigenfrequencies`): with the wheels fixed the symmetric "
        "car splits into bounce (car + both bogies in phase, 2×2), pitch (car pitch + bogies in "
        "antiphase, 2×2) and bogie pitch ω² = 2k₁L_t²/J_t', with half-model values "
        "k₁ = K_s1/2, k₂ = K_s2/2, masses and inertias halved. Tolerance 1e-6 relative.\n\n"
        + _table(["mode", "code [Hz]", "hand [Hz]", "rel. diff.", "check"], rows)
        + "\n"
    )
    return _Section("4. Vehicle eigenfrequencies on rigid supports", body, ok)


# --------------------------------------------------------------------------------------------
# 5. time domain vs frequency domain
def fit_harmonic(time: np.ndarray, signal: np.ndarray, omega: float) -> tuple[float, complex]:
    """Least-squares fit of ``c0 + A cos(Omega t) + B sin(Omega t)`` to a signal.

    Parameters
    ----------
    time : array
        t [s].
    signal : array
        Samples (any unit).
    omega : float
        Omega [rad/s].

    Returns
    -------
    c0 : float
        Mean level.
    amplitude : complex
        ``B + iA``: the complex amplitude X with ``A cos + B sin = Im[X exp(i Omega t)]``
        (the convention of :mod:`hsrdyna.steady`).
    """
    basis = np.column_stack([np.ones_like(time), np.cos(omega * time), np.sin(omega * time)])
    (c0, a, b), *_ = np.linalg.lstsq(basis, signal, rcond=None)
    return float(c0), complex(b, a)


def time_domain_amplitudes(
    ds: Any, cfg: Config, speed_kmh: float, wavelength_m: float, skip: float = 20.0
) -> tuple[np.ndarray, int]:
    """Complex dynamic force amplitudes of the 4 wheels from a time-domain result.

    Fits :func:`fit_harmonic` at ``Omega = 2 pi V / lambda`` to ``contact_force(time, wheel)``
    over the times when every wheel is at least ``skip`` metres inside the rough zone and the
    leading wheel has not left it (car centre at ``x = V t``, wheel offsets from the config).

    Returns
    -------
    amplitudes : ndarray of complex, shape (4,)
        [N], in the :mod:`hsrdyna.steady` phase convention.
    n_periods : int
        Excitation periods inside the fit window.

    Raises
    ------
    ValueError
        If the fit window holds fewer than 10 periods.
    """
    V = speed_kmh / 3.6
    omega = 2 * np.pi * V / wavelength_m
    d = wheel_offsets(cfg.vehicle)
    if "wheel_offset" in ds.coords and not np.allclose(ds["wheel_offset"].values, d):
        raise ValueError("the result's wheel offsets differ from the config's")
    x0, L = cfg.irregularity.rough_start, cfg.irregularity.rough_length
    t = np.asarray(ds["time"].values, dtype=float)
    sel = (V * t + d.min() >= x0 + skip) & (V * t + d.max() <= x0 + L)
    n_periods = (
        int(np.floor((t[sel].max() - t[sel].min()) * omega / (2 * np.pi))) if sel.any() else 0
    )
    if n_periods < 10:
        raise ValueError(
            f"only {n_periods} excitation periods with every wheel {skip:g} m inside the rough "
            f"zone of {L:g} m: lengthen irregularity.rough_length"
        )
    force = np.asarray(ds["contact_force"].transpose("time", "wheel").values, dtype=float)
    amps = np.array([fit_harmonic(t[sel], force[sel, i], omega)[1] for i in range(force.shape[1])])
    return amps, n_periods


def td_fd_comparison(
    cfg: Config,
    speeds_kmh: Sequence[float] = TD_FD_SPEEDS_KMH,
    wavelengths_m: Sequence[float] = TD_FD_WAVELENGTHS_M,
    amplitude_mm: float = TD_FD_AMPLITUDE_MM,
    overrides: dict[str, Any] | None = None,
    wheels: Sequence[int] = (1, 4),
    tolerance: float = TD_FD_TOLERANCE,
):
    """Time-domain (:func:`hsrdyna.simulate`) vs frequency-domain dynamic force amplitudes.

    Parameters
    ----------
    cfg : Config
        Base configuration.
    speeds_kmh, wavelengths_m : sequences
        Grid [km/h], [m].
    amplitude_mm : float
        Irregularity amplitude [mm] (small: the linearisation must hold).
    overrides : dict, optional
        Dotted-key overrides of the time-domain runs (default :data:`VERIFICATION_OVERRIDES`);
        the frequency-domain solution uses the same config.
    wheels : sequence of int
        Wheels compared (1 = leading).
    tolerance : float
        Relative tolerance on the amplitude.

    Returns
    -------
    pandas.DataFrame
        One row per case and wheel: ``speed_kmh, wavelength_m, amplitude_mm, wheel,
        frequency_Hz, F_fd_N, F_td_N, rel_diff, phase_diff_deg, n_periods, tolerance, pass``.
    """
    import pandas as pd

    import hsrdyna

    run_cfg = cfg.replace(VERIFICATION_OVERRIDES if overrides is None else overrides)
    rows = []
    for V in speeds_kmh:
        for lam in wavelengths_m:
            ds = hsrdyna.simulate(run_cfg, speed_kmh=V, wavelength_m=lam, amplitude_mm=amplitude_mm)
            td, n_periods = time_domain_amplitudes(ds, run_cfg, V, lam)
            fd = steady.linear_steady_state(run_cfg, V, lam, amplitude_mm).force
            for w in wheels:
                i = w - 1
                rel = abs(abs(td[i]) - abs(fd[i])) / abs(fd[i])
                rows.append(
                    {
                        "speed_kmh": V,
                        "wavelength_m": lam,
                        "amplitude_mm": amplitude_mm,
                        "wheel": w,
                        "frequency_Hz": V / 3.6 / lam,
                        "F_fd_N": abs(fd[i]),
                        "F_td_N": abs(td[i]),
                        "rel_diff": rel,
                        "phase_diff_deg": float(np.degrees(np.angle(td[i] / fd[i]))),
                        "n_periods": n_periods,
                        "tolerance": tolerance,
                        "pass": bool(rel <= tolerance),
                    }
                )
    return pd.DataFrame(rows)


def _describe(overrides: dict[str, Any]) -> str:
    return ", ".join(f"`{k}={v}`" for k, v in overrides.items()) or "none"


def _td_table(df) -> str:
    rows = [
        [
            f"{r.speed_kmh:g}",
            f"{r.wavelength_m:g}",
            f"{r.frequency_Hz:.1f}",
            int(r.wheel),
            f"{r.F_fd_N:.2f}",
            f"{r.F_td_N:.2f}",
            f"{r.rel_diff * 100:.3f} %",
            f"{r.phase_diff_deg:+.2f}",
            r.n_periods,
            _mark(r["pass"]),
        ]
        for _, r in df.iterrows()
    ]
    return _table(
        [
            "V [km/h]",
            "λ [m]",
            "f [Hz]",
            "wheel",
            "|F| freq. [N]",
            "|F| time [N]",
            "rel. diff.",
            "phase diff. [°]",
            "periods fitted",
            "check (1 %)",
        ],
        rows,
    )


def _section_td_fd(cfg: Config, figdir: Path, time_domain: bool) -> _Section:
    title = "5. Time domain vs frequency domain, small amplitude"
    try:
        import hsrdyna

        hsrdyna.simulate  # noqa: B018 - import check
    except (ImportError, AttributeError) as exc:
        return _Section(
            title, f"Not yet produced: `hsrdyna.simulate` is not available ({exc}).\n", None
        )
    if not time_domain:
        return _Section(title, "Not produced in this run (`--no-time-domain`).\n", None)
    import matplotlib.pyplot as plt

    h_default = cfg.track.mesh.fine_element_size
    dt_default = cfg.solver.time_step
    df = td_fd_comparison(cfg)
    ok = bool(df["pass"].all())
    by_setting = {}
    for h, dt_factor in TD_FD_SENSITIVITY:
        if math.isclose(h, h_default) and dt_factor == 1.0:
            by_setting[(h, dt_factor)] = df
            continue
        over = {
            **VERIFICATION_OVERRIDES,
            "track.mesh.fine_element_size": h,
            "solver.time_step": dt_default * dt_factor,
        }
        by_setting[(h, dt_factor)] = td_fd_comparison(cfg, overrides=over)
    rows_h = []
    for (h, dt_factor), d in by_setting.items():
        worst_d = d.loc[d.rel_diff.idxmax()]
        lam_small = d[d.wavelength_m == min(TD_FD_WAVELENGTHS_M)]
        is_default = math.isclose(h, h_default) and dt_factor == 1.0
        rows_h.append(
            [
                f"{h:g}",
                f"{dt_default * dt_factor:g}" + (" (default)" if is_default else ""),
                f"{d.rel_diff.max() * 100:.3f} %",
                f"{worst_d.speed_kmh:g} km/h, λ = {worst_d.wavelength_m:g} m, "
                f"wheel {int(worst_d.wheel)}",
                f"{d.phase_diff_deg.abs().max():.2f}",
                f"{lam_small.phase_diff_deg.abs().max():.2f}",
                f"{int(d['pass'].sum())}/{len(d)}",
            ]
        )
    by_h = {h: d for (h, f), d in by_setting.items() if f == 1.0}

    run_cfg = cfg.replace(VERIFICATION_OVERRIDES)
    speeds = np.arange(100.0, 400.0 + 1e-9, 2.0)
    grid = steady.steady_state_grid(
        run_cfg, speeds, list(TD_FD_WAVELENGTHS_M), [TD_FD_AMPLITUDE_MM]
    )
    h_coarse = max(by_h)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, w in zip(axes, (1, 4), strict=True):
        for j, lam in enumerate(TD_FD_WAVELENGTHS_M):
            color = f"C{j}"
            ax.plot(
                speeds,
                grid.force_amplitude.sel(wavelength_m=lam, wheel=w)[:, 0],
                color=color,
                label=f"frequency domain, λ = {lam:g} m",
            )
            sub = df[(df.wavelength_m == lam) & (df.wheel == w)]
            ax.plot(
                sub.speed_kmh,
                sub.F_td_N,
                "o",
                color=color,
                mfc="none",
                ms=8,
                label=f"time domain, h = {h_default:g} m (default)" if j == 0 else None,
            )
            if h_coarse != h_default:
                d = by_h[h_coarse]
                sub = d[(d.wavelength_m == lam) & (d.wheel == w)]
                ax.plot(
                    sub.speed_kmh,
                    sub.F_td_N,
                    "x",
                    color=color,
                    label=f"time domain, h = {h_coarse:g} m" if j == 0 else None,
                )
        ax.set_xlabel("train speed V [km/h]")
        ax.set_title(f"wheel {w}, a = {TD_FD_AMPLITUDE_MM:g} mm", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("dynamic contact force amplitude |F| [N]")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(figdir / "verification_td_vs_fd.png", dpi=120)
    plt.close(fig)

    worst = df.loc[df.rel_diff.idxmax()]
    body = (
        f"Dynamic contact force amplitude of wheels 1 and 4 at a = {TD_FD_AMPLITUDE_MM:g} mm "
        "(linear regime: the dynamic penetration is a small fraction of the static "
        "(P₀/K_H)^⅔ ≈ 0.067 mm) from the time-domain solver `hsrdyna.simulate` (non-linear "
        "Hertz, Newmark, moving window) and from the frequency-domain steady state "
        "`hsrdyna.steady.linear_steady_state` (infinite rail, linearised Hertz, infinitely "
        "long irregularity). Time-domain amplitude: least-squares fit of c₀ + A cos Ωt + "
        "B sin Ωt to the contact force while every wheel is at least 20 m inside the rough "
        "zone and the leading wheel has not left it. Tolerance: 1 % on the amplitude; the "
        "phase difference (time domain minus frequency domain) is shown for information and "
        "checks the wheel phases and the sign conventions.\n\n"
        f"**Check, default solver settings** (overrides: {_describe(VERIFICATION_OVERRIDES)}; "
        f"fine elements h = {h_default:g} m, dt = {cfg.solver.time_step:g} s). Largest "
        f"difference {worst.rel_diff * 100:.3f} % (V = {worst.speed_kmh:g} km/h, λ = "
        f"{worst.wavelength_m:g} m, wheel {int(worst.wheel)}).\n\n"
        + _td_table(df)
        + "\n\n**Discretisation sensitivity** (information): the same 12 cases with other "
        "fine element sizes and time steps, everything else as above. When λ equals the "
        "element size the mesh-passing frequency V/h coincides with the excitation V/λ, and "
        "the variation of the FE rail's point flexibility along an element (section 1) adds "
        "a force at exactly the fitted frequency (with a = 0 the time-domain force still "
        "oscillates at V/h): the paper's 0.5 m elements fail this check at λ = 0.5 m. The "
        "difference shrinks as the mesh and the time step are refined, so it measures the "
        "time-domain discretisation error, not a disagreement of the two models.\n\n"
        + _table(
            [
                "fine element h [m]",
                "dt [s]",
                "max rel. diff.",
                "where",
                "max |phase diff.| [°]",
                f"max |phase diff.| at λ = {min(TD_FD_WAVELENGTHS_M):g} m [°]",
                "within 1 %",
            ],
            rows_h,
        )
        + "\n\n![time vs frequency domain](figures/verification_td_vs_fd.png)\n"
    )
    return _Section(title, body, ok)


# --------------------------------------------------------------------------------------------
# 6. tables produced by the study pipeline
_CSV_COLUMNS = [
    "speed_kmh",
    "wavelength_m",
    "amplitude_mm",
    "wheel",
    "daf_default",
    "daf_refined",
    "rel_diff",
    "tolerance",
]


def _section_csv(path: Path, title: str, what: str) -> _Section:
    import pandas as pd

    if not path.exists():
        return _Section(title, f"Not yet produced: `{path.as_posix()}` does not exist.\n", None)
    df = pd.read_csv(path)
    missing = [c for c in _CSV_COLUMNS if c not in df.columns]
    if missing:
        return _Section(
            title, f"`{path.as_posix()}` lacks the columns {missing}; cannot be checked.\n", False
        )
    passed = df["rel_diff"].abs() <= df["tolerance"]
    extra = [c for c in df.columns if c not in _CSV_COLUMNS]
    # further checks: a column "<p>_tolerance" bounds the other column(s) named "<p>_..."
    rules = []
    for tol in [c for c in extra if c.endswith("_tolerance")]:
        prefix = tol[: -len("tolerance")]
        for col in [c for c in extra if c.startswith(prefix) and c != tol]:
            passed = passed & (df[col].abs() <= df[tol])
            rules.append(f"|{col}| ≤ {tol}")

    def cell(v: Any) -> str:
        return f"{v:.2e}" if isinstance(v, float) else str(v)

    rows = [
        [
            f"{r.speed_kmh:g}",
            f"{r.wavelength_m:g}",
            f"{r.amplitude_mm:g}",
            int(r.wheel),
            f"{r.daf_default:.5f}",
            f"{r.daf_refined:.5f}",
            f"{r.rel_diff:.2e}",
            f"{r.tolerance:g}",
        ]
        + [cell(r[c]) for c in extra]
        + [_mark(bool(p))]
        for (_, r), p in zip(df.iterrows(), passed, strict=True)
    ]
    body = (
        f"{what} Read from `{path.as_posix()}`; check per row: "
        + ", ".join(["|rel_diff| ≤ tolerance", *rules])
        + ".\n\n"
        + _table(
            [
                "V [km/h]",
                "λ [m]",
                "a [mm]",
                "wheel",
                "DAF default",
                "DAF refined",
                "rel. diff.",
                "tolerance",
                *extra,
                "check",
            ],
            rows,
        )
        + "\n"
    )
    return _Section(title, body, bool(passed.all()))


# --------------------------------------------------------------------------------------------
def _with_extra(
    section: _Section,
    path: Path,
    intro: str,
    check: tuple[str, str] | None = None,
    counts: bool = True,
) -> _Section:
    """Append a further CSV table of the pipeline to a section (skipped if absent).

    ``check = (value, tolerance)`` adds a per-row ``|value| <= tolerance`` column; it decides
    the section's PASS/FAIL only when ``counts``, otherwise it is shown as information.
    """
    import pandas as pd

    if not path.exists():
        return section
    df = pd.read_csv(path)
    cols = list(df.columns)
    passed = None
    if check is not None and all(c in cols for c in check):
        passed = df[check[0]].abs() <= df[check[1]]

    def cell(v: Any) -> str:
        return f"{v:.4g}" if isinstance(v, float) else str(v)

    rows = []
    for i, (_, r) in enumerate(df.iterrows()):
        row = [cell(r[c]) for c in cols]
        if passed is not None:
            good = bool(passed.iloc[i])
            row.append(_mark(good) if counts else ("yes" if good else "**no**"))
        rows.append(row)
    header = cols + ([("check" if counts else "within tolerance")] if passed is not None else [])
    rule = ""
    if passed is not None:
        rule = f" {'Check' if counts else 'Shown'} per row: |{check[0]}| ≤ {check[1]}."
        if not counts:
            rule += " Information only: it does not decide this section's result."
    body = section.body + f"\n{intro} From `{path.as_posix()}`.{rule}\n\n"
    body += _table(header, rows) + "\n"
    ok = section.passed
    if passed is not None and counts:
        ok = bool(passed.all()) if ok is None else ok and bool(passed.all())
    return _Section(section.title, body, ok)


def write_report(
    outdir: str | Path = "docs", cfg: Config | None = None, time_domain: bool = True
) -> Path:
    """Regenerate ``<outdir>/verification.md`` and ``<outdir>/figures/verification_*.png``.

    Parameters
    ----------
    outdir : path
        Documentation directory; CSV inputs are read from ``<outdir>/data/``.
    cfg : Config, optional
        Configuration (default: the built-in defaults).
    time_domain : bool
        Run the time-domain comparison (section 5, about a minute on one core).

    Returns
    -------
    Path
        The report written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import hsrdyna

    if cfg is None:
        cfg = hsrdyna.load_config()
    outdir = Path(outdir)
    figdir = outdir / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    sections = [
        _section_winkler(cfg, figdir),
        _section_moving_load(cfg, figdir),
        _section_receptance(cfg),
        _section_vehicle(cfg),
        _section_td_fd(cfg, figdir, time_domain),
        _section_csv(
            outdir / "data" / "convergence_daf.csv",
            "6. DAF convergence in time step and mesh",
            "DAF with the default time step and mesh against a refined run.",
        ),
        _section_csv(
            outdir / "data" / "window_vs_fixed.csv",
            "7. Moving window vs fixed mesh",
            "DAF with the moving window (default) against one long fixed mesh (refined).",
        ),
    ]
    data = outdir / "data"
    if sections[5].passed is not None:
        sections[5] = _with_extra(
            sections[5],
            data / "convergence_ladder.csv",
            "**Convergence ladder** (information): DAF of wheels 1 and 4 for each time step "
            "and fine element size run.",
        )
    if sections[6].passed is not None:
        sections[6] = _with_extra(
            sections[6],
            data / "window_parameters.csv",
            "**Window parameters**: largest DAF change when one window parameter of the "
            "default run is varied (a shorter window or margin shows how much margin the "
            "default has; a longer one, and a halved re-injection interval, are "
            "refinements).",
            check=("max_daf_rel_diff", "tolerance"),
            counts=False,
        )
    summary = _table(
        ["section", "result"],
        [[s.title, "not yet produced" if s.passed is None else _mark(s.passed)] for s in sections],
    )
    hv = half_vehicle(cfg.vehicle, cfg.scenario.gravity)
    text = (
        "# hsrdyna verification report\n\n"
        "Generated by `hsrdyna verify --outdir "
        f"{outdir.as_posix()}` (module `hsrdyna.verification`, hsrdyna {hsrdyna.__version__}); "
        "do not edit by hand. Built-in default configuration (MODEL.md §8) unless a section "
        f"says otherwise; static wheel load P₀ = {hv.static_wheel_load:.1f} N.\n\n"
        "## Summary\n\n"
        + summary
        + "\n\n"
        + "\n".join(f"## {s.title}\n\n{s.body}" for s in sections)
    )
    path = outdir / "verification.md"
    path.write_text(text, encoding="utf-8")
    return path
