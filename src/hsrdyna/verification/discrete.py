"""Checks of the discrete-support track (rail pad - sleeper - ballast - subgrade) and sections.

Each check is a pure function of a configuration that returns a table (a DataFrame with a
``passed`` column and its tolerance); :mod:`.report` turns them into the discrete-track
section of the verification report. The expensive one (window vs long fixed mesh over the
corners of the study grid) is :func:`window_vs_fixed_discrete_case`, one case at a time, run
by the workflow (``workflow/rules/verification.smk``).

* :func:`pinned_pinned_check`: the rail's pinned-pinned frequency on rigid supports,
  ``(pi / (2 s^2)) sqrt(EI / m)``, from the FE eigenproblem (tolerance 1 %).
* :func:`continuous_limit_check`: with ``k_series / s`` fixed, the static deflection of the
  discrete track under a point load against Winkler's closed form (tolerance 1 %).
* :func:`sleeper_passing_check`: a smooth rail at speed V: the contact-force spectrum peaks at
  V / s, and its amplitude converges (dt/4 and h/2 within 1 %).
* :func:`section_step_check`: a static point load at a 1:4 stiffness step on the moving
  window's mesh against a long fixed mesh, and far from the step against the uniform track of
  each side.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg import eigh, solveh_banded

from hsrdyna.config.loader import Config
from hsrdyna.physics.supports import (
    assemble_track,
    discrete_fixed_mesh,
    discrete_window_mesh,
    lattice_origin,
)
from hsrdyna.physics.track import Mesh, banded_to_dense, interpolation_vector
from hsrdyna.verification.settings import VerificationCase

if TYPE_CHECKING:
    import pandas as pd

    from hsrdyna.verification.solver_checks import ComparisonCheck

__all__ = [
    "DISCRETE_OVERRIDES",
    "PINNED_PINNED_TOLERANCE",
    "CONTINUOUS_LIMIT_TOLERANCE",
    "SLEEPER_PASSING_TOLERANCE",
    "SECTION_TOLERANCE",
    "discrete_config",
    "pinned_pinned_check",
    "continuous_limit_check",
    "sleeper_passing_check",
    "section_step_check",
    "static_deflection",
    "window_vs_fixed_discrete_case",
    "DISCRETE_FILES",
    "DISCRETE_WINDOW_VS_FIXED",
    "DISCRETE_SLEEPER_PASSING",
    "DiscreteCheck",
    "discrete_check",
]

#: the discrete-track mesh and window of config/examples/discrete_track.yaml
DISCRETE_OVERRIDES = {
    "track.support": "discrete",
    "track.mesh.fine_element_size": 0.3,
    "solver.reinjection_interval": 1.2,
}
PINNED_PINNED_TOLERANCE = 0.01  #: FE vs closed form [1]
CONTINUOUS_LIMIT_TOLERANCE = 0.01  #: discrete vs Winkler static deflection [1]
SLEEPER_PASSING_TOLERANCE = 0.01  #: V/s force amplitude, default vs dt/4 and h/2 [1]
SECTION_TOLERANCE = 1e-3  #: static deflections, window mesh vs long mesh / uniform track [1]

_RIGID = {
    "pad_stiffness": 1e13,
    "pad_damping": 0.0,
    "sleeper_mass": 0.0,
    "ballast_stiffness": 0.0,
    "ballast_damping": 0.0,
    "ballast_mass": 0.0,
    "subgrade_stiffness": 0.0,
    "subgrade_damping": 0.0,
}


def discrete_config(cfg: Config) -> Config:
    """``cfg`` on discrete track with the discrete-track mesh and window
    (:data:`DISCRETE_OVERRIDES`)."""
    return cfg.replace(DISCRETE_OVERRIDES)


def pinned_pinned_check(cfg: Config, n_bays: int = 20) -> pd.DataFrame:
    """FE pinned-pinned frequency of the rail on rigid supports vs the closed form.

    Rigid supports: pads of 1e13 N/m on rigid ground (no sleeper, ballast or subgrade), every
    ``track.sleepers.spacing`` for ``n_bays`` bays; the FE frequency is the eigenfrequency of
    the rail nearest to ``(pi / (2 s^2)) sqrt(EI / m)`` at the configuration's fine element
    size (and, for the convergence, at half and a third of it).
    """
    import pandas as pd

    from hsrdyna.physics.receptance import pinned_pinned_frequency

    d = cfg if cfg.track.support == "discrete" else discrete_config(cfg)
    r, s = d.track.rail, d.track.sleepers.spacing
    f_ref = pinned_pinned_frequency(s, r.bending_stiffness, r.mass_per_length)
    rows = []
    h0 = d.track.mesh.fine_element_size
    for h in (h0, h0 / 2, h0 / 3):
        c = d.replace({"track.mesh.fine_element_size": h, "track.sleepers": _RIGID})
        x0 = lattice_origin(c.track.sleepers)  # beam ends on sleepers: pinned ends
        mesh = discrete_fixed_mesh(x0, x0 + n_bays * s, h, c.track.sleepers)
        tr, layout = assemble_track(mesh, c.track)
        ix = np.ix_(layout.rail_dofs, layout.rail_dofs)
        w2 = eigh(banded_to_dense(tr.K)[ix], banded_to_dense(tr.M)[ix], eigvals_only=True)
        f = np.sqrt(np.abs(w2)) / (2 * np.pi)
        f_fe = float(f[np.argmin(np.abs(f - f_ref))])
        rel = f_fe / f_ref - 1
        rows.append(
            {
                "fine_element_size": h,
                "elements_per_bay": round(s / h),
                "f_fe_hz": f_fe,
                "f_closed_form_hz": f_ref,
                "rel_diff": rel,
                "tolerance": PINNED_PINNED_TOLERANCE,
                "passed": abs(rel) <= PINNED_PINNED_TOLERANCE,
            }
        )
    return pd.DataFrame(rows)


def static_deflection(
    cfg: Config, mesh: Mesh, x_load: float, x_eval: np.ndarray, load: float = 1e5
) -> np.ndarray:
    """Rail deflection [m] at x_eval under a static downward point load [N] at x_load, on
    ``mesh`` with the solver's stiffness matrix of ``cfg``'s track (sections applied)."""
    tr, layout = assemble_track(mesh, cfg.track)
    f = np.zeros(layout.n_dof)
    dofs, w = interpolation_vector(mesh, float(x_load))
    f[layout.rail_dofs[dofs]] -= load * w
    u = solveh_banded(tr.K, f)
    out = []
    for x in np.atleast_1d(x_eval):
        dofs, w = interpolation_vector(mesh, float(x))
        out.append(w @ u[layout.rail_dofs[dofs]])
    return np.array(out)


def continuous_limit_check(
    cfg: Config, spacings: tuple[float, ...] = (0.6, 0.3, 0.15, 0.06)
) -> pd.DataFrame:
    """Static deflection under a point load, discrete track vs Winkler (``k = k_series / s``).

    Every spacing keeps ``k_series / s`` of the defaults (pad, ballast and subgrade stiffness
    scaled with s); elements of at most 0.1 m so that the mesh error stays below the spacing
    effect. The load stands on a sleeper and at mid-span; the deflection under it is compared.
    """
    import pandas as pd

    from hsrdyna.steady.analytic import winkler_deflection

    base = cfg.track.sleepers
    k_series = 1.0 / (
        1.0 / base.pad_stiffness + 1.0 / base.ballast_stiffness + 1.0 / base.subgrade_stiffness
    )
    k = k_series / base.spacing
    P = 1e5
    EI = cfg.track.rail.bending_stiffness
    w_ref = float(np.abs(winkler_deflection(np.array([0.0]), P, EI, k))[0])
    rows = []
    for s in spacings:
        n = max(1, math.ceil(s / 0.1 - 1e-9))
        scale = s / base.spacing
        c = cfg.replace(
            {
                "track.support": "discrete",
                "track.mesh.fine_element_size": s / n,
                "solver.reinjection_interval": s * math.ceil(1.0 / s),
                "track.sleepers": {
                    "spacing": s,
                    "first": 0.0,
                    "pad_stiffness": base.pad_stiffness * scale,
                    "ballast_stiffness": base.ballast_stiffness * scale,
                    "subgrade_stiffness": base.subgrade_stiffness * scale,
                },
            }
        )
        mesh = discrete_fixed_mesh(-25.0, 25.0, s / n, c.track.sleepers)
        for where, x in (("on a sleeper", 0.0), ("mid-span", s / 2)):
            w = -float(static_deflection(c, mesh, x, np.array([x]), P)[0])
            rel = w / w_ref - 1
            rows.append(
                {
                    "spacing": s,
                    "load": where,
                    "k_series_per_spacing": k,
                    "w_discrete_m": w,
                    "w_winkler_m": w_ref,
                    "rel_diff": rel,
                    "tolerance": CONTINUOUS_LIMIT_TOLERANCE,
                    "passed": abs(rel) <= CONTINUOUS_LIMIT_TOLERANCE,
                }
            )
    return pd.DataFrame(rows)


def _sleeper_harmonic(cfg: Config, speed_kmh: float) -> tuple[float, float, float]:
    """(amplitude [N] of the V/s harmonic of wheel 1's contact force, spectral peak [Hz], V/s)
    of a smooth-rail run, over whole sleeper periods of the second half of the run."""
    from hsrdyna.model.build import build_model
    from hsrdyna.solver.newmark import integrate

    m = build_model(cfg, speed_kmh, 1.0, 0.0)
    r = integrate(m)
    s = cfg.track.sleepers.spacing
    T = s / m.speed
    t, f = r.time, r.contact_force[:, 0]
    t0 = t[-1] - int(t[-1] / 2 / T) * T
    sel = t >= t0 - 1e-12
    tt, ff = t[sel], f[sel]
    amp = float(abs(2 * np.mean(ff * np.exp(-2j * np.pi * tt / T))))
    spec = np.abs(np.fft.rfft(ff - ff.mean()))
    freq = np.fft.rfftfreq(ff.size, tt[1] - tt[0])
    return amp, float(freq[np.argmax(spec)]), 1.0 / T


def sleeper_passing_check(cfg: Config, speed_kmh: float = 200.0) -> pd.DataFrame:
    """Smooth rail (amplitude 0) at ``speed_kmh`` on discrete track: the spectral peak of the
    contact force against V / s, and its amplitude at dt/4 and at h/2 against the default."""
    import pandas as pd

    d = cfg if cfg.track.support == "discrete" else discrete_config(cfg)
    d = d.replace({"solver.allow_unresolved": True})
    dt, h = d.solver.time_step, d.track.mesh.fine_element_size
    variants = {
        "default": {},
        "dt/4": {"solver.time_step": dt / 4},
        "h/2": {"track.mesh.fine_element_size": h / 2},
    }
    rows = []
    ref = None
    for name, ov in variants.items():
        amp, peak, vs = _sleeper_harmonic(d.replace(ov), speed_kmh)
        ref = amp if ref is None else ref
        rel = amp / ref - 1
        rows.append(
            {
                "variant": name,
                "speed_kmh": speed_kmh,
                "peak_hz": peak,
                "v_over_s_hz": vs,
                "amplitude_n": amp,
                "rel_diff": rel,
                "tolerance": SLEEPER_PASSING_TOLERANCE,
                "passed": abs(rel) <= SLEEPER_PASSING_TOLERANCE and abs(peak / vs - 1) < 0.02,
            }
        )
    return pd.DataFrame(rows)


def section_step_check(cfg: Config, ratio: float = 4.0, far: float = 12.0) -> pd.DataFrame:
    """Static point load at and near a stiffness step (pads, ballast and subgrade ``ratio``
    times stiffer from x = 0 on).

    At the step (the load on the first stiff sleeper): the moving window's graded mesh
    against a long fixed mesh. ``far`` metres on either side: the sectioned long mesh
    against uniform track with that side's values.
    """
    import pandas as pd

    d = cfg if cfg.track.support == "discrete" else discrete_config(cfg)
    sp = d.track.sleepers
    stiff = {
        "pad_stiffness": sp.pad_stiffness * ratio,
        "ballast_stiffness": sp.ballast_stiffness * ratio,
        "subgrade_stiffness": sp.subgrade_stiffness * ratio,
    }
    step = d.replace({"track.sections": [{"start": 0.0, "end": 200.0, "sleepers": stiff}]})
    uniform_stiff = d.replace({"track.sleepers": stiff})
    h = d.track.mesh.fine_element_size
    x_step = sp.first - sp.spacing * math.floor(sp.first / sp.spacing)  # first sleeper >= 0
    long = discrete_fixed_mesh(-60.0, 60.0, h, sp)
    win = discrete_window_mesh(
        d.track.mesh, sp, np.array([-8.75, -6.25, 6.25, 8.75]), d.solver.reinjection_interval
    )
    x_eval = np.array([x_step - 1.2, x_step, x_step + 1.2])
    rows = []

    def row(what: str, a: np.ndarray, b: np.ndarray) -> dict[str, object]:
        rel = float(np.max(np.abs(a - b)) / np.max(np.abs(b)))
        return {
            "check": what,
            "w_m": float(a[1]),
            "w_reference_m": float(b[1]),
            "rel_diff": rel,
            "tolerance": SECTION_TOLERANCE,
            "passed": rel <= SECTION_TOLERANCE,
        }

    rows.append(
        row(
            "at the step: window mesh vs long fixed mesh",
            static_deflection(step, win, x_step, x_eval),
            static_deflection(step, long, x_step, x_eval),
        )
    )
    for name, x, ref in (
        ("soft side", x_step - far, d),
        ("stiff side", x_step + far, uniform_stiff),
    ):
        xe = x + np.array([-1.2, 0.0, 1.2])
        rows.append(
            row(
                f"{far:g} m on the {name} vs uniform track",
                static_deflection(step, long, x, xe),
                static_deflection(ref, long, x, xe),
            )
        )
    return pd.DataFrame(rows)


def window_vs_fixed_discrete_case(cfg: Config, case: VerificationCase) -> pd.DataFrame:
    """:func:`.studies.window_vs_fixed_case` on discrete track (``cfg`` made discrete with
    :data:`DISCRETE_OVERRIDES` if it is not): DAF within 0.5 %, force history within 1 % RMS
    of P0."""
    from hsrdyna.verification.studies import window_vs_fixed_case

    d = cfg if cfg.track.support == "discrete" else discrete_config(cfg)
    return window_vs_fixed_case(d, case)


#: the study tables of the discrete-track section, under ``<docs>/data/``
DISCRETE_WINDOW_VS_FIXED = "discrete_window_vs_fixed.csv"
DISCRETE_SLEEPER_PASSING = "discrete_sleeper_passing.csv"
DISCRETE_FILES: tuple[str, ...] = (DISCRETE_WINDOW_VS_FIXED, DISCRETE_SLEEPER_PASSING)


@dataclass(frozen=True, eq=False)
class DiscreteCheck:
    """The discrete-track checks: the cheap ones run, the study tables read (None: absent).

    Attributes
    ----------
    pinned_pinned, continuous_limit, section_step : DataFrame
        :func:`pinned_pinned_check`, :func:`continuous_limit_check`,
        :func:`section_step_check`.
    sleeper_passing : DataFrame or None
        :func:`sleeper_passing_check` (table :data:`DISCRETE_SLEEPER_PASSING`).
    window : ComparisonCheck or None
        :func:`window_vs_fixed_discrete_case` over the cases (table
        :data:`DISCRETE_WINDOW_VS_FIXED`).
    paths : mapping
        Table name -> the path shown.
    """

    pinned_pinned: pd.DataFrame
    continuous_limit: pd.DataFrame
    section_step: pd.DataFrame
    sleeper_passing: pd.DataFrame | None
    window: ComparisonCheck | None
    paths: Mapping[str, str]

    @property
    def passed(self) -> bool:
        """Every check shown passed (an absent table counts as not failed)."""
        ok = all(
            bool(t.passed.all())
            for t in (self.pinned_pinned, self.continuous_limit, self.section_step)
        )
        if self.sleeper_passing is not None:
            ok = ok and bool(self.sleeper_passing.passed.all())
        if self.window is not None:
            ok = ok and self.window.passed
        return ok


def discrete_check(cfg: Config, paths: Mapping[str, str | Path]) -> DiscreteCheck:
    """Run the cheap discrete-track checks on ``cfg`` made discrete and read the study tables
    named in ``paths`` (:data:`DISCRETE_FILES`; a missing file is None)."""
    from hsrdyna.verification.solver_checks import comparison_check
    from hsrdyna.verification.tables import read_table

    d = cfg if cfg.track.support == "discrete" else discrete_config(cfg)

    def read(name: str) -> pd.DataFrame | None:
        p = paths.get(name)
        return read_table(p) if p is not None and Path(p).exists() else None

    win = read(DISCRETE_WINDOW_VS_FIXED)
    return DiscreteCheck(
        pinned_pinned=pinned_pinned_check(d),
        continuous_limit=continuous_limit_check(d),
        section_step=section_step_check(d),
        sleeper_passing=read(DISCRETE_SLEEPER_PASSING),
        window=None if win is None else comparison_check(win),
        paths={n: Path(paths.get(n, n)).as_posix() for n in DISCRETE_FILES},
    )
