"""Monolithic vehicle-track operators: the coupled system of paper eq. 13.

The coupled state is ``X = [u_rail (n_dof), q_vehicle (10)]``. Contact ``i`` couples them
through the vector ``b_i`` with ``delta_i = b_i @ X + eta_i``: ``b_i`` holds the Hermite weights
of the contact point on the rail DOFs and ``-1`` on the wheel DOF. The contact forces act on the
system as ``-sum_i f_i b_i`` (down on the rail, up on the wheel); their tangent stiffness adds
``sum_i k_t,i b_i b_iᵀ``.

These sparse operators serve the static equilibrium and the reference (monolithic
Newton-Raphson) integrator; the fast integrator works on the same equations split into rail and
vehicle blocks.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from hsrdyna.config.params import RailParams
from hsrdyna.model.build import Model
from hsrdyna.physics.supports import TrackLayout
from hsrdyna.physics.track import Mesh, interpolation_vector
from hsrdyna.physics.vehicle import N_DOF, WHEEL_DOFS

__all__ = [
    "banded_to_sparse",
    "coupled_matrices",
    "contact_vectors",
    "gravity_vector",
    "train_contact_vectors",
]


def banded_to_sparse(ab: np.ndarray) -> sp.csc_array:
    """Symmetric upper-banded storage -> scipy sparse matrix."""
    n = ab.shape[1]
    bw = ab.shape[0] - 1  # BANDWIDTH for the rail alone; wider with sleepers
    diags, offsets = [], []
    for d in range(bw + 1):
        diags.append(ab[bw - d, d:])
        offsets.append(d)
        if d:
            diags.append(ab[bw - d, d:])
            offsets.append(-d)
    return sp.diags_array(diags, offsets=offsets, shape=(n, n), format="csc")


def coupled_matrices(model: Model) -> tuple[sp.csc_array, sp.csc_array, sp.csc_array]:
    """Block-diagonal M, C, K of rail and vehicle (no contact), sparse, size n_dof + 10."""
    tr, hv = model.track, model.vehicle
    out = []
    vm = (hv.M, hv.C, hv.K) if model.train is None else model.train.block_matrices()
    for rail, veh in zip((tr.M, tr.C, tr.K), vm, strict=True):
        out.append(sp.block_diag([banded_to_sparse(rail), sp.csc_array(veh)], format="csc"))
    return out[0], out[1], out[2]


def contact_vectors(
    mesh: Mesh,
    positions: np.ndarray,
    wheel_dofs: np.ndarray | None = None,
    n_vehicle: int = N_DOF,
    layout: TrackLayout | None = None,
    rail: RailParams | None = None,
) -> np.ndarray:
    """Dense contact vectors ``b_i`` (rows), shape (nw, n_dof + n_vehicle), for wheel
    positions [m]; ``wheel_dofs`` are the wheels' indices in the vehicle vector (default one
    car's ``WHEEL_DOFS``), ``n_vehicle`` its size (a train: 10 per car); ``layout`` places the
    rail DOFs among the track's (default: the rail alone); a Timoshenko ``rail`` interpolates
    through the IIE's weights."""
    n = mesh.n_dof if layout is None else layout.n_dof
    wd = WHEEL_DOFS if wheel_dofs is None else wheel_dofs
    B = np.zeros((len(positions), n + n_vehicle))
    for i, x in enumerate(positions):
        dofs, w = interpolation_vector(mesh, float(x), rail)
        if layout is not None:
            dofs = layout.rail_dofs[dofs]
        B[i, dofs] = w
        B[i, n + wd[i]] = -1.0
    return B


def train_contact_vectors(model: Model, positions: np.ndarray) -> np.ndarray:
    """:func:`contact_vectors` of the model's train (or its single car) at wheel positions."""
    if model.train is None:
        return contact_vectors(
            model.mesh, positions, layout=model.layout, rail=model.config.track.rail
        )
    return contact_vectors(
        model.mesh,
        positions,
        model.train.global_wheel_dofs,
        model.train.n_dof,
        model.layout,
        model.config.track.rail,
    )


def gravity_vector(model: Model) -> np.ndarray:
    """External load of the coupled system: gravity on the vehicle [N] (the rail carries only
    the wheel loads; its self-weight would add a uniform offset that changes no force)."""
    n = model.track.K.shape[1]  # track DOFs (rail, and sleepers on discrete track)
    if model.train is None:
        F = np.zeros(n + N_DOF)
        F[n:] = model.vehicle.gravity_load
        return F
    F = np.zeros(n + model.train.n_dof)
    F[n:] = model.train.gravity_load
    return F
