"""The reference solvers, readable numpy/scipy versions of what the compiled kernel does, kept
to verify it: :func:`integrate_reference` (the paper's Fig. 2: monolithic Newmark /
Newton-Raphson, fixed mesh) and :func:`reinject_reference` (the moving window's
re-injection).

Moving computational window: re-injection of the rail state onto the shifted mesh.

The window keeps one element pattern (fine around the wheels, coarse towards the ends) that
travels with the train in jumps of ``solver.reinjection_interval``. At each jump the rail
state — deflection and rotation, and their first and second time derivatives — is carried to
the new node positions by the Hermite interpolant of the old element that contains each new
node (paper §2.2.1); nodes that enter at the front start at rest. Because the pattern is only
translated, the rail matrices and their factorisation stay the same for the whole run.

The compiled version used by the integrator is :func:`hsrdyna.kernels.step.reinject`; this module
holds the readable numpy reference it is tested against.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from hsrdyna.config.params import RailParams
from hsrdyna.errors import ConvergenceError, MeshError
from hsrdyna.model.build import Model
from hsrdyna.physics.contact import hertz_force
from hsrdyna.physics.track import rail_deflection_at, rail_shape
from hsrdyna.physics.vehicle import WHEEL_DOFS
from hsrdyna.solver.coupling import coupled_matrices, gravity_vector, train_contact_vectors
from hsrdyna.solver.equilibrium import StaticState, static_equilibrium
from hsrdyna.solver.state import NewmarkConstants, RunResult

__all__ = ["integrate_reference", "reinject_reference"]


def reinject_reference(
    offsets: np.ndarray,
    old_origin: float,
    new_origin: float,
    fields: np.ndarray,
    rail: RailParams | None = None,
) -> np.ndarray:
    """Map nodal fields from the mesh at ``old_origin`` to the mesh at ``new_origin``.

    Parameters
    ----------
    offsets : ndarray (n_nodes,)
        Node offsets of the window pattern [m].
    old_origin, new_origin : float
        Absolute positions of the pattern before and after the shift [m].
    fields : ndarray (k, 2 n_nodes)
        Nodal (value, slope) pairs of k fields, e.g. deflection [m, rad], velocity and
        acceleration.
    rail : RailParams, optional
        A Timoshenko rail maps the deflection and the cross-section rotation through the old
        element's IIE shape functions; default (or Euler-Bernoulli): Hermite value and slope.

    Returns
    -------
    ndarray (k, 2 n_nodes)
        The fields on the new nodes; zero for nodes outside the old mesh.
    """
    old = old_origin + offsets
    new = new_origin + offsets
    e = np.clip(np.searchsorted(old, new, side="right") - 1, 0, old.size - 2)
    L = old[e + 1] - old[e]
    N, dN = rail_shape((new - old[e]) / L, L, rail)
    dofs = 2 * e[:, None] + np.arange(4)
    out = np.empty_like(fields)
    for f in range(fields.shape[0]):
        out[f, 0::2] = np.einsum("pk,pk->p", N, fields[f][dofs])
        out[f, 1::2] = np.einsum("pk,pk->p", dN, fields[f][dofs])
    outside = (new < old[0] - 1e-9) | (new > old[-1] + 1e-9)
    out[:, 0::2][:, outside] = 0.0
    out[:, 1::2][:, outside] = 0.0
    return out


def integrate_reference(
    model: Model, n_steps: int | None = None, static: StaticState | None = None
) -> RunResult:
    """Monolithic Newmark / Newton-Raphson (paper Fig. 2) in numpy/scipy, fixed mesh only.

    Every iteration assembles the full tangent ``A + Σ_i k_t,i b_i b_iᵀ`` of the coupled
    system and solves for the increment of all DOFs; the iteration stops when the contact
    forces change by less than ``solver.tolerance * P0``. Output every step.
    """
    if model.window:
        raise ValueError("integrate_reference works on a fixed mesh (solver.mode = 'fixed')")
    if model.config.track.rail.beam != "euler_bernoulli":
        raise ValueError(
            "integrate_reference has only the Euler-Bernoulli rail (track.rail.beam = "
            f"{model.config.track.rail.beam!r}): it lacks the in-element contact compliance"
        )
    sv = model.config.solver
    if static is None:
        static = static_equilibrium(model)
    n_steps = model.n_steps if n_steps is None else int(n_steps)
    nm = NewmarkConstants(model.time_step, sv.newmark_alpha, sv.newmark_delta)
    a0, a1, a2, a3, a4, a5 = nm.array
    M, C, K = coupled_matrices(model)
    Aeff = (K + a0 * M + a1 * C).tocsc()
    F = gravity_vector(model)
    P0 = model.vehicle.static_wheel_load
    tol = sv.tolerance * P0
    kh = model.hertz_constant
    X = np.concatenate([static.rail, static.vehicle])
    Vv = np.zeros_like(X)
    Aa = np.zeros_like(X)
    f = static.contact_force.copy()
    d = model.vehicle.wheel_offsets
    nd = model.track.K.shape[1]
    ridx = model.track_layout.rail_dofs
    hist = {k: np.empty((n_steps + 1, 4)) for k in ("f", "w", "r", "eta")}
    hist["f"][0] = f
    hist["w"][0] = static.vehicle[WHEEL_DOFS]
    hist["r"][0] = rail_deflection_at(model.mesh.nodes, static.rail[ridx], d)
    hist["eta"][0] = model.irregularity(d)
    iterations = 0
    for k in range(1, n_steps + 1):
        t = k * model.time_step
        pos = model.speed * t + d
        if pos.min() < model.mesh.nodes[0] or pos.max() > model.mesh.nodes[-1]:
            raise MeshError(f"a wheel left the rail mesh at t = {t:.6g} s")
        B = train_contact_vectors(model, pos)
        Bs = sp.csc_array(B)
        eta = model.irregularity(pos)
        rhs = F + M @ (a0 * X + a2 * Vv + a3 * Aa) + C @ (a1 * X + a4 * Vv + a5 * Aa)
        Xn = X.copy()
        for _ in range(sv.max_iterations):
            delta = B @ Xn + eta
            f_old = hertz_force(delta, kh)
            R = Aeff @ Xn + B.T @ f_old - rhs
            kt = 1.5 * kh * np.sqrt(np.maximum(delta, 0.0))
            J = (Aeff + Bs.T @ sp.diags_array(kt) @ Bs).tocsc()
            Xn = Xn - splu(J).solve(R)
            f = hertz_force(B @ Xn + eta, kh)
            iterations += 1
            if np.max(np.abs(f - f_old)) < tol:
                break
        else:
            raise ConvergenceError(
                f"reference Newton-Raphson did not converge at t = {t:.6g} s (step {k})"
            )
        An = a0 * (Xn - X) - a2 * Vv - a3 * Aa
        Vv = Vv + model.time_step * ((1 - sv.newmark_delta) * Aa + sv.newmark_delta * An)
        Aa, X = An, Xn
        hist["f"][k] = f
        hist["w"][k] = X[nd + WHEEL_DOFS]
        hist["r"][k] = B[:, :nd] @ X[:nd]
        hist["eta"][k] = eta
    return RunResult(
        time=np.arange(n_steps + 1) * model.time_step,
        contact_force=hist["f"],
        wheel_displacement=hist["w"],
        rail_displacement_at_wheel=hist["r"],
        irregularity_at_wheel=hist["eta"],
        max_contact_force=hist["f"].max(axis=0),
        min_contact_force=hist["f"].min(axis=0),
        loss_fraction=(hist["f"][1:] <= 0).mean(axis=0),
        newton_iterations=iterations,
        n_steps=n_steps,
        static=static,
    )
