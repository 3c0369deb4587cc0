"""Verification of the vehicle: its eigenfrequencies on rigid supports, code
(:func:`hsrdyna.physics.vehicle.eigenfrequencies_rigid_rail`) against a hand derivation
(:func:`hand_eigenfrequencies`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from hsrdyna.config.loader import Config
from hsrdyna.config.params import VehicleParams
from hsrdyna.physics.vehicle import eigenfrequencies_rigid_rail

__all__ = ["VehicleCheck", "hand_eigenfrequencies", "vehicle_check"]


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
    """:func:`hsrdyna.physics.vehicle.eigenfrequencies_rigid_rail` vs
    :func:`hand_eigenfrequencies`."""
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
