"""The verification report: Markdown sections and figures from the check results.

:func:`gather` runs the closed-form checks of :mod:`.checks` and reads the tables of the
solver studies from a data folder into one :class:`VerificationData`; :func:`build_report`
turns it into Markdown, each section from its own named data; :func:`render_report` writes
the Markdown and the figures; :func:`write_report` does all of it for ``hsrdyna verify``.
Every table states its tolerance and PASS/FAIL. Nothing rendered is timed or random, so the
report changes only when the code, the configuration or the tables do.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hsrdyna.config.loader import Config
from hsrdyna.fileio import atomic_write
from hsrdyna.physics.vehicle import half_vehicle
from hsrdyna.units import m_per_s_to_kmh
from hsrdyna.verification import tables
from hsrdyna.verification.beam_checks import (
    MovingLoadCheck,
    ReceptanceCheck,
    WinklerCheck,
    moving_load_check,
    receptance_check,
    winkler_check,
)
from hsrdyna.verification.discrete import DISCRETE_FILES, DiscreteCheck, discrete_check
from hsrdyna.verification.discrete import DISCRETE_SLEEPER_PASSING as DISCRETE_SLEEPER_PASSING_NAME
from hsrdyna.verification.discrete import DISCRETE_WINDOW_VS_FIXED as DISCRETE_WINDOW_VS_FIXED_NAME
from hsrdyna.verification.solver_checks import (
    BoundCheck,
    ComparisonCheck,
    TdFdCheck,
    bound_check,
    comparison_check,
)
from hsrdyna.verification.track_checks import TracksCheck, tracks_check
from hsrdyna.verification.vehicle_checks import VehicleCheck, vehicle_check

__all__ = [
    "REPORT_NAME",
    "FIGURE_FILES",
    "Section",
    "VerificationData",
    "gather",
    "build_report",
    "render_report",
    "write_report",
    "winkler_section",
    "moving_load_section",
    "receptance_section",
    "vehicle_section",
    "td_fd_section",
    "convergence_section",
    "window_section",
    "tracks_section",
    "discrete_section",
    "markdown_table",
    "mark",
    "number",
]

#: file name of the report in the documentation folder
REPORT_NAME = "verification.md"
#: section -> file name of its figure under ``<docs>/figures/``
FIGURE_FILES: dict[str, str] = {
    "winkler": "verification_winkler_fe.png",
    "moving_load": "verification_moving_load.png",
    "td_fd": "verification_td_vs_fd.png",
    "tracks_p2": "verification_dipped_joint_p2.png",
    "tracks_flat": "verification_wheel_flat_speed.png",
}
#: the columns of the convergence ladder not shown in the report (wall times: not reproducible)
LADDER_HIDDEN = ("wall_s",)
#: what section 8 says about the P2 ratios (the numbers are in its table)
TRACKS_P2_EXPLANATION = (
    "With ramps of b = 6 m each side (the long ramps the formula assumes) the peak follows the "
    "formula within 1 to 2.5 % at every speed from 50 to 300 km/h. What is left is the formula's "
    "own simplification: it reduces the continuous beam to one mass-spring-damper (Kt, Mt, Ct are "
    "the first-order terms of the beam's point receptance at low frequency, while the P2 response "
    "near 50 Hz already sees its frequency dependence) and takes the contact as rigid (the Hertz "
    "spring is left out). With the shorter joint, b = 1 m, the ratio spreads more (0.96 to 1.18): "
    "the wheel reaches the joint still oscillating from the change of slope where the dip begins "
    "(x0 − b), b/V earlier, and that oscillation adds to or subtracts from the joint's response "
    "depending on b/V against the P2 period (about 21 ms): at 150 km/h b/V = 24 ms, about one "
    "period, and it subtracts; at 250 and 300 km/h b/V = 14 and 12 ms, about half a period, and it "
    "adds. The formula knows only the angle 2α, not b. Where the table says the wheel lost contact "
    "(b = 1 m, 250 and 300 km/h), it does so after the peak, where the dip ends (x0 + b) and the "
    "rail's slope turns back to zero: the loss does not make the peak. The low-passed peak (< 150 "
    "Hz) is close to the raw one: on the continuous foundation the V excites little above the P2 "
    "resonance (no separate P1 peak: the rail's effective mass is small and the V has no step)."
)
#: what section 8 says about the wheel flat against speed
TRACKS_FLAT_EXPLANATION = (
    "At low speed the wheel follows the flat: the force dips as the wheel descends and rises as it "
    "climbs back, a response of the wheel on the track's P2 spring (the time to cross the flat, "
    "L_f/V, is 9 ms at 20 km/h, close to half the P2 period; the slightly higher peak at 20 than at"
    " 30 km/h is probably that resonance). The rail, deflected statically by P0/Kt ≈ 0.48 mm — more"
    " than the flat's depth — springs up behind the unloading wheel, so contact holds up to about "
    "55 km/h. Faster, the wheel leaves the rail on the flat and re-impacts on its far side: the "
    "impact grows with speed as the flat's rising edge lifts the wheel faster (the climbing rate "
    "grows with V), and it falls again at high speed because the wheel has less time, about L_f/V, "
    "to fall into the flat (under P0 alone it would need about 4 ms to fall the flat's depth; it "
    "crosses the flat in 1.1 ms at 160 km/h). The two effects make the maximum; its speed depends "
    "on the flat (length, depth), the unsprung mass and the track."
)


def number(x: float) -> str:
    """A tolerance or setting as written by hand: ``1e-6``, ``0.01``, ``150``."""
    return re.sub(r"e([+-])0*(\d)", r"e\1\2", f"{x:g}")


def mark(ok: bool) -> str:
    """``PASS`` or a bold ``FAIL``."""
    return "PASS" if ok else "**FAIL**"


def markdown_table(header: Sequence[Any], rows: Sequence[Sequence[Any]]) -> str:
    """A Markdown table; a literal ``|`` in a cell (as in ``|F|``) is escaped."""

    def line(cells: Sequence[Any]) -> str:
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    return "\n".join([line(header), "|" + "---|" * len(header), *(line(r) for r in rows)])


@dataclass(frozen=True)
class Section:
    """One section of the report.

    Attributes
    ----------
    title : str
        Heading, with its number.
    body : str
        Markdown.
    passed : bool or None
        None: not produced.
    """

    title: str
    body: str
    passed: bool | None


@dataclass(frozen=True, eq=False)
class VerificationData:
    """Everything the report shows, by name.

    Attributes
    ----------
    winkler, moving_load, receptance, vehicle : check results
        The closed-form checks.
    td_fd : TdFdCheck or None
        Time domain vs frequency domain; None when not produced (``td_fd_note`` says why).
    convergence, window : ComparisonCheck or None
        The DAF convergence and window-vs-fixed tables; None when the file is absent.
    ladder : DataFrame or None
        The convergence ladder (information).
    window_parameters : BoundCheck or None
        The window-parameter table (information).
    paths : mapping
        Table file name (:mod:`.tables`) -> the path shown in the report.
    static_wheel_load : float
        P0 [N].
    tracks : TracksCheck or None
        The real-track kinds (section 8); None when its convergence table is absent.
    """

    winkler: WinklerCheck
    moving_load: MovingLoadCheck
    receptance: ReceptanceCheck
    vehicle: VehicleCheck
    td_fd: TdFdCheck | None
    td_fd_note: str
    convergence: ComparisonCheck | None
    ladder: pd.DataFrame | None
    window: ComparisonCheck | None
    window_parameters: BoundCheck | None
    paths: Mapping[str, str]
    static_wheel_load: float
    tracks: TracksCheck | None = None
    discrete: DiscreteCheck | None = None


def gather(
    cfg: Config,
    paths: Mapping[str, str | Path],
    td_fd: TdFdCheck | None = None,
    td_fd_note: str = "Not produced in this run (`--no-time-domain`).",
) -> VerificationData:
    """Run the closed-form checks and read the study tables.

    Parameters
    ----------
    cfg : Config
        The configuration checked.
    paths : mapping
        Table name (:data:`.tables.DATA_FILES`) -> its path; a table not given, or whose
        file does not exist, is shown as not yet produced.
    td_fd : TdFdCheck, optional
        The time-domain check, if produced.
    td_fd_note : str
        What section 5 says when ``td_fd`` is None.
    """
    shown = {name: Path(paths.get(name, name)).as_posix() for name in tables.DATA_FILES}

    def read(name: str) -> pd.DataFrame | None:
        path = paths.get(name)
        return tables.read_table(path) if path is not None and Path(path).exists() else None

    conv, ladder = read(tables.CONVERGENCE_DAF), read(tables.CONVERGENCE_LADDER)
    win, params = read(tables.WINDOW_VS_FIXED), read(tables.WINDOW_PARAMETERS)
    tracks_conv = read(tables.TRACKS_CONVERGENCE)
    tracks = (
        None
        if tracks_conv is None
        else tracks_check(
            cfg, tracks_conv, read(tables.TRACKS_DIPPED_JOINT), read(tables.TRACKS_WHEEL_FLAT)
        )
    )
    return VerificationData(
        winkler=winkler_check(cfg),
        moving_load=moving_load_check(cfg),
        receptance=receptance_check(cfg),
        vehicle=vehicle_check(cfg),
        td_fd=td_fd,
        td_fd_note=td_fd_note,
        convergence=None if conv is None else comparison_check(conv),
        ladder=ladder,
        window=None if win is None else comparison_check(win),
        window_parameters=(
            None
            if params is None
            else bound_check(params, "max_daf_rel_diff", "tolerance", decides=False)
        ),
        paths=shown,
        static_wheel_load=half_vehicle(cfg.vehicle, cfg.scenario.gravity).static_wheel_load,
        tracks=tracks,
        discrete=discrete_check(cfg, paths),
    )


# --------------------------------------------------------------------------------------------
# sections
def winkler_section(check: WinklerCheck, figure: str) -> Section:
    """Section 1 from :func:`.checks.winkler_check`; ``figure`` is the image path."""
    rows = []
    for r in check.errors.itertuples():
        rows.append(
            [
                r.load_at,
                f"{r.element_size:g}",
                f"{r.rel_error:.3e}",
                "" if pd.isna(r.order) else f"{r.order:.2f}",
                f"≤ {check.tolerance:g}: {mark(bool(r.passed))}" if r.checked else "",
            ]
        )
    lo, hi = check.order_bounds
    mid, pm = (lo + hi) / 2, (hi - lo) / 2
    sizes = sorted(check.errors.element_size.unique())
    body = (
        f"Static deflection of the rail FE model (60 m uniform mesh, free ends, Hermite cubics, "
        f"consistent Winkler foundation) under P = {check.load / 1e3:g} kN against the closed "
        f"form of the beam on a Winkler foundation (`hsrdyna.steady.analytic.winkler_deflection`), "
        f"β = {check.beta:.4f} 1/m. Error = max over |x − x_load| ≤ 8 m of |w_FE − w| / "
        f"|w(0)|, the FE deflection interpolated with the element shape functions. Tolerance: "
        f"{check.tolerance * 100:g} % at the default fine element size "
        f"h = {check.default_element_size:g} m; observed order between the two finest meshes "
        f"within {mid:g} ± {pm:g} for a load at a node (cubic elements; a load inside an "
        f"element puts its shear jump inside the element and converges at about third "
        f"order).\n\n"
        + markdown_table(["load at", "h [m]", "rel. error", "order", "check"], rows)
        + f"\n\nObserved order (load at a node, h = {sizes[1]:g} → {sizes[0]:g} m): "
        f"{check.observed_order:.2f} ({mid:g} ± {pm:g}): {mark(check.order_passed)}.\n\n"
        "A load between nodes is the worse case: at h = 0.5 m the deflection under it is off "
        f"by {check.error('mid-element', 0.5) * 100:.2f} % against "
        f"{check.error('node', 0.5) * 100:.2f} % under a load at a node, so the rail's point "
        "flexibility seen by a rolling wheel varies along each element and excites it at the "
        "mesh-passing frequency V/h (section 5).\n\n"
        f"![FE vs Winkler]({figure})\n"
    )
    return Section("1. Static rail deflection: finite elements vs Winkler", body, check.passed)


def moving_load_section(check: MovingLoadCheck, figure: str) -> Section:
    """Section 2 from :func:`.checks.moving_load_check`."""
    c = check
    vcr_kmh = m_per_s_to_kmh(c.critical_speed)
    rows_a = [
        [
            f"{r.speed_ratio:.3g}",
            f"{r.speed_kmh:.0f}",
            f"{r.w0 * 1e3:.5f}",
            f"{r.rel_error:.1e}",
            mark(bool(r.passed)),
        ]
        for r in c.undamped.itertuples()
    ]
    rows_b = [
        [
            f"{r.speed_ratio:g}",
            f"{r.speed_kmh:.0f}",
            f"{r.max_abs_w * 1e3:.5f}",
            f"{r.rel_diff:.1e}",
            mark(bool(r.passed)),
        ]
        for r in c.damped.itertuples()
    ]
    refused = " and ".join(f"{a:.1f}" for a in c.refused.speed_ratio)
    body = (
        f"Constant load P = {c.load / 1e3:g} kN moving on the infinite rail "
        f"(EI = {c.bending_stiffness:.4g} N m², m = {c.mass_per_length:g} kg/m, "
        f"k = {c.foundation_stiffness:.3g} N/m², c = {c.foundation_damping:.3g} N s/m²); "
        f"critical speed v_cr = (4kEI/m²)^¼ = {c.critical_speed:.2f} m/s = {vcr_kmh:.0f} km/h, "
        f"far above the study's {c.max_study_speed_kmh:g} km/h. Errors are max over "
        f"|ξ| ≤ 8 m, relative to max |w|.\n\n"
        "**(a) Undamped: residue solution vs Frýba's closed form** "
        "`w = −(Pβ/2k)(1−α²)^−½ e^{−p|ξ|}(cos qξ + (p/q) sin q|ξ|)`, "
        "p = β√(1−α²), q = β√(1+α²), α = V/v_cr. "
        f"Tolerance {number(c.undamped_tolerance)} (both closed forms).\n\n"
        + markdown_table(["V/v_cr", "V [km/h]", "w(0) [mm]", "rel. error", "check"], rows_a)
        + f"\n\nUndamped at V/v_cr = {refused} (no decaying steady state): refused with "
        f"ValueError: {mark(bool(c.refused.refused.all()))}.\n\n"
        "**(b) Damped: residue solution vs numerical Fourier integral** (section 3 for its "
        "convergence), including the critical speed and above it (with c > 0 the roots keep "
        f"their 2 + 2 split). Tolerance {number(c.damped_tolerance)}.\n\n"
        + markdown_table(["V/v_cr", "V [km/h]", "max |W| [mm]", "rel. diff.", "check"], rows_b)
        + f"\n\n**(c) Critical-speed formula** vs the minimum over κ of the free-wave phase "
        f"velocity √((EIκ⁴ + k)/(mκ²)) on a grid of 5e-6 (k/EI)^¼: "
        f"{c.phase_velocity_min:.6f} m/s vs {c.critical_speed:.6f} m/s, rel. diff. "
        f"{c.critical_rel_diff:.1e} (tolerance {number(c.critical_tolerance)}): "
        f"{mark(c.critical_passed)}.\n\n"
        f"![moving load]({figure})\n"
    )
    return Section("2. Constant moving load: residues vs Frýba, critical speed", body, c.passed)


def receptance_section(check: ReceptanceCheck) -> Section:
    """Section 3 from :func:`.checks.receptance_check`."""
    rows = []
    for r in check.levels.itertuples():
        first = r.level == 0
        rows.append(
            [
                f"{r.speed_kmh:g}" if first else "",
                f"{r.frequency_Hz:.1f}" if first else "",
                f"{r.cutoff:g}",
                f"{r.resolution:g}",
                "–" if pd.isna(r.rel_change) else f"{r.rel_change:.1e}",
                f"{r.rel_diff_residue:.1e}",
                mark(bool(r.passed)) if r.final else "",
            ]
        )
    rows0 = [
        [
            f"{r.speed_kmh:g}",
            f"{r.undamped_vs_fryba:.1e}",
            f"{r.damped_continuity:.1e}",
            mark(bool(r.passed)),
        ]
        for r in check.zero_limit.itertuples()
    ]
    eps = number(check.omega_eps)
    body = (
        "The moving harmonic-load receptance W(ξ; Ω) used by the frequency-domain solution "
        "(`hsrdyna.steady.analytic.moving_load_deflection`, residues of the Fourier integral) against "
        "`moving_load_deflection_fourier`, a composite 8-point Gauss–Legendre integral over "
        "|κ| ≤ cutoff·β with panels of min(β, 2π/max|ξ|)/resolution. Each level doubles both "
        "parameters; *change* is max|W_level − W_previous| / max|W|, |ξ| ≤ 10 m. The error "
        "falls as cutoff⁻³ (the κ⁻⁴ tail). Tolerance: the last change and the difference to "
        f"the residue solution both ≤ {number(check.tolerance)}.\n\n"
        + markdown_table(
            ["V [km/h]", "f [Hz]", "cutoff", "resolution", "change", "diff. to residues", "check"],
            rows,
        )
        + "\n\n**Ω = 0 limit.** Undamped: the receptance at Ω = 0 equals Frýba's constant "
        f"moving-load solution (tolerance {number(check.zero_tolerance)}). Damped: W(Ω = {eps} "
        f"rad/s) − W(0), relative (tolerance {number(check.continuity_tolerance)}; the receptance "
        "is smooth in Ω).\n\n"
        + markdown_table(
            ["V [km/h]", "undamped vs Frýba", f"damped, Ω = {eps} vs 0", "check"], rows0
        )
        + "\n"
    )
    return Section("3. Moving harmonic-load receptance: Ω → 0 and convergence", body, check.passed)


def vehicle_section(check: VehicleCheck) -> Section:
    """Section 4 from :func:`.checks.vehicle_check`."""
    rows = [
        [r.mode, f"{r.code_Hz:.6f}", f"{r.hand_Hz:.6f}", f"{r.rel_diff:.1e}", mark(r.passed)]
        for r in check.modes.itertuples()
    ]
    body = (
        "`hsrdyna.physics.vehicle.eigenfrequencies_rigid_rail` (generalised eigenproblem of the 6 sprung "
        "DOFs of the assembled half vehicle) against a hand derivation "
        "(`hsrdyna.verification.hand_eigenfrequencies`): with the wheels fixed the symmetric "
        "car splits into bounce (car + both bogies in phase, 2×2), pitch (car pitch + bogies in "
        "antiphase, 2×2) and bogie pitch ω² = 2k₁L_t²/J_t', with half-model values "
        "k₁ = K_s1/2, k₂ = K_s2/2, masses and inertias halved. Tolerance "
        f"{number(check.tolerance)} relative.\n\n"
        + markdown_table(["mode", "code [Hz]", "hand [Hz]", "rel. diff.", "check"], rows)
        + "\n"
    )
    return Section("4. Vehicle eigenfrequencies on rigid supports", body, check.passed)


def _describe(overrides: Mapping[str, Any]) -> str:
    return ", ".join(f"`{k}={v}`" for k, v in overrides.items()) or "none"


def td_fd_section(check: TdFdCheck | None, figure: str, note: str = "") -> Section:
    """Section 5 from :func:`.checks.td_fd_check`; ``note`` when ``check`` is None."""
    title = "5. Time domain vs frequency domain, small amplitude"
    if check is None:
        return Section(title, f"{note}\n", None)
    d = check.default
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
            mark(bool(r["pass"])),
        ]
        for _, r in d.iterrows()
    ]
    rows_h = [
        [
            f"{s.fine_element_size:g}",
            f"{s.time_step:g}" + (" (default)" if s.default else ""),
            f"{s.max_rel_diff * 100:.3f} %",
            f"{s.worst_speed_kmh:g} km/h, λ = {s.worst_wavelength_m:g} m, wheel {s.worst_wheel}",
            f"{s.max_abs_phase_deg:.2f}",
            f"{s.max_abs_phase_short_deg:.2f}",
            f"{s.n_within}/{s.n}",
        ]
        for s in check.sensitivity().itertuples()
    ]
    worst = d.loc[d.rel_diff.idxmax()]
    n_cases = len(d.groupby(["speed_kmh", "wavelength_m"]))
    lam_short = check.table.wavelength_m.min()
    tol = f"{check.tolerance * 100:g} %"
    body = (
        f"Dynamic contact force amplitude of wheels "
        f"{' and '.join(str(w) for w in sorted(d.wheel.unique()))} at "
        f"a = {check.amplitude_mm:g} mm (linear regime: the dynamic penetration is a small "
        "fraction of the static (P₀/K_H)^⅔ ≈ 0.067 mm) from the time-domain solver "
        "`hsrdyna.simulate` (non-linear Hertz, Newmark, moving window) and from the "
        "frequency-domain steady state `hsrdyna.steady.coupled.linear_steady_state` (infinite rail, "
        "linearised Hertz, infinitely long irregularity). Time-domain amplitude: least-squares "
        "fit of c₀ + A cos Ωt + B sin Ωt to the contact force while every wheel is at least "
        "20 m inside the rough zone and the leading wheel has not left it. Tolerance: "
        f"{tol} on the amplitude; the phase difference (time domain minus frequency domain) "
        "is shown for information and checks the wheel phases and the sign conventions.\n\n"
        f"**Check, default solver settings** (overrides: {_describe(check.overrides)}; "
        f"fine elements h = {check.default_element_size:g} m, dt = "
        f"{check.default_time_step:g} s). Largest difference {worst.rel_diff * 100:.3f} % "
        f"(V = {worst.speed_kmh:g} km/h, λ = {worst.wavelength_m:g} m, wheel "
        f"{int(worst.wheel)}).\n\n"
        + markdown_table(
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
                f"check ({tol})",
            ],
            rows,
        )
        + f"\n\n**Discretisation sensitivity** (information): the same {n_cases} cases with "
        "other fine element sizes and time steps, everything else as above. When λ equals the "
        "element size the mesh-passing frequency V/h coincides with the excitation V/λ, and "
        "the variation of the FE rail's point flexibility along an element (section 1) adds "
        "a force at exactly the fitted frequency (with a = 0 the time-domain force still "
        "oscillates at V/h): the paper's 0.5 m elements fail this check at λ = 0.5 m. The "
        "difference shrinks as the mesh and the time step are refined, so it measures the "
        "time-domain discretisation error, not a disagreement of the two models.\n\n"
        + markdown_table(
            [
                "fine element h [m]",
                "dt [s]",
                "max rel. diff.",
                "where",
                "max |phase diff.| [°]",
                f"max |phase diff.| at λ = {lam_short:g} m [°]",
                f"within {tol}",
            ],
            rows_h,
        )
        + f"\n\n![time vs frequency domain]({figure})\n"
    )
    return Section(title, body, check.passed)


def _comparison_body(check: ComparisonCheck, path: str, what: str) -> str:
    if check.missing_columns:
        return f"`{path}` lacks the columns {list(check.missing_columns)}; cannot be checked.\n"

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
        + [cell(r[c]) for c in check.extra_columns]
        + [mark(p)]
        for (_, r), p in zip(check.table.iterrows(), check.row_passed, strict=True)
    ]
    rules = ", ".join(f"|{col}| ≤ {tol}" for col, tol in check.bounds)
    return (
        f"{what} Read from `{path}`; check per row: {rules}.\n\n"
        + markdown_table(
            [
                "V [km/h]",
                "λ [m]",
                "a [mm]",
                "wheel",
                "DAF default",
                "DAF refined",
                "rel. diff.",
                "tolerance",
                *check.extra_columns,
                "check",
            ],
            rows,
        )
        + "\n"
    )


def _info_table(
    df: pd.DataFrame, path: str, intro: str, bound: BoundCheck | None = None, hidden=()
) -> str:
    cols = [c for c in df.columns if c not in hidden]

    def cell(v: Any) -> str:
        return f"{v:.4g}" if isinstance(v, float) else str(v)

    checked = bound is not None and bound.row_passed is not None
    rows = []
    for i, (_, r) in enumerate(df.iterrows()):
        row = [cell(r[c]) for c in cols]
        if checked:
            good = bound.row_passed[i]
            row.append(mark(good) if bound.decides else ("yes" if good else "**no**"))
        rows.append(row)
    header = cols + (["check" if bound.decides else "within tolerance"] if checked else [])
    rule = ""
    if checked:
        verb = "Check" if bound.decides else "Shown"
        rule = f" {verb} per row: |{bound.value}| ≤ {bound.tolerance}."
        if not bound.decides:
            rule += " Information only: it does not decide this section's result."
    return f"\n{intro} From `{path}`.{rule}\n\n" + markdown_table(header, rows) + "\n"


def _missing(path: str) -> str:
    return f"Not yet produced: `{path}` does not exist.\n"


def convergence_section(
    check: ComparisonCheck | None,
    ladder: pd.DataFrame | None,
    paths: Mapping[str, str],
) -> Section:
    """Section 6 from the tables :data:`.tables.CONVERGENCE_DAF` and ``CONVERGENCE_LADDER``."""
    title = "6. DAF convergence in time step and mesh"
    path = paths[tables.CONVERGENCE_DAF]
    if check is None:
        return Section(title, _missing(path), None)
    body = _comparison_body(
        check, path, "DAF with the default time step and mesh against a refined run."
    )
    if ladder is not None and not check.missing_columns:
        body += _info_table(
            ladder,
            paths[tables.CONVERGENCE_LADDER],
            "**Convergence ladder** (information): DAF of wheels 1 and 4 for each time step "
            "and fine element size run (the file also holds each run's wall time, not shown: "
            "it is not reproducible).",
            hidden=LADDER_HIDDEN,
        )
    return Section(title, body, check.passed)


def window_section(
    check: ComparisonCheck | None,
    parameters: BoundCheck | None,
    paths: Mapping[str, str],
) -> Section:
    """Section 7 from the tables :data:`.tables.WINDOW_VS_FIXED` and ``WINDOW_PARAMETERS``."""
    title = "7. Moving window vs fixed mesh"
    path = paths[tables.WINDOW_VS_FIXED]
    if check is None:
        return Section(title, _missing(path), None)
    body = _comparison_body(
        check,
        path,
        "DAF with the moving window (default) against one long fixed mesh (refined).",
    )
    passed = check.passed
    if parameters is not None and not check.missing_columns:
        body += _info_table(
            parameters.table,
            paths[tables.WINDOW_PARAMETERS],
            "**Window parameters**: largest DAF change when one window parameter of the "
            "default run is varied (a shorter window or margin shows how much margin the "
            "default has; a longer one, and a halved re-injection interval, are "
            "refinements).",
            bound=parameters,
        )
        if parameters.decides and parameters.passed is not None:
            passed = passed and parameters.passed
    return Section(title, body, passed)


def tracks_section(
    check: TracksCheck | None, paths: Mapping[str, str], figures: Mapping[str, str]
) -> Section:
    """Section 8 from the tables :data:`.tables.TRACKS_CONVERGENCE`, ``TRACKS_DIPPED_JOINT``
    and ``TRACKS_WHEEL_FLAT`` (:mod:`hsrdyna.verification.track_studies`)."""
    title = "8. Real-track kinds: random profile, dipped joint, wheel flat"
    path = paths[tables.TRACKS_CONVERGENCE]
    if check is None:
        return Section(title, _missing(path), None)
    conv = check.convergence
    body = (
        "The irregularity kinds beyond the sinusoid (`irregularity.kind: random`, "
        "`irregularity.defects`, `irregularity.wheel_flats`; docs/model.md §4). "
        "Command: `snakemake --cores 2 verification` (rule `verification_tracks`).\n\n"
        "**Convergence** (decides): the DAF of every wheel at the default time step and mesh "
        "against a run with dt/4 and h/2, for a 30 m German-high random zone at 300 km/h, the "
        "dipped joint below at 200 km/h and the wheel flat below at 100 km/h. "
    )
    if conv.missing_columns:
        body += _comparison_body(conv, path, "")
    else:
        rows = [
            [
                r.case,
                f"{r.speed_kmh:g}",
                int(r.wheel),
                f"{r.daf_default:.5f}",
                f"{r.daf_refined:.5f}",
                f"{r.rel_diff:.2e}",
                f"{r.tolerance:g}",
                mark(p),
            ]
            for (_, r), p in zip(conv.table.iterrows(), conv.row_passed, strict=True)
        ]
        body += (
            f"Read from `{path}`; check per row: |rel_diff| ≤ tolerance.\n\n"
            + markdown_table(
                [
                    "case",
                    "V [km/h]",
                    "wheel",
                    "DAF default",
                    "DAF dt/4, h/2",
                    "rel. diff.",
                    "tolerance",
                    "check",
                ],
                rows,
            )
            + "\n"
        )
    tm = check.track
    dj = check.dipped_joint
    body += (
        "\n**Dipped joint vs the British Rail P2 formula** (information: the formula is an "
        "approximation). Jenkins et al. (1974): P2 = P0 + 2α V sqrt(Mu/(Mu+Mt)) "
        "(1 − π Ct/(4 sqrt(Kt (Mu+Mt)))) sqrt(Kt Mu), with 2α the total change of slope at "
        "the joint. The track is mapped to one mass-spring-damper per wheel and rail from the "
        "point dynamic stiffness of the infinite beam on the Kelvin foundation, "
        "D(ω) = 8EIλ³, λ⁴ = (k + iωc − mω²)/(4EI), to first order in ω: "
        f"Kt = 2k/β = {tm.stiffness:.4g} N/m, Mt = 3m/(2β) = {tm.mass:.4g} kg, "
        f"Ct = 3c/(2β) = {tm.damping:.4g} N s/m (β = {tm.beta:.4g} 1/m); Mu = half a "
        f"wheelset = {tm.unsprung_mass:.6g} kg. P2 resonance "
        f"{tm.p2_frequency:.3g} Hz, damping ratio {tm.p2_damping_ratio:.3g}.\n"
    )
    if dj is None:
        body += "\n" + _missing(paths[tables.TRACKS_DIPPED_JOINT])
    else:
        r0 = dj.iloc[0]
        lengths = ", ".join(f"{b:g}" for b in sorted(dj.half_length_m.unique()))
        rows = [
            [
                f"{r.half_length_m:g}",
                f"{r.speed_kmh:g}",
                f"{r.P2_formula_N / 1e3:.2f}",
                f"{r.peak_N / 1e3:.2f}",
                f"{r.peak_lowpass_N / 1e3:.2f}",
                f"{r.ratio:.3f}",
                f"{r.ratio_lowpass:.3f}",
                "yes" if r.contact_loss else "no",
            ]
            for _, r in dj.iterrows()
        ]
        body += (
            f"\nDipped joints: half angle α = {r0.half_angle_rad:g} rad (2α = "
            f"{2 * r0.half_angle_rad * 1e3:g} mrad), half length b = {lengths} m (depth αb), "
            f"at x0 = 20 m on an otherwise perfect rail (`irregularity.kind: none`); wheel 1. "
            f"From `{paths[tables.TRACKS_DIPPED_JOINT]}`.\n\n"
            + markdown_table(
                [
                    "b [m]",
                    "V [km/h]",
                    "P2 formula [kN]",
                    "peak [kN]",
                    "peak < 150 Hz [kN]",
                    "peak / P2",
                    "(< 150 Hz) / P2",
                    "contact lost",
                ],
                rows,
            )
            + "\n\n"
            + TRACKS_P2_EXPLANATION
            + f"\n\n![P2 comparison]({figures['tracks_p2']})\n"
        )
    wf = check.wheel_flat
    if wf is None:
        body += "\n" + _missing(paths[tables.TRACKS_WHEEL_FLAT])
    else:
        v_max, f_max = check.flat_maximum
        r0 = wf.iloc[0]
        rows = [
            [
                f"{r.speed_kmh:g}",
                f"{r.peak_N / 1e3:.2f}",
                f"{r.daf:.3f}",
                f"{r.min_N / 1e3:.2f}",
                f"{100 * r.contact_loss_fraction:.2f}",
            ]
            for _, r in wf.iterrows()
        ]
        body += (
            f"\n**Wheel flat against speed** (information). A rounded flat of length "
            f"{r0.flat_length_m * 1e3:g} mm (depth L²/(16R) = {r0.flat_depth_m * 1e3:.3g} mm) "
            f"on wheel 1, perfect rail, dt = 2.5e-5 s and fine elements 0.125 m (resolved up "
            f"to 300 km/h, docs/limits.md). From `{paths[tables.TRACKS_WHEEL_FLAT]}`. The "
            f"largest peak is {f_max / 1e3:.1f} kN at {v_max:g} km/h.\n\n"
            + markdown_table(
                ["V [km/h]", "peak [kN]", "DAF", "min force [kN]", "loss [% of steps]"], rows
            )
            + "\n\n"
            + TRACKS_FLAT_EXPLANATION
            + f"\n\n![wheel flat vs speed]({figures['tracks_flat']})\n"
        )
    return Section(title, body, check.passed)


def _frame(df: pd.DataFrame, columns: Sequence[str]) -> str:
    rows = [[number(v) if isinstance(v, float) else v for v in r] for r in
            df[list(columns)].itertuples(index=False)]  # fmt: skip
    rows = [[mark(bool(x)) if isinstance(x, bool | np.bool_) else x for x in r] for r in rows]
    return markdown_table(list(columns), rows) + "\n"


def discrete_section(check: DiscreteCheck) -> Section:
    """Section 9 from :func:`.discrete.discrete_check`: the track on discrete supports
    (config/examples/discrete_track.yaml's mesh and window) and track sections."""
    title = "9. Discrete track: supports, window and sections"
    body = (
        "The rail on rail pads, sleepers, ballast and subgrade at every sleeper "
        "(`track.support: discrete`, the `track.sleepers` defaults, fine elements of 0.3 m, "
        "window shifts of 1.2 m; docs/model.md §3a).\n\n"
        "**Pinned-pinned frequency** on rigid supports (pads of 1e13 N/m on rigid ground), FE "
        "eigenfrequency nearest to (π / (2 s²)) sqrt(EI / m), at the fine element size and "
        "finer:\n\n"
        + _frame(check.pinned_pinned, ["fine_element_size", "elements_per_bay", "f_fe_hz",
                                       "f_closed_form_hz", "rel_diff", "tolerance", "passed"])
        + "\n**Continuous limit**: static deflection under a point load with k_series / s "
        "fixed (pad, ballast and subgrade scaled with the spacing) against Winkler's "
        "closed form with k = k_series / s:\n\n"
        + _frame(check.continuous_limit, ["spacing", "load", "w_discrete_m", "w_winkler_m",
                                          "rel_diff", "tolerance", "passed"])
        + "\n**Track sections**: a static point load at a 1:4 stiffness step on the window's "
        "graded mesh against a long fixed mesh, and 12 m to either side against uniform "
        "track of that side (largest difference of three deflections, relative):\n\n"
        + _frame(check.section_step, ["check", "w_m", "w_reference_m", "rel_diff",
                                      "tolerance", "passed"])
    )  # fmt: skip
    path = check.paths[DISCRETE_SLEEPER_PASSING_NAME]
    body += (
        "\n**Smooth rail at V**: the spectrum of the contact force (wheel 1, whole sleeper "
        "periods of the second half of the run) peaks at V / s; the amplitude of that "
        f"harmonic at dt/4 and h/2 against the default (`{path}`):\n\n"
    )
    if check.sleeper_passing is None:
        body += _missing(path)
    else:
        body += _frame(check.sleeper_passing, ["variant", "speed_kmh", "peak_hz",
                                               "v_over_s_hz", "amplitude_n", "rel_diff",
                                               "tolerance", "passed"])  # fmt: skip
    path = check.paths[DISCRETE_WINDOW_VS_FIXED_NAME]
    body += "\n**Moving window vs long fixed mesh on discrete track**:\n\n"
    if check.window is None:
        body += _missing(path)
    else:
        body += _comparison_body(
            check.window, path,
            "DAF with the moving window (default) against one long fixed mesh (refined), "
            "discrete track.",
        )  # fmt: skip
    return Section(title, body, check.passed)


# --------------------------------------------------------------------------------------------
def build_report(
    data: VerificationData,
    generator: str,
    version: str,
    config_note: str = "Built-in default configuration",
    figures: Mapping[str, str] | None = None,
) -> str:
    """The report's Markdown.

    Parameters
    ----------
    data : VerificationData
        What to show.
    generator : str
        The command that generates the report (shown in its header).
    version : str
        hsrdyna's version.
    config_note : str
        Which configuration the checks ran with.
    figures : mapping, optional
        Section name (:data:`FIGURE_FILES` keys) -> image path relative to the report.
    """
    fig = figures or {k: f"figures/{v}" for k, v in FIGURE_FILES.items()}
    sections = [
        winkler_section(data.winkler, fig["winkler"]),
        moving_load_section(data.moving_load, fig["moving_load"]),
        receptance_section(data.receptance),
        vehicle_section(data.vehicle),
        td_fd_section(data.td_fd, fig["td_fd"], data.td_fd_note),
        convergence_section(data.convergence, data.ladder, data.paths),
        window_section(data.window, data.window_parameters, data.paths),
        tracks_section(data.tracks, data.paths, fig),
    ]
    if data.discrete is not None:
        sections.append(discrete_section(data.discrete))
    summary = markdown_table(
        ["section", "result"],
        [[s.title, "not yet produced" if s.passed is None else mark(s.passed)] for s in sections],
    )
    return (
        "# hsrdyna verification report\n\n"
        f"Generated by `{generator}` (module `hsrdyna.verification`, hsrdyna {version}); "
        f"do not edit by hand. {config_note} unless a section says otherwise; static wheel "
        f"load P₀ = {data.static_wheel_load:.1f} N.\n\n"
        "## Summary\n\n"
        + summary
        + "\n\n"
        + "\n".join(f"## {s.title}\n\n{s.body}" for s in sections)
    )


def render_report(
    data: VerificationData,
    outdir: str | Path,
    generator: str,
    config_note: str = "Built-in default configuration",
) -> Path:
    """Write ``<outdir>/verification.md`` and its figures under ``<outdir>/figures/``.

    The time-domain figure is drawn only when ``data.td_fd`` is present. Returns the report.
    """
    from hsrdyna import __version__
    from hsrdyna.verification.figures import (
        moving_load_figure,
        save_png,
        td_fd_figure,
        tracks_flat_figure,
        tracks_p2_figure,
        winkler_figure,
    )

    outdir = Path(outdir)
    figdir = outdir / "figures"
    save_png(winkler_figure(data.winkler), figdir / FIGURE_FILES["winkler"])
    save_png(moving_load_figure(data.moving_load), figdir / FIGURE_FILES["moving_load"])
    if data.td_fd is not None:
        save_png(td_fd_figure(data.td_fd), figdir / FIGURE_FILES["td_fd"])
    if data.tracks is not None and data.tracks.dipped_joint is not None:
        save_png(tracks_p2_figure(data.tracks), figdir / FIGURE_FILES["tracks_p2"])
    if data.tracks is not None and data.tracks.wheel_flat is not None:
        save_png(tracks_flat_figure(data.tracks), figdir / FIGURE_FILES["tracks_flat"])
    text = build_report(data, generator, __version__, config_note)
    return atomic_write(outdir / REPORT_NAME, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def write_report(
    outdir: str | Path = "docs", cfg: Config | None = None, time_domain: bool = True
) -> Path:
    """Regenerate ``<outdir>/verification.md`` and ``<outdir>/figures/verification_*.png``.

    Parameters
    ----------
    outdir : path
        Documentation directory; the tables of the solver studies are read from
        ``<outdir>/data/`` (sections 6, 7 and 8; absent: "not yet produced").
    cfg : Config, optional
        Configuration (default: the built-in defaults).
    time_domain : bool
        Run the time-domain comparison (section 5, minutes on one core).

    Returns
    -------
    Path
        The report written.
    """
    from hsrdyna.config.loader import load_config
    from hsrdyna.verification.time_domain import time_domain_check

    if cfg is None:
        cfg = load_config()
    outdir = Path(outdir)
    td = time_domain_check(cfg) if time_domain else None
    names = (*tables.DATA_FILES, *DISCRETE_FILES)
    data = gather(cfg, {name: outdir / "data" / name for name in names}, td_fd=td)
    return render_report(data, outdir, f"hsrdyna verify --outdir {outdir.as_posix()}")
