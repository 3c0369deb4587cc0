"""Verification of the real-track kinds (random profile, dipped joint, wheel flat):
convergence in dt and mesh; the dipped joint against the British Rail P2 formula with the
track mapped to :func:`track_point_model`; the wheel flat against speed
(:func:`tracks_check`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pandas as pd

from hsrdyna.config.loader import Config
from hsrdyna.verification.solver_checks import ComparisonCheck, comparison_check

__all__ = ["TrackPointModel", "TracksCheck", "p2_formula", "track_point_model", "tracks_check"]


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
