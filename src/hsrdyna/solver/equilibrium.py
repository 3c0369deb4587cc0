"""Static equilibrium of vehicle and rail on the non-linear Hertz springs (docs/model.md §5).

Solved, not assumed: Newton-Raphson on the monolithic static problem
``K X + sum_i f_i(delta_i) b_i = F_gravity`` from a starting point in which every wheel carries
its statically determinate share ``P0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import solveh_banded
from scipy.sparse.linalg import spsolve

from hsrdyna.errors import ConvergenceError
from hsrdyna.model.build import Model
from hsrdyna.physics.contact import hertz_force
from hsrdyna.physics.track import in_element_deflection, interpolation_vector
from hsrdyna.physics.vehicle import WHEEL_DOFS
from hsrdyna.solver.coupling import coupled_matrices, gravity_vector, train_contact_vectors

__all__ = ["StaticState", "static_equilibrium"]


@dataclass(frozen=True)
class StaticState:
    """Static solution at t = 0.

    Attributes
    ----------
    rail : ndarray (n_dof,)
        Rail nodal deflections [m] and rotations [rad].
    vehicle : ndarray (10 n_cars,)
        Vehicle DOFs [m, rad], car by car.
    contact_force : ndarray (4 n_cars,)
        Static wheel-rail forces [N].
    penetration : ndarray (4 n_cars,)
        Hertz penetrations [m].
    iterations : int
        Newton iterations used.
    """

    rail: np.ndarray
    vehicle: np.ndarray
    contact_force: np.ndarray
    penetration: np.ndarray
    iterations: int


def _initial_guess_train(model: Model, eta: np.ndarray) -> np.ndarray:
    """:func:`_initial_guess` for a train of several cars: each wheel its car's P0, each car's
    sprung DOFs from its own block."""
    tr, mesh = model.train, model.mesh
    P0, n = tr.static_wheel_load, model.track.K.shape[1]
    load = np.zeros(n)
    rail = model.config.track.rail
    weights = [interpolation_vector(mesh, float(x), rail) for x in tr.wheel_offsets]
    if model.layout is not None:  # rail DOFs among sleeper DOFs (discrete track)
        weights = [(model.layout.rail_dofs[dofs], w) for dofs, w in weights]
    for i, (dofs, w) in enumerate(weights):
        load[dofs] -= P0[i] * w
    u = solveh_banded(model.track.K, load)
    q = np.zeros(tr.n_dof)
    gw = tr.global_wheel_dofs
    for i, (dofs, w) in enumerate(weights):
        delta0 = (P0[i] / model.hertz_constant) ** (2.0 / 3.0)
        q[gw[i]] = w @ u[dofs] + eta[i] - delta0
    up = np.arange(6)
    for c, car in enumerate(tr.cars):
        o = 10 * c
        K = car.K
        q[o + up] = np.linalg.solve(
            K[np.ix_(up, up)],
            car.gravity_load[up] - K[np.ix_(up, WHEEL_DOFS)] @ q[o + WHEEL_DOFS],
        )
    return np.concatenate([u, q])


def _initial_guess(model: Model, eta: np.ndarray) -> np.ndarray:
    if model.train is not None and model.train.n_cars > 1:
        return _initial_guess_train(model, eta)
    hv, mesh = model.vehicle, model.mesh
    P0, n = hv.static_wheel_load, model.track.K.shape[1]
    load = np.zeros(n)
    positions = hv.wheel_offsets
    weights = [interpolation_vector(mesh, float(x), model.config.track.rail) for x in positions]
    if model.layout is not None:  # rail DOFs among sleeper DOFs (discrete track)
        weights = [(model.layout.rail_dofs[dofs], w) for dofs, w in weights]
    for dofs, w in weights:
        load[dofs] -= P0 * w
    u = solveh_banded(model.track.K, load)
    delta0 = (P0 / model.hertz_constant) ** (2.0 / 3.0)
    q = np.zeros(10)
    for i, (dofs, w) in enumerate(weights):
        q[WHEEL_DOFS[i]] = w @ u[dofs] + eta[i] - delta0
    up = np.arange(6)
    K = hv.K
    q[up] = np.linalg.solve(
        K[np.ix_(up, up)], hv.gravity_load[up] - K[np.ix_(up, WHEEL_DOFS)] @ q[WHEEL_DOFS]
    )
    return np.concatenate([u, q])


def _series_penetration(s: np.ndarray, c: np.ndarray, kh: float) -> np.ndarray:
    """The Hertz penetration ``delta`` [m] of wheels whose contact point has the in-element
    compliance ``c`` [m/N] in series: ``delta + c kh max(delta, 0)^1.5 = s`` (Newton, from
    ``s``; ``delta = s`` where ``s <= 0``)."""
    d = np.array(s, dtype=float)
    pos = d > 0
    for _ in range(60):
        r = d + c * kh * np.maximum(d, 0.0) ** 1.5 - s
        dr = 1.0 + 1.5 * c * kh * np.sqrt(np.maximum(d, 0.0))
        step = np.where(pos, r / dr, 0.0)
        d = np.where(pos, np.maximum(d - step, 0.5 * d), d)
        if np.all(np.abs(step) <= 1e-15 + 1e-13 * np.abs(d)):
            break
    return d


def static_equilibrium(model: Model) -> StaticState:
    """Solve the static equilibrium of the case at t = 0 (car centre at x = 0).

    Raises
    ------
    ConvergenceError
        If Newton-Raphson does not reach ``solver.tolerance * P0`` within
        ``solver.max_iterations``.
    """
    cfg = model.config.solver
    positions = model.vehicle.wheel_offsets if model.train is None else model.train.wheel_offsets
    eta = model.irregularity(positions)
    _, _, K = coupled_matrices(model)
    F = gravity_vector(model)
    B = train_contact_vectors(model, positions)
    Bs = sp.csc_array(B)
    X = _initial_guess(model, eta)
    nt = model.track.K.shape[1]
    P0 = model.vehicle.static_wheel_load
    tol = cfg.tolerance * P0
    kh = model.hertz_constant
    comp = in_element_deflection(model.mesh.nodes, positions, model.config.track.rail, 1.0)
    timoshenko = np.any(comp)
    for it in range(1, max(cfg.max_iterations, 20) + 1):
        delta = B @ X + eta
        if timoshenko:  # the in-element compliance c in series: delta + c kh delta^1.5 = s
            delta = _series_penetration(delta, comp, kh)
        f = hertz_force(delta, kh)
        R = K @ X + B.T @ f - F
        if np.max(np.abs(R)) < tol:
            return StaticState(X[:nt], X[nt:], f, delta, it - 1)
        kt = 1.5 * kh * np.sqrt(np.maximum(delta, 0.0))
        if timoshenko:
            kt = kt / (1.0 + comp * kt)
        if not np.all(kt > 0):
            raise ConvergenceError(
                "static equilibrium: a wheel carries no load (penetration "
                f"{delta} m); the vehicle cannot stand on the rail"
            )
        J = (K + Bs.T @ sp.diags_array(kt) @ Bs).tocsc()
        X = X - spsolve(J, R)
    raise ConvergenceError(
        f"static equilibrium did not converge in {it} Newton iterations: max residual "
        f"{np.max(np.abs(R)):.3e} N > {tol:.3e} N"
    )
