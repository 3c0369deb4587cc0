"""The verification checks: each compares the code with an independent reference.

Every check is a pure function of the configuration (or of a table of solver runs) that returns
a small frozen dataclass: the numbers as tables (:class:`pandas.DataFrame`), the tolerance and
the pass flag, plus the curves a figure of that check draws. Nothing here draws or writes;
:mod:`hsrdyna.verification.report` renders these results.

* :func:`winkler_check`: static rail deflection, Hermite FE (:mod:`hsrdyna.physics.track`) vs the
  Winkler closed form;
* :func:`moving_load_check`: constant moving load, residue solution vs Frýba's closed form
  and the Fourier integral; the critical-speed formula;
* :func:`receptance_check`: moving harmonic-load receptance, Omega -> 0 limit and the
  convergence of the Fourier integral;
* :func:`vehicle_check`: vehicle eigenfrequencies on rigid supports, code vs
  :func:`hand_eigenfrequencies`;
* :func:`td_fd_check`: time domain vs frequency domain, from the table of
  :func:`hsrdyna.verification.time_domain.td_fd_setting`;
* :func:`comparison_check` and :func:`bound_check`: the DAF convergence and window tables
  (:mod:`hsrdyna.verification.tables`);
* :func:`tracks_check`: the real-track kinds (random profile, dipped joint, wheel flat):
  convergence in dt and mesh; the dipped joint against the British Rail P2 formula with the
  track mapped to :func:`track_point_model`; the wheel flat against speed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from hsrdyna import steady
from hsrdyna.config.loader import Config
from hsrdyna.config.params import VehicleParams
from hsrdyna.physics.vehicle import eigenfrequencies_rigid_rail
from hsrdyna.units import kmh_to_m_per_s, m_per_s_to_kmh
from hsrdyna.verification.settings import VerificationSettings
from hsrdyna.verification.tables import COMPARISON_COLUMNS

__all__ = [
    "WinklerCheck",
    "MovingLoadCheck",
    "ReceptanceCheck",
    "VehicleCheck",
    "TdFdCheck",
    "ComparisonCheck",
    "BoundCheck",
    "fe_static_deflection",
    "hand_eigenfrequencies",
    "winkler_check",
    "moving_load_check",
    "receptance_check",
    "vehicle_check",
    "td_fd_check",
    "comparison_check",
    "bound_check",
    "TrackPointModel",
    "TracksCheck",
    "p2_formula",
    "track_point_model",
    "tracks_check",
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
    :func:`hsrdyna.physics.track.uniform_mesh`; the banded K of :func:`hsrdyna.physics.track.assemble`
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


# --------------------------------------------------------------------------------------------
# vehicle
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


@dataclass(frozen=True, eq=False)
class VehicleCheck:
    """Vehicle eigenfrequencies on rigid supports, code vs hand derivation.

    Attributes
    ----------
    modes : DataFrame
        ``mode`` (name), ``code_Hz``, ``hand_Hz``, ``rel_diff``, ``passed``; ascending.
    tolerance : float
    passed : bool
    """

    modes: pd.DataFrame
    tolerance: float
    passed: bool


def vehicle_check(cfg: Config, tolerance: float = 1e-6) -> VehicleCheck:
    """:func:`hsrdyna.physics.vehicle.eigenfrequencies_rigid_rail` vs :func:`hand_eigenfrequencies`."""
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
    rows = []
    for (f_hand, label), f_code in zip(labelled, code, strict=True):
        err = abs(f_code - f_hand) / f_hand
        rows.append(
            {
                "mode": label,
                "code_Hz": float(f_code),
                "hand_Hz": f_hand,
                "rel_diff": float(err),
                "passed": bool(err <= tolerance),
            }
        )
    modes = pd.DataFrame(rows)
    return VehicleCheck(modes=modes, tolerance=tolerance, passed=bool(modes.passed.all()))


# --------------------------------------------------------------------------------------------
# time domain vs frequency domain
@dataclass(frozen=True, eq=False)
class TdFdCheck:
    """Time domain vs frequency domain at a small amplitude, every discretisation setting.

    Attributes
    ----------
    table : DataFrame
        Rows of :func:`hsrdyna.verification.time_domain.td_fd_setting` (columns
        :data:`~hsrdyna.verification.time_domain.TD_FD_COLUMNS`), one block per setting.
    default_element_size, default_time_step : float
        The configured fine element size [m] and time step [s]: that setting decides.
    amplitude_mm : float
        [mm].
    overrides : mapping
        Dotted-key overrides of the time-domain runs, besides mesh and time step.
    tolerance : float
        On the amplitude [1].
    curve : DataFrame
        Frequency-domain amplitude over a fine speed grid: ``speed_kmh``, ``wavelength_m``,
        ``wheel``, ``F_fd_N`` [N].
    passed : bool
        Every row of the default setting within the tolerance.
    """

    table: pd.DataFrame
    default_element_size: float
    default_time_step: float
    amplitude_mm: float
    overrides: Mapping[str, Any]
    tolerance: float
    curve: pd.DataFrame
    passed: bool

    def _is_default(self, df: pd.DataFrame) -> np.ndarray:
        return np.isclose(df.fine_element_size, self.default_element_size) & np.isclose(
            df.time_step, self.default_time_step
        )

    @property
    def default(self) -> pd.DataFrame:
        """The rows of the configured mesh and time step."""
        return self.table[self._is_default(self.table)]

    def sensitivity(self) -> pd.DataFrame:
        """One row per setting, in table order: ``fine_element_size, time_step, default,
        max_rel_diff, worst_speed_kmh, worst_wavelength_m, worst_wheel, max_abs_phase_deg,
        max_abs_phase_short_deg`` (at the shortest wavelength), ``n_within, n``."""
        lam_short = self.table.wavelength_m.min()
        rows = []
        for (h, dt), d in self.table.groupby(["fine_element_size", "time_step"], sort=False):
            worst = d.loc[d.rel_diff.idxmax()]
            rows.append(
                {
                    "fine_element_size": h,
                    "time_step": dt,
                    "default": bool(self._is_default(d).all()),
                    "max_rel_diff": float(d.rel_diff.max()),
                    "worst_speed_kmh": float(worst.speed_kmh),
                    "worst_wavelength_m": float(worst.wavelength_m),
                    "worst_wheel": int(worst.wheel),
                    "max_abs_phase_deg": float(d.phase_diff_deg.abs().max()),
                    "max_abs_phase_short_deg": float(
                        d[d.wavelength_m == lam_short].phase_diff_deg.abs().max()
                    ),
                    "n_within": int(d["pass"].sum()),
                    "n": len(d),
                }
            )
        return pd.DataFrame(rows)


def td_fd_check(
    table: pd.DataFrame, cfg: Config, settings: VerificationSettings | None = None
) -> TdFdCheck:
    """The verdict of the time-domain vs frequency-domain runs, and the curve to draw.

    Parameters
    ----------
    table : DataFrame
        The blocks of :func:`hsrdyna.verification.time_domain.td_fd_setting`, one per
        setting; one of them at the configured mesh and time step.
    cfg : Config
        The configuration they ran with (before the check's overrides).
    settings : VerificationSettings, optional
        Overrides, amplitude and speed step of the curve (default: the defaults).

    Raises
    ------
    ValueError
        If the table has no rows at the configured mesh and time step.
    """
    settings = settings or VerificationSettings()
    table = table.reset_index(drop=True)
    h0, dt0 = cfg.track.mesh.fine_element_size, cfg.solver.time_step
    default = table[np.isclose(table.fine_element_size, h0) & np.isclose(table.time_step, dt0)]
    if default.empty:
        raise ValueError(
            "the time-domain table has no rows at the configured fine element size "
            f"{h0:g} m and time step {dt0:g} s"
        )
    run_cfg = cfg.replace(dict(settings.td_fd_overrides))
    speeds = np.arange(
        table.speed_kmh.min(), table.speed_kmh.max() + 1e-9, settings.fd_curve_speed_step_kmh
    )
    wavelengths = sorted(table.wavelength_m.unique())
    amp = float(table.amplitude_mm.iloc[0])
    grid = steady.steady_state_grid(run_cfg, speeds, wavelengths, [amp])
    curve = (
        grid.force_amplitude.isel(amplitude_mm=0)
        .to_dataframe()
        .reset_index()[["speed_kmh", "wavelength_m", "wheel", "force_amplitude"]]
        .rename(columns={"force_amplitude": "F_fd_N"})
    )
    return TdFdCheck(
        table=table,
        default_element_size=h0,
        default_time_step=dt0,
        amplitude_mm=amp,
        overrides=dict(settings.td_fd_overrides),
        tolerance=float(table.tolerance.iloc[0]),
        curve=curve,
        passed=bool(default["pass"].all()),
    )


# --------------------------------------------------------------------------------------------
# tables of the solver studies
@dataclass(frozen=True, eq=False)
class ComparisonCheck:
    """A comparison table (:data:`~hsrdyna.verification.tables.COMPARISON_COLUMNS`) checked.

    Attributes
    ----------
    table : DataFrame
        As read.
    missing_columns : tuple of str
        Contract columns the table lacks (then nothing is checked and ``passed`` is False).
    extra_columns : tuple of str
        Further columns, in table order.
    bounds : tuple of (str, str)
        (column, tolerance column) pairs checked per row: ``rel_diff``/``tolerance`` first,
        then every ``<p>_...`` column bounded by a ``<p>_tolerance`` column.
    row_passed : tuple of bool
        Per row, all bounds hold.
    passed : bool
    """

    table: pd.DataFrame
    missing_columns: tuple[str, ...]
    extra_columns: tuple[str, ...]
    bounds: tuple[tuple[str, str], ...]
    row_passed: tuple[bool, ...]
    passed: bool


def comparison_check(table: pd.DataFrame) -> ComparisonCheck:
    """Check every row of a comparison table: ``|rel_diff| <= tolerance`` and
    ``|<p>_x| <= <p>_tolerance`` for each further ``<p>_tolerance`` column."""
    cols = list(table.columns)
    missing = tuple(c for c in COMPARISON_COLUMNS if c not in cols)
    extra = tuple(c for c in cols if c not in COMPARISON_COLUMNS)
    if missing:
        return ComparisonCheck(table, missing, extra, (), (), False)
    bounds = [("rel_diff", "tolerance")]
    for tol in [c for c in extra if c.endswith("_tolerance")]:
        prefix = tol[: -len("tolerance")]
        bounds += [(c, tol) for c in extra if c.startswith(prefix) and c != tol]
    ok = np.ones(len(table), dtype=bool)
    for col, tol in bounds:
        ok &= (table[col].abs() <= table[tol]).to_numpy()
    rows = tuple(bool(v) for v in ok)
    return ComparisonCheck(table, (), extra, tuple(bounds), rows, all(rows))


@dataclass(frozen=True, eq=False)
class BoundCheck:
    """A table whose column ``value`` is bounded per row by the column ``tolerance``.

    Attributes
    ----------
    table : DataFrame
    value, tolerance : str
        Column names.
    row_passed : tuple of bool or None
        Per row ``|value| <= tolerance``; None if either column is absent.
    decides : bool
        Whether the bound decides the section's result (else information only).
    """

    table: pd.DataFrame
    value: str
    tolerance: str
    row_passed: tuple[bool, ...] | None
    decides: bool

    @property
    def passed(self) -> bool | None:
        """All rows within the bound (None if not checked)."""
        return None if self.row_passed is None else all(self.row_passed)


def bound_check(
    table: pd.DataFrame, value: str, tolerance: str, decides: bool = True
) -> BoundCheck:
    """Per row ``|table[value]| <= table[tolerance]`` (see :class:`BoundCheck`)."""
    rows = None
    if value in table.columns and tolerance in table.columns:
        rows = tuple(bool(v) for v in (table[value].abs() <= table[tolerance]))
    return BoundCheck(table, value, tolerance, rows, decides)


# --------------------------------------------------------------------------------------------
# the real-track kinds: dipped joint vs the P2 formula, wheel flat vs speed, convergence
@dataclass(frozen=True)
class TrackPointModel:
    """The track under one wheel as one mass-spring-damper, for the P2 formula.

    From the point dynamic stiffness of the infinite Euler-Bernoulli beam on the Kelvin
    foundation, ``D(omega) = 8 EI lambda^3``, ``lambda^4 = (k + i omega c - m omega^2)/(4 EI)``,
    expanded to first order in ``omega``: ``D = K_t + i omega C_t - omega^2 M_t`` with

    * ``K_t = 8 EI beta^3 = 2 k / beta`` (the static Winkler point stiffness,
      ``beta = (k / 4 EI)^(1/4)``),
    * ``M_t = (3/4) K_t m / k = 3 m / (2 beta)`` (the rail mass over ``3 / (2 beta)``),
    * ``C_t = (3/4) K_t c / k = 3 c / (2 beta)``,

    all per rail and per wheel, as the half model is (``k, c, m`` of one rail; the unsprung
    mass ``M_u`` is half a wheelset). With damping the real part of ``D`` also holds
    ``+(3/32) K_t (omega c / k)^2``, an apparent mass of ``-(3/32) K_t c^2 / k^2`` (-9 kg with
    the defaults); it is left out: it changes the P2 force by 0.3 %.

    Attributes
    ----------
    stiffness : float
        K_t [N/m].
    mass : float
        M_t [kg].
    damping : float
        C_t [N s/m].
    unsprung_mass : float
        M_u [kg], half the wheelset mass.
    beta : float
        [1/m].
    """

    stiffness: float
    mass: float
    damping: float
    unsprung_mass: float
    beta: float

    @property
    def p2_frequency(self) -> float:
        """``sqrt(K_t / (M_u + M_t)) / (2 pi)`` [Hz], the P2 resonance."""
        return math.sqrt(self.stiffness / (self.unsprung_mass + self.mass)) / (2 * math.pi)

    @property
    def p2_damping_ratio(self) -> float:
        """``C_t / (2 sqrt(K_t (M_u + M_t)))`` [1]."""
        return self.damping / (2 * math.sqrt(self.stiffness * (self.unsprung_mass + self.mass)))


def track_point_model(cfg: Config) -> TrackPointModel:
    """The track as one mass-spring-damper under a wheel (:class:`TrackPointModel`)."""
    rail, fd = cfg.track.rail, cfg.track.foundation
    EI, k, c, m = rail.bending_stiffness, fd.stiffness, fd.damping, rail.mass_per_length
    beta = (k / (4 * EI)) ** 0.25
    return TrackPointModel(
        stiffness=2 * k / beta,
        mass=3 * m / (2 * beta),
        damping=3 * c / (2 * beta),
        unsprung_mass=cfg.vehicle.wheelset_mass / 2,
        beta=beta,
    )


def p2_formula(
    static_load: float, total_angle: float, speed: float, track: TrackPointModel
) -> float:
    """The British Rail P2 force [N] (Jenkins et al., 1974).

    ``P2 = P0 + 2 alpha V sqrt(M_u / (M_u + M_t)) (1 - pi C_t / (4 sqrt(K_t (M_u + M_t))))
    sqrt(K_t M_u)``.

    Parameters
    ----------
    static_load : float
        P0 [N] per wheel.
    total_angle : float
        2 alpha [rad], the total change of slope at the joint (twice the half angle).
    speed : float
        V [m/s].
    track : TrackPointModel
    """
    mu, mt, kt, ct = track.unsprung_mass, track.mass, track.stiffness, track.damping
    damping_term = 1 - math.pi * ct / (4 * math.sqrt(kt * (mu + mt)))
    return static_load + total_angle * speed * math.sqrt(mu / (mu + mt)) * damping_term * (
        math.sqrt(kt * mu)
    )


@dataclass(frozen=True, eq=False)
class TracksCheck:
    """The real-track kinds: what decides and what informs.

    Attributes
    ----------
    convergence : ComparisonCheck
        DAF of each new kind at the default dt and mesh vs dt/4 and h/2 (decides).
    dipped_joint : DataFrame or None
        The P2 comparison (information: the formula is approximate).
    wheel_flat : DataFrame or None
        Peak force of the flatted wheel against speed (information).
    track : TrackPointModel
        The mapping of the track used by the P2 formula.
    passed : bool
    """

    convergence: ComparisonCheck
    dipped_joint: pd.DataFrame | None
    wheel_flat: pd.DataFrame | None
    track: TrackPointModel
    passed: bool

    @property
    def flat_maximum(self) -> tuple[float, float] | None:
        """(speed [km/h], peak force [N]) of the largest flat impact in the table."""
        if self.wheel_flat is None or self.wheel_flat.empty:
            return None
        row = self.wheel_flat.loc[self.wheel_flat.peak_N.idxmax()]
        return float(row.speed_kmh), float(row.peak_N)


def tracks_check(
    cfg: Config,
    convergence: pd.DataFrame,
    dipped_joint: pd.DataFrame | None = None,
    wheel_flat: pd.DataFrame | None = None,
) -> TracksCheck:
    """Judge the tables of :mod:`hsrdyna.verification.track_studies`: the convergence rows
    decide (``|rel_diff| <= tolerance``); the P2 ratios and the flat curve inform."""
    conv = comparison_check(convergence)
    return TracksCheck(
        convergence=conv,
        dipped_joint=dipped_joint,
        wheel_flat=wheel_flat,
        track=track_point_model(cfg),
        passed=conv.passed,
    )
