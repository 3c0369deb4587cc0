"""Observation outputs: what reaches the ground at points fixed on the track, and what the
passengers feel (car-body and bogie bounce accelerations).

At every stored sample the kernel (:func:`hsrdyna.kernels.record.observe`) records, for each
observation point x fixed on the track, the rail displacement and acceleration at x and the
ground force: the foundation force ``F = -∫ (k w + c ẇ) dx`` over one sleeper bay of length
:data:`GROUND_BAY` centred on x (positive downward, into the ground; exact for the Hermite
interpolant by 2-point Gauss quadrature on every element piece). On discrete track
(``track.support: discrete``) the ground force is instead the subgrade force of the sleeper
nearest to x, ``F = -(k_f z_b + c_f ż_b)`` with that sleeper's subgrade values (sections
applied) and its ballast-mass displacement z_b (upward positive, so F is again positive
downward, into the ground); the bay is then one sleeper spacing centred on x. A point is
recorded while the whole bay lies inside the computational window; before the window arrives
and after it has left, the three values are zero. Then, per car, the car body's bounce
acceleration at its centre and each bogie frame's bounce acceleration at its centre.

This module gives the same quantities in numpy for the t = 0 row and for tests
(:func:`observation_row`) and splits the kernel's packed block into named arrays
(:func:`split_observation`); the points are packed for the kernel by
:func:`hsrdyna.solver.packing.pack_points`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hsrdyna.config.params import FoundationParams, RailParams, TrackParams
from hsrdyna.physics.track import rail_shape

__all__ = [
    "GROUND_BAY",
    "ObservationHistories",
    "ground_bay",
    "nearest_sleeper",
    "observation_row",
    "split_observation",
]

#: Length of the bay over which the ground force is integrated on continuous track [m]: the
#: sleeper spacing 0.6 m (a constant until ``track.sleepers.spacing`` exists).
GROUND_BAY = 0.6


def ground_bay(track: TrackParams) -> float:
    """The bay of the observation points [m]: :data:`GROUND_BAY` on continuous track, the
    sleeper spacing on discrete track (a point is recorded while its bay is in the window)."""
    return track.sleepers.spacing if track.support == "discrete" else GROUND_BAY


def nearest_sleeper(track: TrackParams, x: np.ndarray) -> np.ndarray:
    """Position [m] of the sleeper ``x_first + j s`` nearest to each x (ties: the one behind)."""
    sl = track.sleepers
    j = np.ceil((np.asarray(x, dtype=float) - sl.first) / sl.spacing - 0.5)
    return sl.first + j * sl.spacing


_G = (0.5 - 0.5 / np.sqrt(3.0), 0.5 + 0.5 / np.sqrt(3.0))


@dataclass(frozen=True)
class ObservationHistories:
    """Observation histories of one run.

    Attributes
    ----------
    rail_displacement, rail_acceleration, ground_force : ndarray (n_out, n_points)
        [m], [m/s²], [N] at each observation point (0 while the window does not cover it).
    car_body_acceleration : ndarray (n_out, n_cars)
        Bounce acceleration of each car body at its centre [m/s²].
    bogie_acceleration : ndarray (n_out, 2 n_cars)
        Bounce acceleration of each bogie frame at its centre [m/s²], front to back.
    """

    rail_displacement: np.ndarray
    rail_acceleration: np.ndarray
    ground_force: np.ndarray
    car_body_acceleration: np.ndarray
    bogie_acceleration: np.ndarray


def split_observation(obs: np.ndarray, n_points: int, n_cars: int) -> ObservationHistories:
    """Named views of the kernel's observation block (n_out, 3 n_points + 3 n_cars)."""
    p, c = n_points, n_cars
    return ObservationHistories(
        rail_displacement=obs[:, :p],
        rail_acceleration=obs[:, p : 2 * p],
        ground_force=obs[:, 2 * p : 3 * p],
        car_body_acceleration=obs[:, 3 * p : 3 * p + c],
        bogie_acceleration=obs[:, 3 * p + c : 3 * p + 3 * c],
    )


def _interp(
    nodes: np.ndarray, field: np.ndarray, x: float, e: int, rail: RailParams | None = None
) -> float:
    L = nodes[e + 1] - nodes[e]
    N, _ = rail_shape((x - nodes[e]) / L, L, rail)
    return float(N @ field[2 * e : 2 * e + 4])


def observation_row(
    points: np.ndarray,
    nodes: np.ndarray,
    u: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    qdd: np.ndarray,
    n_cars: int,
    foundation: FoundationParams,
    bay: float = GROUND_BAY,
    ground: np.ndarray | None = None,
    rail: RailParams | None = None,
) -> np.ndarray:
    """One row of the observation block for a rail-only track state (numpy, as the kernel).

    Parameters
    ----------
    points : ndarray (n_points,)
        Observation points [m].
    nodes : ndarray (n_nodes,)
        Absolute node positions [m].
    u, v, a : ndarray (2 n_nodes,)
        Rail displacement, velocity and acceleration (w, θ per node).
    qdd : ndarray (10 n_cars,)
        Vehicle accelerations.
    n_cars : int
    foundation : FoundationParams
    bay : float
        Bay length [m].
    ground : ndarray (n_points,), optional
        Discrete track: each point's nearest-sleeper subgrade force ``-(k_f z_b + c_f ż_b)``
        [N] (downward), recorded instead of the bay integral where the point is covered.
    rail : RailParams, optional
        A Timoshenko rail interpolates through the IIE's weights (default: Hermite's).
    """
    npt = points.size
    row = np.zeros(3 * npt + 3 * n_cars)
    for p, x in enumerate(points):
        x0, x1 = x - bay / 2, x + bay / 2
        if x0 < nodes[0] or x1 > nodes[-1]:
            continue
        e = min(int(np.searchsorted(nodes, x, side="right")) - 1, nodes.size - 2)
        row[p] = _interp(nodes, u, x, e, rail)
        row[npt + p] = _interp(nodes, a, x, e, rail)
        if ground is not None:
            row[2 * npt + p] = ground[p]
            continue
        force = 0.0
        e0 = min(int(np.searchsorted(nodes, x0, side="right")) - 1, nodes.size - 2)
        for e in range(e0, nodes.size - 1):
            if nodes[e] >= x1:
                break
            s0, s1 = max(x0, nodes[e]), min(x1, nodes[e + 1])
            if s1 <= s0:
                continue
            for g in _G:
                xg = s0 + g * (s1 - s0)
                w = _interp(nodes, u, xg, e, rail)
                wd = _interp(nodes, v, xg, e, rail)
                force -= 0.5 * (s1 - s0) * (foundation.stiffness * w + foundation.damping * wd)
        row[2 * npt + p] = force
    q = np.asarray(qdd).reshape(n_cars, -1)
    row[3 * npt : 3 * npt + n_cars] = q[:, 0]
    row[3 * npt + n_cars :] = q[:, [2, 4]].ravel()
    return row
