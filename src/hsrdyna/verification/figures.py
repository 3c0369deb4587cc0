"""Figures of the verification report, drawn from the check results of :mod:`.checks`.

Each function returns a :class:`matplotlib.figure.Figure` (no pyplot state);
:func:`hsrdyna.plot.save.save_figure` writes it.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from hsrdyna.units import m_per_s_to_kmh
from hsrdyna.verification.beam_checks import MovingLoadCheck, WinklerCheck
from hsrdyna.verification.solver_checks import TdFdCheck
from hsrdyna.verification.track_checks import TracksCheck

__all__ = [
    "winkler_figure",
    "moving_load_figure",
    "td_fd_figure",
    "tracks_p2_figure",
    "tracks_flat_figure",
]


def winkler_figure(check: WinklerCheck) -> Figure:
    """FE vs Winkler deflection lines (left) and the error vs element size (right)."""
    fig = Figure(figsize=(10, 4), layout="tight")
    ax1, ax2 = fig.subplots(1, 2)
    p, n = check.profile, check.nodes
    h0, hc = check.default_element_size, check.profile_element_size
    ax1.plot(p.x, p.winkler * 1e3, "k-", lw=2.5, alpha=0.4, label="Winkler (exact)")
    ax1.plot(p.x, p.fe * 1e3, "C1--", label=f"FE, h = {hc:g} m, load mid-element")
    ax1.plot(
        n.x,
        n.fe * 1e3,
        "o",
        color="C0",
        mfc="none",
        ms=4,
        label=f"FE nodes, h = {h0:g} m, load at a node",
    )
    ax1.set_xlabel("x - x_load [m]")
    ax1.set_ylabel("rail deflection w [mm]")
    ax1.set_title(
        f"P = {check.load / 1e3:g} kN, k = {check.foundation_stiffness:.3g} N/m², "
        f"EI = {check.bending_stiffness:.4g} N m²",
        fontsize=9,
    )
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    e = check.errors
    sizes = sorted(e.element_size.unique(), reverse=True)
    for where, style in (("node", "o-"), ("mid-element", "s--")):
        d = e[e.load_at == where]
        ax2.loglog(d.element_size, d.rel_error, style, label=f"load at {where}")
    hh = np.array(sizes)
    ax2.loglog(
        hh, check.error("mid-element", sizes[0]) * (hh / sizes[0]) ** 4, "k:", label="slope 4"
    )
    ax2.axhline(check.tolerance, color="r", lw=0.8, label="tolerance at the default h")
    ax2.set_xticks(sizes, [f"{h:g}" for h in sizes])
    ax2.minorticks_off()
    ax2.set_xlabel("element size h [m]")
    ax2.set_ylabel("max |w_FE - w| / |w(0)| [1]")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3, which="both")
    return fig


def moving_load_figure(check: MovingLoadCheck) -> Figure:
    """Damped deflection lines (left) and the peak deflection vs speed ratio (right)."""
    fig = Figure(figsize=(10, 4), layout="tight")
    ax1, ax2 = fig.subplots(1, 2)
    c, vcr = check.foundation_damping, check.critical_speed
    for alpha, d in check.profiles.groupby("speed_ratio", sort=False):
        ax1.plot(d.xi, d.w * 1e3, label=f"V/v_cr = {alpha:g}")
    ax1.set_xlabel("ξ = x − V t [m] (load at 0, moving to +ξ)")
    ax1.set_ylabel("rail deflection [mm]")
    ax1.set_title(f"damped (c = {c:.3g} N s/m²), P = {check.load / 1e3:g} kN", fontsize=9)
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    pk = check.peaks
    und = pk[pk.undamped.notna()]
    ax2.plot(pk.speed_ratio, pk.damped, label=f"damped, c = {c:.3g} N s/m² (residues)")
    ax2.plot(und.speed_ratio, und.undamped, "--", label="undamped (Frýba)")
    ax2.axvline(1.0, color="k", lw=0.8)
    ax2.set_ylim(0, 8)
    ax2.set_xlabel("V / v_cr [1]")
    ax2.set_ylabel("max |w| / static max |w| [1]")
    ax2.set_title(f"v_cr = {vcr:.1f} m/s = {m_per_s_to_kmh(vcr):.0f} km/h", fontsize=9)
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    return fig


def td_fd_figure(check: TdFdCheck, wheels: tuple[int, ...] = (1, 4)) -> Figure:
    """Force amplitude vs speed: frequency-domain curves and time-domain points per wheel.

    Points: the configured mesh (circles) and, if the table has it, the coarsest fine element
    size at the configured time step (crosses).
    """
    fig = Figure(figsize=(11, 4), layout="tight")
    axes = fig.subplots(1, len(wheels), sharey=True, squeeze=False)[0]
    t, curve = check.table, check.curve
    h0 = check.default_element_size
    default = check.default
    at_dt0 = t[np.isclose(t.time_step, check.default_time_step)]
    h_coarse = float(at_dt0.fine_element_size.max())
    coarse = at_dt0[np.isclose(at_dt0.fine_element_size, h_coarse)]
    for ax, w in zip(axes, wheels, strict=True):
        for j, lam in enumerate(sorted(t.wavelength_m.unique())):
            color = f"C{j}"
            cv = curve[(curve.wavelength_m == lam) & (curve.wheel == w)]
            ax.plot(cv.speed_kmh, cv.F_fd_N, color=color, label=f"frequency domain, λ = {lam:g} m")
            sub = default[(default.wavelength_m == lam) & (default.wheel == w)]
            ax.plot(
                sub.speed_kmh,
                sub.F_td_N,
                "o",
                color=color,
                mfc="none",
                ms=8,
                label=f"time domain, h = {h0:g} m (default)" if j == 0 else None,
            )
            if not np.isclose(h_coarse, h0):
                sub = coarse[(coarse.wavelength_m == lam) & (coarse.wheel == w)]
                ax.plot(
                    sub.speed_kmh,
                    sub.F_td_N,
                    "x",
                    color=color,
                    label=f"time domain, h = {h_coarse:g} m" if j == 0 else None,
                )
        ax.set_xlabel("train speed V [km/h]")
        ax.set_title(f"wheel {w}, a = {check.amplitude_mm:g} mm", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("dynamic contact force amplitude |F| [N]")
    axes[0].legend(fontsize=7)
    return fig


def tracks_p2_figure(check: TracksCheck) -> Figure:
    """Peak contact force on the dipped joints against the P2 formula, and their ratio."""
    df = check.dipped_joint
    fig = Figure(figsize=(10, 4), layout="tight")
    ax1, ax2 = fig.subplots(1, 2)
    first = df[df.half_length_m == df.half_length_m.iloc[0]]
    ax1.plot(
        first.speed_kmh,
        first.P2_formula_N / 1e3,
        "k--",
        lw=2,
        label="P2 formula (Jenkins et al. 1974)",
    )
    for i, (b, d) in enumerate(df.groupby("half_length_m", sort=True)):
        c = f"C{i}"
        ax1.plot(d.speed_kmh, d.peak_N / 1e3, "o-", color=c, label=f"hsrdyna peak, b = {b:g} m")
        ax2.plot(d.speed_kmh, d.ratio, "o-", color=c, label=f"b = {b:g} m")
        lost = d[d.contact_loss]
        if not lost.empty:
            ax1.plot(lost.speed_kmh, lost.peak_N / 1e3, "x", color="C3", ms=9)
    ax1.axhline(df.P0_N.iloc[0] / 1e3, color="0.6", lw=0.8)
    ax1.set_xlabel("speed [km/h]")
    ax1.set_ylabel("peak contact force, wheel 1 [kN]")
    ax1.set_title(
        f"dipped joint 2α = {2e3 * df.half_angle_rad.iloc[0]:g} mrad "
        "(x: contact lost after the peak)",
        fontsize=9,
    )
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.axhline(1.0, color="k", lw=0.8)
    ax2.set_xlabel("speed [km/h]")
    ax2.set_ylabel("simulated peak / P2 formula [1]")
    tm = check.track
    ax2.set_title(
        f"Kt = {tm.stiffness:.3g} N/m, Mt = {tm.mass:.3g} kg, Ct = {tm.damping:.3g} N s/m, "
        f"Mu = {tm.unsprung_mass:.4g} kg",
        fontsize=8,
    )
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    return fig


def tracks_flat_figure(check: TracksCheck) -> Figure:
    """Peak contact force of the flatted wheel against speed."""
    df = check.wheel_flat
    fig = Figure(figsize=(6.5, 4.2), layout="tight")
    ax = fig.subplots()
    ax.plot(df.speed_kmh, df.peak_N / 1e3, "o-", color="C0", label="peak contact force")
    lost = df[df.contact_loss]
    if not lost.empty:
        ax.plot(lost.speed_kmh, lost.peak_N / 1e3, "x", color="C3", ms=8, label="contact lost")
    ax.axhline(df.P0_N.iloc[0] / 1e3, color="0.6", lw=0.8, label="static load P0")
    v, f = check.flat_maximum
    ax.annotate(
        f"maximum {f / 1e3:.0f} kN at {v:g} km/h",
        (v, f / 1e3),
        xytext=(10, -25),
        textcoords="offset points",
        fontsize=8,
        arrowprops={"arrowstyle": "->"},
    )
    r0 = df.iloc[0]
    ax.set_title(
        f"wheel flat L = {r0.flat_length_m * 1e3:g} mm, depth {r0.flat_depth_m * 1e3:.2f} mm, "
        "perfect rail",
        fontsize=9,
    )
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("peak contact force of the flatted wheel [kN]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig
