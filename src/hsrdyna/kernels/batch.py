"""The batched time-stepping kernel: every case of a batch advances in one loop.

The cases of a study batch share the speed, the mesh, the time step, the track and the
vehicle: everything but the irregularity. Their wheels stand at the same places at every
step, so they share the effective track matrix and its factor, the element under each
wheel, the cached inverse columns and the contact flexibility ``G``; only the states, the
contact forces and the irregularity differ. :func:`advance_batch` therefore runs one step
for all ``B`` cases at once:

* the element search, the inverse columns, the window shift's bookkeeping and the contact
  flexibility ``G`` are done once per step, not once per case;
* the banded solve of the track predictor, a recurrence whose speed for one case is bounded
  by the latency of one multiply and one subtraction per row, runs four cases at a time in
  one loop (:func:`cho_solve4`): four independent chains keep the core's floating-point
  units busy (about 3x the throughput of one chain);
* the rest of a case's step (the predictor's banded product, the corrector, the Newmark
  update, the records) runs the one-at-a-time kernel's own functions on that case's rows
  (the states are stored case by case, ``(B, n)``): these loops are already vectorised along
  the track DOFs;
* each case keeps its own contact state: its own Newton-Raphson iteration on its contact
  forces (:func:`hsrdyna.kernels.contact.solve_contact`, called case by case), its own running
  extremes, contact-loss counts and Newton count.

Every case sees exactly the floating-point operations of the one-at-a-time kernel
(:func:`hsrdyna.kernels.step.advance`) in the same order: the loops over cases only interleave
independent lanes, and no fastmath is used. The results are bitwise those of the
one-at-a-time kernel, which stays the reference (``tests/test_batch.py``).

Where it applies (:func:`hsrdyna.kernels.lanes.lanes_apply`: a single car on continuous
Euler-Bernoulli track, the default study) the call goes to the lane kernel
(:func:`hsrdyna.kernels.lanes.advance_lanes`), which runs the cases as SIMD lanes with the
same per-case operations; ``ictl[I_NO_LANES] = 1`` keeps the case-by-case path below.

The packed arguments are those of the one-at-a-time kernel with a case axis (the
parameter table :data:`hsrdyna.kernels.abi.ADVANCE_BATCH_PARAMS`, ``docs/kernel.md``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hsrdyna.kernels.abi import (
    CHAIN_COLS,
    I_FAIL_CASE,
    I_MAXIT,
    I_N_STEPS,
    I_NO_LANES,
    I_OUT_N,
    I_REINJECTIONS,
    I_STEP,
    I_STEP0,
    I_STRIDE,
    I_WINDOW,
    IW_COLS,
    N_WHEEL_F,
    N_WHEEL_I,
    NON_FINITE,
    NOT_CONVERGED,
    O_RAIL,
    OK,
    OUT_OF_MESH,
    P_CORRECTOR,
    P_DT,
    P_EI,
    P_HERTZ,
    P_KGA,
    P_ORIGIN,
    P_SHIFT,
    P_SPEED,
    P_TOL,
    S_ACC,
    S_DISP,
    S_VEL,
    W_FORCE,
    W_FPREV,
)
from hsrdyna.kernels.banded import band_solve, nonzero_diagonals
from hsrdyna.kernels.columns import column_supports
from hsrdyna.kernels.contact import (
    add_in_element_compliance,
    flexibility,
    locate_contacts,
    solve_contact,
    trial_penetration,
)
from hsrdyna.kernels.lanes import advance_lanes, lanes_apply
from hsrdyna.kernels.predictor import predictor_load, transpose_vehicle, vehicle_predictor
from hsrdyna.kernels.record import observe, record_case
from hsrdyna.kernels.step import correct, note_failure, reinject_beam, wheels_finite

__all__ = ["advance_batch"]


@njit(cache=True, _nrt=False)
def cho_solve4(fac, b0, b1, b2, b3, x0, x1, x2, x3):
    """Four bandwidth-3 solves ``A x_k = b_k`` in one loop: each chain is
    :func:`hsrdyna.kernels.banded.cho_solve`'s, operation for operation (x_k may alias b_k); the
    four are independent, so the core overlaps their latency."""
    n = fac.shape[0]
    p1 = p2 = p3 = 0.0
    q1 = q2 = q3 = 0.0
    r1 = r2 = r3 = 0.0
    s1 = s2 = s3 = 0.0
    for j in range(n):  # forward: Uᵀ y = b
        f0 = fac[j, 0]
        f1 = fac[j, 1]
        f2 = fac[j, 2]
        f3 = fac[j, 3]
        yp = b0[j] * f0 - f3 * p3 - f2 * p2
        yq = b1[j] * f0 - f3 * q3 - f2 * q2
        yr = b2[j] * f0 - f3 * r3 - f2 * r2
        ys = b3[j] * f0 - f3 * s3 - f2 * s2
        yp -= f1 * p1
        yq -= f1 * q1
        yr -= f1 * r1
        ys -= f1 * s1
        x0[j] = yp
        x1[j] = yq
        x2[j] = yr
        x3[j] = ys
        p3 = p2
        p2 = p1
        p1 = yp
        q3 = q2
        q2 = q1
        q1 = yq
        r3 = r2
        r2 = r1
        r1 = yr
        s3 = s2
        s2 = s1
        s1 = ys
    p1 = p2 = p3 = 0.0
    q1 = q2 = q3 = 0.0
    r1 = r2 = r3 = 0.0
    s1 = s2 = s3 = 0.0
    for i in range(n - 1, -1, -1):  # backward: U x = y
        f0 = fac[i, 0]
        f4 = fac[i, 4]
        f5 = fac[i, 5]
        f6 = fac[i, 6]
        xp = x0[i] * f0 - f6 * p3 - f5 * p2
        xq = x1[i] * f0 - f6 * q3 - f5 * q2
        xr = x2[i] * f0 - f6 * r3 - f5 * r2
        xs = x3[i] * f0 - f6 * s3 - f5 * s2
        xp -= f4 * p1
        xq -= f4 * q1
        xr -= f4 * r1
        xs -= f4 * s1
        x0[i] = xp
        x1[i] = xq
        x2[i] = xr
        x3[i] = xs
        p3 = p2
        p2 = p1
        p1 = xp
        q3 = q2
        q2 = q1
        q1 = xq
        r3 = r2
        r2 = r1
        r1 = xr
        s3 = s2
        s2 = s1
        s1 = xs


@njit(cache=True, _nrt=False)
def predict_all(
    par, Md, Cd, cmask, fac, vt, vload, u, v, a, q, qd, qdd, p_pad, c_pad, rhs, ustar, rv, qstar
):
    """Phase 3 for all cases (rows b of the (B, .) arrays): the track loads, the banded
    solves four cases at a time on bandwidth 3 (else one by one), the vehicles (``vt``: their
    matrices transposed, :func:`hsrdyna.kernels.step.transpose_vehicle`)."""
    B = u.shape[0]
    for b in range(B):
        predictor_load(par, Md, Cd, cmask, u[b], v[b], a[b], p_pad, c_pad, rhs[b])
    b = 0
    if fac.shape[1] == 7:
        while b + 4 <= B:
            cho_solve4(
                fac,
                rhs[b],
                rhs[b + 1],
                rhs[b + 2],
                rhs[b + 3],
                ustar[b],
                ustar[b + 1],
                ustar[b + 2],
                ustar[b + 3],
            )
            b += 4
    while b < B:
        band_solve(fac, rhs[b], ustar[b])
        b += 1
    for b in range(B):
        vehicle_predictor(par, vt, vload, q[b], qd[b], qdd[b], rv, qstar[b])


@njit(cache=True)
def advance_batch(
    ictl,
    par,
    offsets,
    rail_dof,
    carry,
    bands,
    fac,
    vmat,
    vload,
    eta,
    rail,
    veh,
    wheel,
    iwheel,
    loss,
    newton,
    cols,
    out,
    points,
    obs,
):
    """Advance ``B`` cases that share everything but their irregularity
    ``ictl[I_N_STEPS]`` Newmark steps from global step ``ictl[I_STEP0]``.

    The arguments are those of :func:`hsrdyna.kernels.step.advance` with a case axis
    (:data:`hsrdyna.kernels.abi.ADVANCE_BATCH_PARAMS`): ``eta`` (n_steps, B, nw), ``rail``
    (3, B, n), ``veh`` (3, B, nv), ``wheel`` (N_WHEEL_F_BATCH, B, nw) (the offsets are those
    of case 0; row ``W_FPREV`` holds the previous step's forces, the trains' Newton start),
    ``loss`` (B, nw) contact-loss counts, ``newton`` (B,) Newton iterations, ``out``
    (N_OUT, B, n_out, nw), ``obs`` (B, n_out, n_obs). The mesh, the wheel elements, the
    cached columns and the counters of ``ictl`` are shared. On an error
    ``ictl[I_FAIL_CASE]`` names the case that failed (-1: all of them, a wheel off the
    mesh); the states are then left part-way through the failing step.

    Returns
    -------
    status : int
        OK, NOT_CONVERGED, OUT_OF_MESH or NON_FINITE (:mod:`hsrdyna.kernels.abi`).
    """
    nw = wheel.shape[2]
    if ictl[I_NO_LANES] == 0 and lanes_apply(par, fac, iwheel, nw):
        return advance_lanes(
            ictl,
            par,
            offsets,
            rail_dof,
            carry,
            bands,
            fac,
            vmat,
            vload,
            eta,
            rail,
            veh,
            wheel,
            iwheel,
            loss,
            newton,
            cols,
            out,
            points,
            obs,
        )
    return advance_cases(
        ictl,
        par,
        offsets,
        rail_dof,
        carry,
        bands,
        fac,
        vmat,
        vload,
        eta,
        rail,
        veh,
        wheel,
        iwheel,
        loss,
        newton,
        cols,
        out,
        points,
        obs,
    )


@njit(cache=True)
def advance_cases(
    ictl,
    par,
    offsets,
    rail_dof,
    carry,
    bands,
    fac,
    vmat,
    vload,
    eta,
    rail,
    veh,
    wheel,
    iwheel,
    loss,
    newton,
    cols,
    out,
    points,
    obs,
):
    """The case-by-case path of :func:`advance_batch`: every case through the one-at-a-time
    kernel's scalar functions on its own rows (trains, discrete track, the Timoshenko rail,
    and under numba's JIT without LLVM's SLP vectoriser). Same arguments and return."""
    B = rail.shape[1]
    n = rail.shape[2]
    nw = wheel.shape[2]
    nv = veh.shape[2]
    nq = vmat.shape[2]
    bw = (bands.shape[1] - 1) // 2
    n_steps = ictl[I_N_STEPS]
    step0 = ictl[I_STEP0]
    maxit = ictl[I_MAXIT]
    stride = ictl[I_STRIDE]
    window = ictl[I_WINDOW] != 0
    dt = par[P_DT]
    speed = par[P_SPEED]
    shift = par[P_SHIFT]
    n_nodes = offsets.shape[0]
    nodes = np.empty(n_nodes)
    for p in range(n_nodes):
        nodes[p] = par[P_ORIGIN] + offsets[p]
    p_pad = np.zeros(n + 2 * bw)
    c_pad = np.zeros(n + 2 * bw)
    rhs = np.empty((B, n))
    ustar = np.empty((B, n))
    corr = np.zeros(n)  # (a train on discrete track: zeros at every step's correction)
    bload = np.empty(n)
    flat = rail.reshape((rail.shape[0] * B, n))  # the window shift: every field of every case
    work = np.empty((rail.shape[0] * B, n))
    rv = np.empty(nv + 2 * vmat.shape[2])
    qstar = np.empty((B, nv))
    N = np.empty((nw, 4))
    dofs = np.empty((nw, 4), dtype=np.int64)
    G = np.empty((nw, nw))
    W = np.empty((nw, 4))
    dstar = np.empty(nw)
    delta = np.empty(nw)
    nwork = np.empty((6, nw))
    nJ = np.empty((nw, nw))
    nA = np.empty((nw, nw))
    supp = np.full((2, n_nodes), -1, dtype=np.int64)  # trains: column supports, by element
    supported = par[P_CORRECTOR] != 0.0 and fac.shape[1] == CHAIN_COLS
    nopad = np.empty(0)  # correct() writes no predictors: p_pad is shared by the cases
    npt = points.shape[1]
    pguess = np.zeros((B, npt), dtype=np.int64)
    N1 = np.empty((1, 4))
    ncar = vmat.shape[1]
    vt = np.empty_like(vmat)  # the vehicle matrices transposed (predictor and correction)
    transpose_vehicle(vmat, vt)
    timoshenko = par[P_KGA] != 0.0
    cw = np.zeros(nw)  # Timoshenko rail: the in-element compliance under each wheel [m/N]
    wheel0 = np.empty((N_WHEEL_F, nw))  # the shared wheel offsets, for the element search
    for r in range(N_WHEEL_F):
        for j in range(nw):
            wheel0[r, j] = wheel[r, 0, j]
    f = wheel[W_FORCE]
    fprev = wheel[W_FPREV]
    u = rail[S_DISP]
    v = rail[S_VEL]
    a = rail[S_ACC]
    q = veh[S_DISP]
    qd = veh[S_VEL]
    qdd = veh[S_ACC]
    Md = bands[0]
    Cd = bands[1]
    cmask = np.zeros(2 * bw + 1, dtype=np.int64)  # diagonals of C that hold a non-zero
    nonzero_diagonals(Cd, cmask)
    g = nwork[0]
    gt = nwork[1]
    dtrial = nwork[2]
    ftrial = nwork[3]
    dx = nwork[4]
    bwork = nwork[5]
    ictl[I_FAIL_CASE] = -1
    for s in range(n_steps):
        k = step0 + s + 1
        t = k * dt
        xc = speed * t
        ictl[I_STEP] = k
        if window and xc > par[P_ORIGIN] + shift + 1e-12:
            new_origin = par[P_ORIGIN] + shift
            ei, kga = par[P_EI], par[P_KGA]
            reinject_beam(offsets, rail_dof, carry, par[P_ORIGIN], new_origin, flat, work, ei, kga)
            par[P_ORIGIN] = new_origin
            for p in range(n_nodes):
                nodes[p] = new_origin + offsets[p]
            if iwheel.shape[0] == N_WHEEL_I + 1:  # no column store: drop the cache
                for j in range(nw):
                    iwheel[IW_COLS, j] = -1
            ictl[I_REINJECTIONS] += 1
        if not locate_contacts(par, xc, t, nodes, rail_dof, fac, wheel0, iwheel, N, dofs, cols):
            return OUT_OF_MESH
        if supported:
            column_supports(iwheel, cols, supp)
        predict_all(
            par,
            Md,
            Cd,
            cmask,
            fac,
            vt,
            vload,
            u,
            v,
            a,
            q,
            qd,
            qdd,
            p_pad,
            c_pad,
            rhs,
            ustar,
            rv,
            qstar,
        )
        flexibility(N, dofs, cols, vmat, iwheel, G)
        if timoshenko:
            add_in_element_compliance(par, xc, nodes, wheel0, iwheel, G, cw)
        o = ictl[I_OUT_N]
        for b in range(B):
            fb = f[b]
            trial_penetration(eta[s, b], N, dofs, ustar[b], qstar[b], nq, iwheel, dstar)
            if nw > 4:  # start the Newton from the forces extrapolated linearly in time
                fp = fprev[b]
                for j in range(nw):
                    fj = fb[j]
                    if fj > 0.0 and fp[j] > 0.0:
                        fb[j] = max(2.0 * fj - fp[j], 0.0)
                    fp[j] = fj
            it, res = solve_contact(
                fb,
                dstar,
                G,
                par[P_HERTZ],
                par[P_TOL],
                maxit,
                delta,
                g,
                gt,
                dtrial,
                ftrial,
                dx,
                bwork,
                nJ,
                nA,
            )
            newton[b] += it
            if res != res or it > maxit:
                note_failure(par, ictl, t, res, xc, it)
                ictl[I_FAIL_CASE] = b
                return NON_FINITE if res != res else NOT_CONVERGED
            ub = u[b]
            vb = v[b]
            ab = a[b]
            qb = q[b]
            correct(
                par,
                N,
                cols,
                fb,
                ustar[b],
                qstar[b],
                vt,
                iwheel,
                ub,
                vb,
                ab,
                qb,
                qd[b],
                qdd[b],
                W,
                corr,
                fac,
                dofs,
                bload,
                supp,
                nopad,
                nopad,
            )
            if not wheels_finite(fb, iwheel, qb, nq):
                note_failure(par, ictl, t, res, xc, it)
                ictl[I_FAIL_CASE] = b
                return NON_FINITE
            if k % stride == 0:
                observe(
                    o,
                    par,
                    points,
                    nodes,
                    rail_dof,
                    ub,
                    ab,
                    vb,
                    qdd[b],
                    nq,
                    ncar,
                    pguess[b],
                    N1,
                    obs[b],
                )
            record_case(
                k,
                o,
                stride,
                N,
                dofs,
                eta[s, b],
                ub,
                qb,
                nq,
                wheel[:, b],
                iwheel,
                loss[b],
                out[:, b],
            )
            if timoshenko and k % stride == 0:  # the rail under the wheel: N u - c f
                for j in range(nw):
                    out[O_RAIL, b, o, j] -= cw[j] * fb[j]
        if k % stride == 0:
            ictl[I_OUT_N] = o + 1
    ictl[I_STEP] = step0 + n_steps
    return OK
