"""The sections of the verification report, each rendered from its Markdown template
(``templates/*.md`` of this package: the prose) with the numbers of its check.

A section function takes the named result of one check (:mod:`hsrdyna.verification.checks`)
and returns a :class:`Section`; its number comes from its place in :data:`SECTIONS`, so that
the titles and the cross-references follow the order of the report.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from hsrdyna.markdown import markdown_table, render_template
from hsrdyna.units import m_per_s_to_kmh
from hsrdyna.verification import tables
from hsrdyna.verification.beam_checks import MovingLoadCheck, ReceptanceCheck, WinklerCheck
from hsrdyna.verification.discrete import (
    DISCRETE_SLEEPER_PASSING,
    DISCRETE_WINDOW_VS_FIXED,
    DiscreteCheck,
)
from hsrdyna.verification.solver_checks import BoundCheck, ComparisonCheck, TdFdCheck
from hsrdyna.verification.track_checks import TracksCheck
from hsrdyna.verification.trains import trains_passed, trains_table
from hsrdyna.verification.vehicle_checks import VehicleCheck

__all__ = [
    "SECTIONS",
    "Section",
    "convergence_section",
    "discrete_section",
    "mark",
    "moving_load_section",
    "number",
    "receptance_section",
    "td_fd_section",
    "tracks_section",
    "trains_section",
    "vehicle_section",
    "window_section",
    "winkler_section",
]

#: the report's sections in order (their numbers) and titles
SECTIONS: dict[str, str] = {
    "winkler": "Static rail deflection: finite elements vs Winkler",
    "moving_load": "Constant moving load: residues vs Frýba, critical speed",
    "receptance": "Moving harmonic-load receptance: Ω → 0 and convergence",
    "vehicle": "Vehicle eigenfrequencies on rigid supports",
    "td_fd": "Time domain vs frequency domain, small amplitude",
    "convergence": "DAF convergence in time step and mesh",
    "window": "Moving window vs fixed mesh",
    "tracks": "Real-track kinds: random profile, dipped joint, wheel flat",
    "discrete": "Discrete track: supports, window and sections",
    "trains": "Trains and observation outputs",
}
#: the number of each section
NUMBERS: dict[str, int] = {name: i + 1 for i, name in enumerate(SECTIONS)}
#: the columns of the convergence ladder not shown in the report (wall times: not reproducible)
LADDER_HIDDEN = ("wall_s",)
_PACKAGE = "hsrdyna.verification"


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


def _title(name: str) -> str:
    return f"{NUMBERS[name]}. {SECTIONS[name]}"


def _render(name: str, **fields: Any) -> str:
    return render_template(_PACKAGE, name, **fields)


def _text(name: str) -> str:
    """A template without fields (a sentence or paragraph of prose)."""
    return _render(name).rstrip("\n")


def number(x: float) -> str:
    """A tolerance or setting as written by hand: ``1e-6``, ``0.01``, ``150``."""
    return re.sub(r"e([+-])0*(\d)", r"e\1\2", f"{x:g}")


def mark(ok: bool) -> str:
    """``PASS`` or a bold ``FAIL``."""
    return "PASS" if ok else "**FAIL**"


def _missing(path: str) -> str:
    return _render("missing", path=path)


def winkler_section(check: WinklerCheck, figure: str) -> Section:
    """The Winkler section from :func:`.checks.winkler_check`; ``figure`` is the image path."""
    rows = [
        [
            r.load_at,
            f"{r.element_size:g}",
            f"{r.rel_error:.3e}",
            "" if pd.isna(r.order) else f"{r.order:.2f}",
            f"≤ {check.tolerance:g}: {mark(bool(r.passed))}" if r.checked else "",
        ]
        for r in check.errors.itertuples()
    ]
    lo, hi = check.order_bounds
    sizes = sorted(check.errors.element_size.unique())
    body = _render(
        "winkler",
        load_kN=check.load / 1e3,
        beta=check.beta,
        tolerance_pct=check.tolerance * 100,
        default_h=check.default_element_size,
        mid=(lo + hi) / 2,
        pm=(hi - lo) / 2,
        table=markdown_table(["load at", "h [m]", "rel. error", "order", "check"], rows),
        h_coarse=sizes[1],
        h_fine=sizes[0],
        order=check.observed_order,
        order_mark=mark(check.order_passed),
        mid_error_pct=check.error("mid-element", 0.5) * 100,
        node_error_pct=check.error("node", 0.5) * 100,
        td_fd_section=NUMBERS["td_fd"],
        figure=figure,
    )
    return Section(_title("winkler"), body, check.passed)


def moving_load_section(check: MovingLoadCheck, figure: str) -> Section:
    """The moving-load section from :func:`.checks.moving_load_check`."""
    c = check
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
    body = _render(
        "moving_load",
        load_kN=c.load / 1e3,
        bending_stiffness=c.bending_stiffness,
        mass_per_length=c.mass_per_length,
        foundation_stiffness=c.foundation_stiffness,
        foundation_damping=c.foundation_damping,
        critical_speed=c.critical_speed,
        vcr_kmh=m_per_s_to_kmh(c.critical_speed),
        max_study_speed_kmh=c.max_study_speed_kmh,
        undamped_tolerance=number(c.undamped_tolerance),
        table_undamped=markdown_table(
            ["V/v_cr", "V [km/h]", "w(0) [mm]", "rel. error", "check"], rows_a
        ),
        refused=" and ".join(f"{a:.1f}" for a in c.refused.speed_ratio),
        refused_mark=mark(bool(c.refused.refused.all())),
        receptance_section=NUMBERS["receptance"],
        damped_tolerance=number(c.damped_tolerance),
        table_damped=markdown_table(
            ["V/v_cr", "V [km/h]", "max |W| [mm]", "rel. diff.", "check"], rows_b
        ),
        phase_velocity_min=c.phase_velocity_min,
        critical_rel_diff=c.critical_rel_diff,
        critical_tolerance=number(c.critical_tolerance),
        critical_mark=mark(c.critical_passed),
        figure=figure,
    )
    return Section(_title("moving_load"), body, c.passed)


def receptance_section(check: ReceptanceCheck) -> Section:
    """The receptance section from :func:`.checks.receptance_check`."""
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
    header = ["V [km/h]", "f [Hz]", "cutoff", "resolution", "change", "diff. to residues"]
    body = _render(
        "receptance",
        tolerance=number(check.tolerance),
        table_levels=markdown_table([*header, "check"], rows),
        zero_tolerance=number(check.zero_tolerance),
        eps=eps,
        continuity_tolerance=number(check.continuity_tolerance),
        table_zero=markdown_table(
            ["V [km/h]", "undamped vs Frýba", f"damped, Ω = {eps} vs 0", "check"], rows0
        ),
    )
    return Section(_title("receptance"), body, check.passed)


def vehicle_section(check: VehicleCheck) -> Section:
    """The vehicle section from :func:`.checks.vehicle_check`."""
    rows = [
        [r.mode, f"{r.code_Hz:.6f}", f"{r.hand_Hz:.6f}", f"{r.rel_diff:.1e}", mark(r.passed)]
        for r in check.modes.itertuples()
    ]
    body = _render(
        "vehicle",
        tolerance=number(check.tolerance),
        table=markdown_table(["mode", "code [Hz]", "hand [Hz]", "rel. diff.", "check"], rows),
    )
    return Section(_title("vehicle"), body, check.passed)


def _describe(overrides: Mapping[str, Any]) -> str:
    return ", ".join(f"`{k}={v}`" for k, v in overrides.items()) or "none"


def td_fd_section(check: TdFdCheck | None, figure: str, note: str = "") -> Section:
    """The time- vs frequency-domain section from :func:`.checks.td_fd_check`; ``note`` when
    ``check`` is None."""
    if check is None:
        return Section(_title("td_fd"), f"{note}\n", None)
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
    tol = f"{check.tolerance * 100:g} %"
    header = ["V [km/h]", "λ [m]", "f [Hz]", "wheel", "|F| freq. [N]", "|F| time [N]"]
    header += ["rel. diff.", "phase diff. [°]", "periods fitted", f"check ({tol})"]
    header_h = ["fine element h [m]", "dt [s]", "max rel. diff.", "where"]
    header_h += ["max |phase diff.| [°]"]
    header_h += [f"max |phase diff.| at λ = {check.table.wavelength_m.min():g} m [°]"]
    body = _render(
        "td_fd",
        wheels=" and ".join(str(w) for w in sorted(d.wheel.unique())),
        amplitude_mm=check.amplitude_mm,
        tol=tol,
        overrides=_describe(check.overrides),
        default_h=check.default_element_size,
        default_dt=check.default_time_step,
        worst_pct=worst.rel_diff * 100,
        worst_speed_kmh=worst.speed_kmh,
        worst_wavelength_m=worst.wavelength_m,
        worst_wheel=int(worst.wheel),
        table=markdown_table(header, rows),
        n_cases=len(d.groupby(["speed_kmh", "wavelength_m"])),
        winkler_section=NUMBERS["winkler"],
        table_sensitivity=markdown_table([*header_h, f"within {tol}"], rows_h),
        figure=figure,
    )
    return Section(_title("td_fd"), body, check.passed)


def comparison_body(check: ComparisonCheck, path: str, what: str) -> str:
    """The table of a DAF comparison (default against refined) with its check per row."""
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
    header = ["V [km/h]", "λ [m]", "a [mm]", "wheel", "DAF default", "DAF refined"]
    header += ["rel. diff.", "tolerance", *check.extra_columns, "check"]
    return _render(
        "comparison",
        what=what,
        path=path,
        rules=", ".join(f"|{col}| ≤ {tol}" for col, tol in check.bounds),
        table=markdown_table(header, rows),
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
    return _render(
        "info_table", intro=intro, path=path, rule=rule, table=markdown_table(header, rows)
    )


def convergence_section(
    check: ComparisonCheck | None,
    ladder: pd.DataFrame | None,
    paths: Mapping[str, str],
) -> Section:
    """The convergence section from the tables :data:`.tables.CONVERGENCE_DAF` and
    ``CONVERGENCE_LADDER``."""
    path = paths[tables.CONVERGENCE_DAF]
    if check is None:
        return Section(_title("convergence"), _missing(path), None)
    body = comparison_body(check, path, _text("convergence"))
    if ladder is not None and not check.missing_columns:
        body += _info_table(
            ladder,
            paths[tables.CONVERGENCE_LADDER],
            _text("convergence_ladder"),
            hidden=LADDER_HIDDEN,
        )
    return Section(_title("convergence"), body, check.passed)


def window_section(
    check: ComparisonCheck | None,
    parameters: BoundCheck | None,
    paths: Mapping[str, str],
) -> Section:
    """The window section from the tables :data:`.tables.WINDOW_VS_FIXED` and
    ``WINDOW_PARAMETERS``."""
    path = paths[tables.WINDOW_VS_FIXED]
    if check is None:
        return Section(_title("window"), _missing(path), None)
    body = comparison_body(check, path, _text("window"))
    passed = check.passed
    if parameters is not None and not check.missing_columns:
        body += _info_table(
            parameters.table,
            paths[tables.WINDOW_PARAMETERS],
            _text("window_parameters"),
            bound=parameters,
        )
        if parameters.decides and parameters.passed is not None:
            passed = passed and parameters.passed
    return Section(_title("window"), body, passed)


def _tracks_convergence(conv: ComparisonCheck, path: str) -> str:
    if conv.missing_columns:
        return comparison_body(conv, path, "")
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
    header = ["case", "V [km/h]", "wheel", "DAF default", "DAF dt/4, h/2", "rel. diff."]
    return _render(
        "tracks_convergence",
        path=path,
        table=markdown_table([*header, "tolerance", "check"], rows),
    )


def _tracks_dipped_joint(dj: pd.DataFrame, path: str, figure: str) -> str:
    r0 = dj.iloc[0]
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
    header = ["b [m]", "V [km/h]", "P2 formula [kN]", "peak [kN]", "peak < 150 Hz [kN]"]
    header += ["peak / P2", "(< 150 Hz) / P2", "contact lost"]
    return _render(
        "tracks_dipped_joint",
        half_angle=r0.half_angle_rad,
        angle_mrad=2 * r0.half_angle_rad * 1e3,
        lengths=", ".join(f"{b:g}" for b in sorted(dj.half_length_m.unique())),
        path=path,
        table=markdown_table(header, rows),
        figure=figure,
    )


def _tracks_wheel_flat(check: TracksCheck, path: str, figure: str) -> str:
    wf = check.wheel_flat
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
    header = ["V [km/h]", "peak [kN]", "DAF", "min force [kN]", "loss [% of steps]"]
    return _render(
        "tracks_wheel_flat",
        length_mm=r0.flat_length_m * 1e3,
        depth_mm=r0.flat_depth_m * 1e3,
        path=path,
        peak_kN=f_max / 1e3,
        peak_speed_kmh=v_max,
        table=markdown_table(header, rows),
        figure=figure,
    )


def tracks_section(
    check: TracksCheck | None, paths: Mapping[str, str], figures: Mapping[str, str]
) -> Section:
    """The real-track section from the tables :data:`.tables.TRACKS_CONVERGENCE`,
    ``TRACKS_DIPPED_JOINT`` and ``TRACKS_WHEEL_FLAT``
    (:mod:`hsrdyna.verification.track_studies`)."""
    path = paths[tables.TRACKS_CONVERGENCE]
    if check is None:
        return Section(_title("tracks"), _missing(path), None)
    body = _render("tracks") + _tracks_convergence(check.convergence, path)
    tm = check.track
    body += _render(
        "tracks_p2_model",
        stiffness=tm.stiffness,
        mass=tm.mass,
        damping=tm.damping,
        beta=tm.beta,
        unsprung_mass=tm.unsprung_mass,
        p2_frequency=tm.p2_frequency,
        p2_damping_ratio=tm.p2_damping_ratio,
    )
    dj_path = paths[tables.TRACKS_DIPPED_JOINT]
    if check.dipped_joint is None:
        body += "\n" + _missing(dj_path)
    else:
        body += _tracks_dipped_joint(check.dipped_joint, dj_path, figures["tracks_p2"])
    wf_path = paths[tables.TRACKS_WHEEL_FLAT]
    if check.wheel_flat is None:
        body += "\n" + _missing(wf_path)
    else:
        body += _tracks_wheel_flat(check, wf_path, figures["tracks_flat"])
    return Section(_title("tracks"), body, check.passed)


def _frame(df: pd.DataFrame, columns: Sequence[str]) -> str:
    values = df[list(columns)].itertuples(index=False)
    rows = [[number(v) if isinstance(v, float) else v for v in r] for r in values]
    rows = [[mark(bool(x)) if isinstance(x, bool | np.bool_) else x for x in r] for r in rows]
    return markdown_table(list(columns), rows) + "\n"


def discrete_section(check: DiscreteCheck) -> Section:
    """The discrete-track section from :func:`.discrete.discrete_check`: the track on discrete
    supports (config/examples/discrete_track.yaml's mesh and window) and track sections."""
    pinned = ["fine_element_size", "elements_per_bay", "f_fe_hz", "f_closed_form_hz"]
    limit = ["spacing", "load", "w_discrete_m", "w_winkler_m"]
    step = ["check", "w_m", "w_reference_m"]
    judged = ["rel_diff", "tolerance", "passed"]
    sleeper_path = check.paths[DISCRETE_SLEEPER_PASSING]
    body = _render(
        "discrete",
        pinned_pinned=_frame(check.pinned_pinned, [*pinned, *judged]),
        continuous_limit=_frame(check.continuous_limit, [*limit, *judged]),
        section_step=_frame(check.section_step, [*step, *judged]),
        sleeper_path=sleeper_path,
    )
    if check.sleeper_passing is None:
        body += _missing(sleeper_path)
    else:
        passing = ["variant", "speed_kmh", "peak_hz", "v_over_s_hz", "amplitude_n"]
        body += _frame(check.sleeper_passing, [*passing, *judged])
    path = check.paths[DISCRETE_WINDOW_VS_FIXED]
    body += _render("discrete_window")
    if check.window is None:
        body += _missing(path)
    else:
        body += comparison_body(check.window, path, _text("discrete_window_intro"))
    return Section(_title("discrete"), body, check.passed)


def trains_section(table: pd.DataFrame | None, path: str) -> Section:
    """The trains section from the table of :func:`hsrdyna.verification.trains.train_checks`
    (``docs/data/verification_trains.csv``, written by ``hsrdyna verify-trains``)."""
    if table is None:
        return Section(_title("trains"), _missing(path), None)
    body = _render("trains", path=path, table=trains_table(table))
    return Section(_title("trains"), body, trains_passed(table))
