"""10-DOF half vehicle: car body and two bogies in bounce and pitch, four wheelsets.

DOF order (paper eq. 1): ``[v_c, phi_c, v_t1, phi_t1, v_t2, phi_t2, v_w1, v_w2, v_w3, v_w4]``.
Displacements [m] positive upward, pitch [rad] positive nose-up: a point of a body at
longitudinal offset ``s`` (positive towards the front) moves ``v + s*phi``. Bogie 1 and wheel 1
lead. The model carries half of every published full-vehicle mass, inertia, stiffness and
damping (one rail, docs/model.md §1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hsrdyna.config.params import VehicleParams

__all__ = [
    "N_DOF",
    "WHEEL_DOFS",
    "HalfVehicle",
    "half_vehicle",
    "wheel_offsets",
    "static_wheel_load",
    "eigenfrequencies_rigid_rail",
]

N_DOF = 10
WHEEL_DOFS = np.array([6, 7, 8, 9])


@dataclass(frozen=True)
class HalfVehicle:
    """Matrices of the half vehicle.

    Attributes
    ----------
    M, C, K : ndarray, shape (10, 10)
        Mass [kg, kg m^2], damping [N s/m ...] and stiffness [N/m ...] matrices. The wheels have
        no support of their own: K is singular until the contact springs are added.
    gravity_load : ndarray, shape (10,)
        ``-M g`` on the translational DOFs [N], zero on the pitch DOFs (paper eq. 2).
    wheel_offsets : ndarray, shape (4,)
        Longitudinal wheel positions relative to the car centre [m], leading wheel first.
    static_wheel_load : float
        Static load of each wheel on the rail, P0 [N].
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    gravity_load: np.ndarray
    wheel_offsets: np.ndarray
    static_wheel_load: float


def wheel_offsets(p: VehicleParams) -> np.ndarray:
    """Wheel offsets from the car centre, ``[Lc+Lt, Lc-Lt, -Lc+Lt, -Lc-Lt]`` [m]."""
    lc, lt = p.bogie_half_distance, p.wheelbase_half
    return np.array([lc + lt, lc - lt, -lc + lt, -lc - lt])


def static_wheel_load(p: VehicleParams, gravity: float) -> float:
    """Static wheel load ``P0 = (Mc/4 + Mt/2 + Mw) g`` of the half model [N]."""
    return (p.car_body_mass / 8 + p.bogie_mass / 4 + p.wheelset_mass / 2) * gravity


def _connections(p: VehicleParams) -> list[tuple[np.ndarray, float, float]]:
    """Each suspension element as (b, k, c): it acts on the relative displacement ``b @ q``."""
    lc, lt = p.bogie_half_distance, p.wheelbase_half
    k1, c1 = p.primary_stiffness / 2, p.primary_damping / 2
    k2, c2 = p.secondary_stiffness / 2, p.secondary_damping / 2
    out = []
    # secondary: car body at s = +Lc / -Lc to bogie 1 / 2
    for bogie, s in ((2, lc), (4, -lc)):
        b = np.zeros(N_DOF)
        b[0], b[1], b[bogie] = 1.0, s, -1.0
        out.append((b, k2, c2))
    # primary: bogie at s = +Lt / -Lt to its leading / trailing wheel
    for bogie, wheels in ((2, (6, 7)), (4, (8, 9))):
        for wheel, s in zip(wheels, (lt, -lt), strict=True):
            b = np.zeros(N_DOF)
            b[bogie], b[bogie + 1], b[wheel] = 1.0, s, -1.0
            out.append((b, k1, c1))
    return out


def half_vehicle(p: VehicleParams, gravity: float = 9.81) -> HalfVehicle:
    """Assemble the half-vehicle matrices and loads.

    Parameters
    ----------
    p : VehicleParams
        Full-vehicle parameters (halved here).
    gravity : float
        g [m/s^2].
    """
    masses = (
        np.array(
            [
                p.car_body_mass,
                p.car_body_pitch_inertia,
                p.bogie_mass,
                p.bogie_pitch_inertia,
                p.bogie_mass,
                p.bogie_pitch_inertia,
                *([p.wheelset_mass] * 4),
            ]
        )
        / 2
    )
    M = np.diag(masses)
    K = np.zeros((N_DOF, N_DOF))
    C = np.zeros((N_DOF, N_DOF))
    for b, k, c in _connections(p):
        K += k * np.outer(b, b)
        C += c * np.outer(b, b)
    translational = np.array([1, 0, 1, 0, 1, 0, 1, 1, 1, 1], dtype=float)
    gravity_load = -masses * translational * gravity
    return HalfVehicle(
        M=M,
        C=C,
        K=K,
        gravity_load=gravity_load,
        wheel_offsets=wheel_offsets(p),
        static_wheel_load=static_wheel_load(p, gravity),
    )


def eigenfrequencies_rigid_rail(p: VehicleParams) -> np.ndarray:
    """Undamped natural frequencies [Hz] of car body and bogies with the wheels held fixed.

    Solves the generalised eigenproblem of the 6 sprung DOFs of :func:`half_vehicle`
    (wheel DOFs removed); sorted ascending.
    """
    hv = half_vehicle(p)
    idx = np.arange(6)
    from scipy.linalg import eigh

    w2 = eigh(hv.K[np.ix_(idx, idx)], hv.M[np.ix_(idx, idx)], eigvals_only=True)
    return np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
