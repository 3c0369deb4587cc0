"""Verification of the rail on its foundation against closed forms: the static deflection of
the Hermite FE model against the Winkler solution (:func:`winkler_check`), the constant
moving load against Fryba's closed form and the Fourier integral, with the critical-speed
formula (:func:`moving_load_check`), and the moving harmonic-load receptance
(:func:`receptance_check`). Each check is a pure function returning a frozen dataclass of
tables, tolerances and pass flags (:mod:`hsrdyna.verification.checks`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from hsrdyna import steady
from hsrdyna.config.loader import Config
from hsrdyna.units import kmh_to_m_per_s, m_per_s_to_kmh

__all__ = [
    "WinklerCheck",
    "MovingLoadCheck",
    "ReceptanceCheck",
    "fe_static_deflection",
    "winkler_check",
    "moving_load_check",
    "receptance_check",
]

#: point load of the static and moving-load checks [N]
CHECK_LOAD = 1.0e5


# --------------------------------------------------------------------------------------------
# static Winkler vs FE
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
    :func:`hsrdyna.physics.track.uniform_mesh`; the banded K of
    :func:`hsrdyna.physics.track.assemble`
    (bending + consistent Winkler foundation) is solved with ``scipy.linalg.solveh_banded``;
    the load and the evaluation use :func:`hsrdyna.physics.track.interpolation_vector`.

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

    from hsrdyna.physics.track import assemble, interpolation_vector, uniform_mesh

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


@dataclass(frozen=True, eq=False)
class WinklerCheck:
    """Static deflection of the FE rail against the Winkler beam.

    Attributes
    ----------
    load : float
        P [N].
    bending_stiffness, foundation_stiffness : float
        EI [N m^2], k [N/m^2].
    beta : float
        (k / 4EI)^(1/4) [1/m].
    default_element_size : float
        The configured fine element size [m], where the tolerance applies.
    tolerance : float
        Bound on the relative error at the default size [1].
    errors : DataFrame
        ``load_at`` ("node" or "mid-element"), ``element_size`` [m], ``rel_error`` (max over
        |x - x_load| <= 8 m of |w_FE - w| / max|w|), ``order`` (log2 of the error ratio to
        the previous size; NaN first), ``checked`` (the default size), ``passed`` (NA
        where not checked).
    order_bounds : (float, float)
        Allowed observed order between the two finest meshes, load at a node.
    observed_order : float
    order_passed : bool
    profile : DataFrame
        ``x`` (x - x_load [m]), ``winkler`` [m] and ``fe`` [m]: the coarsest mesh
        (``profile_element_size``) with the load mid-element.
    profile_element_size : float
    nodes : DataFrame
        ``x`` [m], ``fe`` [m]: node deflections at the default size, load at a node.
    passed : bool
    """

    load: float
    bending_stiffness: float
    foundation_stiffness: float
    beta: float
    default_element_size: float
    tolerance: float
    errors: pd.DataFrame
    order_bounds: tuple[float, float]
    observed_order: float
    order_passed: bool
    profile: pd.DataFrame
    profile_element_size: float
    nodes: pd.DataFrame
    passed: bool

    def error(self, load_at: str, element_size: float) -> float:
        """Relative error [1] for one load position and element size [m]."""
        e = self.errors
        row = e[(e.load_at == load_at) & np.isclose(e.element_size, element_size)]
        return float(row.rel_error.iloc[0])


def winkler_check(
    cfg: Config,
    element_sizes: tuple[float, ...] = (1.0, 0.5, 0.25, 0.125),
    tolerance: float = 0.01,
    order_bounds: tuple[float, float] = (3.5, 4.5),
) -> WinklerCheck:
    """Static rail deflection: Hermite FE (:func:`fe_static_deflection`) vs Winkler.

    Parameters
    ----------
    cfg : Config
        Rail, foundation and the default fine element size.
    element_sizes : tuple of float
        h [m], coarse to fine (the last two give the observed order).
    tolerance : float
        Bound on the relative error at the default size [1].
    order_bounds : (float, float)
        Allowed observed order of convergence, load at a node (cubic elements: 4).
    """
    rail, fnd = cfg.track.rail, cfg.track.foundation
    EI, k = rail.bending_stiffness, fnd.stiffness
    P = CHECK_LOAD
    xs = np.linspace(-8.0, 8.0, 321)
    h_default = cfg.track.mesh.fine_element_size
    ref = steady.winkler_deflection(xs, P, EI, k)
    rows, ok = [], True
    for where in ("node", "mid-element"):
        prev = None
        for h in element_sizes:
            x_load = 0.0 if where == "node" else 0.5 * h
            w = fe_static_deflection(cfg, P, x_load, h, xs + x_load)
            err = float(np.abs(w - ref).max() / np.abs(ref).max())
            order = math.nan if prev is None else math.log2(prev / err)
            prev = err
            checked = math.isclose(h, h_default)
            good = err <= tolerance if checked else None
            if checked:
                ok &= bool(good)
            rows.append(
                {
                    "load_at": where,
                    "element_size": h,
                    "rel_error": err,
                    "order": order,
                    "checked": checked,
                    "passed": good,
                }
            )
    errors = pd.DataFrame(rows).astype({"passed": "boolean"})
    node = errors[errors.load_at == "node"].rel_error.to_numpy()
    order_fine = math.log2(node[-2] / node[-1])
    good_order = order_bounds[0] <= order_fine <= order_bounds[1]
    h_coarse = element_sizes[0]
    profile = pd.DataFrame(
        {
            "x": xs,
            "winkler": ref,
            "fe": fe_static_deflection(cfg, P, 0.5 * h_coarse, h_coarse, xs + 0.5 * h_coarse),
        }
    )
    xn = np.arange(-8.0, 8.0 + 1e-9, h_default)
    nodes = pd.DataFrame({"x": xn, "fe": fe_static_deflection(cfg, P, 0.0, h_default, xn)})
    return WinklerCheck(
        load=P,
        bending_stiffness=EI,
        foundation_stiffness=k,
        beta=(k / (4 * EI)) ** 0.25,
        default_element_size=h_default,
        tolerance=tolerance,
        errors=errors,
        order_bounds=order_bounds,
        observed_order=order_fine,
        order_passed=good_order,
        profile=profile,
        profile_element_size=h_coarse,
        nodes=nodes,
        passed=bool(ok and good_order),
    )


# --------------------------------------------------------------------------------------------
# constant moving load
def _beam(cfg: Config) -> tuple[float, float, float, float]:
    r, f = cfg.track.rail, cfg.track.foundation
    return r.bending_stiffness, r.mass_per_length, f.stiffness, f.damping


@dataclass(frozen=True, eq=False)
class MovingLoadCheck:
    """Constant moving load on the infinite rail against closed forms.

    Attributes
    ----------
    load : float
        P [N].
    bending_stiffness, mass_per_length, foundation_stiffness, foundation_damping : float
        EI [N m^2], m [kg/m], k [N/m^2], c [N s/m^2].
    critical_speed : float
        v_cr = (4kEI/m^2)^(1/4) [m/s].
    max_study_speed_kmh : float
        Highest speed of the study grid [km/h].
    undamped : DataFrame
        ``speed_ratio`` (V / v_cr), ``speed_kmh``, ``w0`` (Frýba's deflection under the load
        [m]), ``rel_error`` (residues vs Frýba, max over |xi| <= 8 m / max|w|), ``passed``.
    undamped_tolerance : float
    refused : DataFrame
        ``speed_ratio``, ``refused``: undamped at or above v_cr must raise ValueError.
    damped : DataFrame
        ``speed_ratio``, ``speed_kmh``, ``max_abs_w`` [m], ``rel_diff`` (residues vs the
        Fourier integral), ``passed``.
    damped_tolerance : float
    phase_velocity_min : float
        Minimum over kappa of the free-wave phase velocity [m/s].
    critical_rel_diff, critical_tolerance : float
    critical_passed : bool
    profiles : DataFrame
        ``speed_ratio``, ``xi`` [m], ``w`` [m]: damped deflection lines (real part).
    peaks : DataFrame
        ``speed_ratio``, ``damped``, ``undamped`` (NaN at and above 0.995): max|w| / static
        max|w| [1].
    passed : bool
    """

    load: float
    bending_stiffness: float
    mass_per_length: float
    foundation_stiffness: float
    foundation_damping: float
    critical_speed: float
    max_study_speed_kmh: float
    undamped: pd.DataFrame
    undamped_tolerance: float
    refused: pd.DataFrame
    damped: pd.DataFrame
    damped_tolerance: float
    phase_velocity_min: float
    critical_rel_diff: float
    critical_tolerance: float
    critical_passed: bool
    profiles: pd.DataFrame
    peaks: pd.DataFrame
    passed: bool


def moving_load_check(
    cfg: Config,
    undamped_tolerance: float = 1e-10,
    damped_tolerance: float = 1e-6,
    critical_tolerance: float = 1e-9,
) -> MovingLoadCheck:
    """Constant moving load: residues vs Frýba, vs the Fourier integral; critical speed.

    Parameters
    ----------
    cfg : Config
        Rail, foundation and the study speeds.
    undamped_tolerance, damped_tolerance, critical_tolerance : float
        Relative tolerances [1] of the three comparisons.
    """
    EI, m, k, c = _beam(cfg)
    P = CHECK_LOAD
    vcr = steady.critical_speed(EI, m, k)
    xi = np.linspace(-8.0, 8.0, 81)
    i0 = int(np.argmin(np.abs(xi)))
    speeds = cfg.study.speeds_kmh
    study = [kmh_to_m_per_s(v) / vcr for v in (min(speeds), max(speeds))]
    rows_u = []
    for alpha in (0.0, *study, 0.25, 0.5, 0.75, 0.9, 0.99):
        W = steady.moving_load_deflection(xi, P, alpha * vcr, EI, m, k, 0.0)
        ref = steady.fryba_undamped_deflection(xi, P, alpha * vcr, EI, m, k)
        err = float(np.abs(W - ref).max() / np.abs(ref).max())
        rows_u.append(
            {
                "speed_ratio": alpha,
                "speed_kmh": m_per_s_to_kmh(alpha * vcr),
                "w0": float(ref[i0]),
                "rel_error": err,
                "passed": err <= undamped_tolerance,
            }
        )
    rows_r = []
    for alpha in (1.0, 1.2):
        try:
            steady.moving_load_deflection(0.0, P, alpha * vcr, EI, m, k, 0.0)
            refused = False
        except ValueError:
            refused = True
        rows_r.append({"speed_ratio": alpha, "refused": refused})
    rows_d = []
    for alpha in (0.0, 0.25, 0.5, 0.9, 1.0, 1.5):
        V = alpha * vcr
        W = steady.moving_load_deflection(xi, P, V, EI, m, k, c)
        Wf = steady.moving_load_deflection_fourier(xi, P, V, EI, m, k, c)
        err = float(np.abs(W - Wf).max() / np.abs(W).max())
        rows_d.append(
            {
                "speed_ratio": alpha,
                "speed_kmh": m_per_s_to_kmh(V),
                "max_abs_w": float(np.abs(W).max()),
                "rel_diff": err,
                "passed": err <= damped_tolerance,
            }
        )
    kappa = np.linspace(0.5, 2.0, 300001) * (k / EI) ** 0.25
    cmin = float(np.sqrt((EI * kappa**4 + k) / (m * kappa**2)).min())
    err_c = abs(cmin - vcr) / vcr
    undamped, refused, damped = map(pd.DataFrame, (rows_u, rows_r, rows_d))

    xp = np.linspace(-8, 8, 801)
    profiles = pd.concat(
        [
            pd.DataFrame(
                {
                    "speed_ratio": alpha,
                    "xi": xp,
                    "w": steady.moving_load_deflection(xp, P, alpha * vcr, EI, m, k, c).real,
                }
            )
            for alpha in (0.0, 0.5, 0.9, 1.0)
        ],
        ignore_index=True,
    )
    al = np.linspace(0, 1.6, 161)
    w_static = P * ((k / (4 * EI)) ** 0.25) / (2 * k)
    peak_d = [
        np.abs(steady.moving_load_deflection(xp, P, a * vcr, EI, m, k, c)).max() / w_static
        for a in al
    ]
    peak_u = [
        np.abs(steady.fryba_undamped_deflection(xp, P, a * vcr, EI, m, k)).max() / w_static
        if a < 0.995
        else math.nan
        for a in al
    ]
    peaks = pd.DataFrame({"speed_ratio": al, "damped": peak_d, "undamped": peak_u})
    ok = (
        bool(undamped.passed.all())
        and bool(refused.refused.all())
        and bool(damped.passed.all())
        and err_c <= critical_tolerance
    )
    return MovingLoadCheck(
        load=P,
        bending_stiffness=EI,
        mass_per_length=m,
        foundation_stiffness=k,
        foundation_damping=c,
        critical_speed=vcr,
        max_study_speed_kmh=float(max(speeds)),
        undamped=undamped,
        undamped_tolerance=undamped_tolerance,
        refused=refused,
        damped=damped,
        damped_tolerance=damped_tolerance,
        phase_velocity_min=cmin,
        critical_rel_diff=err_c,
        critical_tolerance=critical_tolerance,
        critical_passed=err_c <= critical_tolerance,
        profiles=profiles,
        peaks=peaks,
        passed=ok,
    )


# --------------------------------------------------------------------------------------------
# moving harmonic-load receptance
@dataclass(frozen=True, eq=False)
class ReceptanceCheck:
    """Moving harmonic-load receptance: convergence of the Fourier integral, Omega -> 0.

    Attributes
    ----------
    levels : DataFrame
        ``speed_kmh``, ``frequency_Hz``, ``level`` (0, 1, ...), ``cutoff``, ``resolution``,
        ``rel_change`` (to the previous level; NaN first), ``rel_diff_residue``, ``final``
        (last level of a case), ``passed`` (NA except on the final level).
    tolerance : float
        Bound on the final change and on the difference to the residues [1].
    zero_limit : DataFrame
        ``speed_kmh``, ``undamped_vs_fryba`` (receptance at Omega = 0 vs Frýba),
        ``damped_continuity`` (W(Omega = omega_eps) vs W(0), damped), ``passed``.
    zero_tolerance, continuity_tolerance : float
    omega_eps : float
        [rad/s].
    passed : bool
    """

    levels: pd.DataFrame
    tolerance: float
    zero_limit: pd.DataFrame
    zero_tolerance: float
    continuity_tolerance: float
    omega_eps: float
    passed: bool


def receptance_check(
    cfg: Config,
    cases: tuple[tuple[float, float], ...] = ((0.0, 1.0), (200.0, 1.0), (400.0, 0.5), (100.0, 2.0)),
    tolerance: float = 1e-6,
    zero_tolerance: float = 1e-10,
    continuity_tolerance: float = 1e-7,
    omega_eps: float = 1e-6,
) -> ReceptanceCheck:
    """The receptance W(xi; Omega) of :mod:`hsrdyna.steady.analytic`: residues vs Fourier integral.

    Parameters
    ----------
    cfg : Config
        Rail and foundation.
    cases : tuple of (float, float)
        (V [km/h], lambda [m]) of the convergence study; Omega = 2 pi V / lambda.
    tolerance, zero_tolerance, continuity_tolerance : float
        [1]: final Fourier level; Omega = 0 vs Frýba; Omega = omega_eps vs 0 (damped).
    omega_eps : float
        Small excitation frequency [rad/s] of the continuity check.
    """
    EI, m, k, c = _beam(cfg)
    xi = np.linspace(-10.0, 10.0, 41)
    rows = []
    for v_kmh, lam in cases:
        V = kmh_to_m_per_s(v_kmh)
        om = 2 * np.pi * V / lam if v_kmh > 0 else 0.0
        levels = steady.fourier_convergence(xi, 1.0, V, EI, m, k, c, om)
        for i, row in enumerate(levels):
            final = i == len(levels) - 1
            good = (
                bool(row["rel_change"] <= tolerance and row["rel_diff_residue"] <= tolerance)
                if final
                else None
            )
            rows.append(
                {
                    "speed_kmh": v_kmh,
                    "frequency_Hz": om / (2 * np.pi),
                    "level": i,
                    "cutoff": row["cutoff"],
                    "resolution": row["resolution"],
                    "rel_change": row["rel_change"],
                    "rel_diff_residue": row["rel_diff_residue"],
                    "final": final,
                    "passed": good,
                }
            )
    levels_df = pd.DataFrame(rows).astype({"passed": "boolean"})
    rows0 = []
    for v_kmh in (100.0, 300.0):
        V = kmh_to_m_per_s(v_kmh)
        W0 = steady.moving_load_deflection(xi, 1.0, V, EI, m, k, 0.0, 0.0)
        ref = steady.fryba_undamped_deflection(xi, 1.0, V, EI, m, k)
        e_u = float(np.abs(W0 - ref).max() / np.abs(ref).max())
        Wd = steady.moving_load_deflection(xi, 1.0, V, EI, m, k, c, 0.0)
        Wd_eps = steady.moving_load_deflection(xi, 1.0, V, EI, m, k, c, omega_eps)
        e_d = float(np.abs(Wd_eps - Wd).max() / np.abs(Wd).max())
        rows0.append(
            {
                "speed_kmh": v_kmh,
                "undamped_vs_fryba": e_u,
                "damped_continuity": e_d,
                "passed": e_u <= zero_tolerance and e_d <= continuity_tolerance,
            }
        )
    zero = pd.DataFrame(rows0)
    final = levels_df[levels_df.final]
    ok = bool(final.passed.all()) and bool(zero.passed.all())
    return ReceptanceCheck(
        levels=levels_df,
        tolerance=tolerance,
        zero_limit=zero,
        zero_tolerance=zero_tolerance,
        continuity_tolerance=continuity_tolerance,
        omega_eps=omega_eps,
        passed=ok,
    )
