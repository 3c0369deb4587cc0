"""The recording phase of the kernels (numba): the extremes of the contact forces, the sampled
histories and the observation row (rail at the points fixed on the track, the ground force,
the car bodies' and bogies' bounce accelerations) of a stored step.
"""

from __future__ import annotations

import math

from numba import njit

from hsrdyna.kernels.abi import (
    I_OUT_N,
    I_STRIDE,
    IW_CAR,
    IW_DOF,
    IW_LOSS,
    O_ETA,
    O_FORCE,
    O_RAIL,
    O_WHEEL,
    P_BAY,
    P_DISCRETE,
    P_FOUND_C,
    P_FOUND_K,
    PT_CF,
    PT_KF,
    PT_SLEEPER,
    PT_X,
    W_FMAX,
    W_FMIN,
    W_FORCE,
)
from hsrdyna.kernels.contact import (
    locate,
    rail_weights,
)

__all__ = ["observe", "record", "record_case", "sleeper_force"]


@njit(cache=True, _nrt=False)
def record_case(k, o, stride, N, dofs, eta_s, u, q, nq, wheel, iwheel, loss, out):
    """Phase 6 (:func:`record`) for one case: running extremes and contact-loss counts
    (into ``loss``); every stride-th global step, row ``o`` of its output block."""
    nw = iwheel.shape[1]
    for j in range(nw):
        fj = wheel[W_FORCE, j]
        if fj > wheel[W_FMAX, j]:
            wheel[W_FMAX, j] = fj
        if fj < wheel[W_FMIN, j]:
            wheel[W_FMIN, j] = fj
        if fj <= 0.0:
            loss[j] += 1
    if k % stride == 0:
        for j in range(nw):
            r = 0.0
            for c in range(4):
                r += N[j, c] * u[dofs[j, c]]
            out[O_FORCE, o, j] = wheel[W_FORCE, j]
            out[O_WHEEL, o, j] = q[iwheel[IW_CAR, j] * nq + iwheel[IW_DOF, j]]
            out[O_RAIL, o, j] = r
            out[O_ETA, o, j] = eta_s[j]


@njit(cache=True, _nrt=False)
def record(k, s, ictl, N, dofs, eta, u, q, nq, wheel, iwheel, out):
    """Phase 6: running extremes and contact-loss count of every step; every stride-th global
    step, a row of the output block (:func:`record_case`)."""
    o = ictl[I_OUT_N]
    stride = ictl[I_STRIDE]
    record_case(k, o, stride, N, dofs, eta[s], u, q, nq, wheel, iwheel, iwheel[IW_LOSS], out)
    if k % stride == 0:
        ictl[I_OUT_N] = o + 1


@njit(cache=True, _nrt=False)
def sleeper_force(points, p, nodes, rail_dof, n, u, v, guess):
    """The subgrade force ``-(k_f z_b + c_f ż_b)`` [N] (downward) of point p's nearest sleeper
    (at ``points[PT_SLEEPER, p]``) in the current mesh, searching from element ``guess``; 0 if
    no sleeper node of the mesh is there."""
    xs = points[PT_SLEEPER, p]
    n_nodes = nodes.shape[0]
    e = locate(nodes, xs, guess)
    if e < 0:
        return 0.0
    for q in range(e, min(e + 2, n_nodes)):
        if abs(nodes[q] - xs) < 1e-6:
            nxt = rail_dof[q + 1] if q + 1 < n_nodes else n
            if nxt - rail_dof[q] != 4:  # not a sleeper node
                return 0.0
            zb = rail_dof[q] + 3
            return -(points[PT_KF, p] * u[zb] + points[PT_CF, p] * v[zb])
    return 0.0


@njit(cache=True, _nrt=False)
def observe(o, par, points, nodes, rail_dof, u, a_, v, qdd, nq, ncar, pguess, N, obs):
    """Phase 6b: row ``o`` of the observation block at a stored sample: rail displacement and
    acceleration at each point and the ground force (positive downward): on continuous track
    ``-∫ (k w + c ẇ) dx`` over the bay centred on the point (2-point Gauss per element piece:
    exact for the cubic interpolant), on discrete track (``par[P_DISCRETE]``) the subgrade
    force ``-(k_f z_b + c_f ż_b)`` of the point's nearest sleeper (``points[PT_SLEEPER]``, found
    among the current window's sleeper nodes: a node with four DOFs, its ballast mass z_b at
    ``rail_dof + 3``); all zero when the bay is not inside the mesh; then the car-body and
    bogie bounce accelerations."""
    npt = points.shape[1]
    n_nodes = nodes.shape[0]
    n = u.shape[0]
    half = 0.5 * par[P_BAY]
    kf = par[P_FOUND_K]
    cf = par[P_FOUND_C]
    discrete = par[P_DISCRETE] != 0.0
    g1 = 0.5 - 0.5 / math.sqrt(3.0)
    g2 = 0.5 + 0.5 / math.sqrt(3.0)
    for p in range(npt):
        x = points[PT_X, p]
        x0 = x - half
        x1 = x + half
        if x0 < nodes[0] or x1 > nodes[n_nodes - 1]:
            obs[o, p] = 0.0
            obs[o, npt + p] = 0.0
            obs[o, 2 * npt + p] = 0.0
            continue
        e = locate(nodes, x, pguess[p])
        pguess[p] = e
        L = nodes[e + 1] - nodes[e]
        rail_weights(par, (x - nodes[e]) / L, L, N, 0)
        d0 = rail_dof[e]
        d1 = rail_dof[e + 1]
        obs[o, p] = N[0, 0] * u[d0] + N[0, 1] * u[d0 + 1] + N[0, 2] * u[d1] + N[0, 3] * u[d1 + 1]
        obs[o, npt + p] = (
            N[0, 0] * a_[d0] + N[0, 1] * a_[d0 + 1] + N[0, 2] * a_[d1] + N[0, 3] * a_[d1 + 1]
        )
        if discrete:
            obs[o, 2 * npt + p] = sleeper_force(points, p, nodes, rail_dof, n, u, v, e)
            continue
        e = locate(nodes, x0, e)
        force = 0.0
        while e < n_nodes - 1 and nodes[e] < x1:
            xl = nodes[e]
            L = nodes[e + 1] - xl
            s0 = max(x0, xl)
            s1 = min(x1, nodes[e + 1])
            if s1 > s0:
                d0 = rail_dof[e]
                d1 = rail_dof[e + 1]
                for gp in range(2):
                    xg = s0 + (g1 if gp == 0 else g2) * (s1 - s0)
                    rail_weights(par, (xg - xl) / L, L, N, 0)
                    w = N[0, 0] * u[d0] + N[0, 1] * u[d0 + 1] + N[0, 2] * u[d1]
                    w += N[0, 3] * u[d1 + 1]
                    wd = N[0, 0] * v[d0] + N[0, 1] * v[d0 + 1] + N[0, 2] * v[d1]
                    wd += N[0, 3] * v[d1 + 1]
                    force -= 0.5 * (s1 - s0) * (kf * w + cf * wd)
            e += 1
        obs[o, 2 * npt + p] = force
    c0 = 3 * npt
    for car in range(ncar):
        obs[o, c0 + car] = qdd[car * nq]
        obs[o, c0 + ncar + 2 * car] = qdd[car * nq + 2]
        obs[o, c0 + ncar + 2 * car + 1] = qdd[car * nq + 4]
