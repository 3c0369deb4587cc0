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
  forces (:func:`hsrdyna.kernels.solve_contact`, called case by case), its own running
  extremes, contact-loss counts and Newton count.

Every case sees exactly the floating-point operations of the one-at-a-time kernel
(:func:`hsrdyna.kernels.advance`) in the same order: the loops over cases only interleave
independent lanes, and no fastmath is used. The results are bitwise those of the
one-at-a-time kernel, which stays the reference (``tests/test_batch.py``).

The packed arguments are those of the one-at-a-time kernel with a case axis (the
parameter table :data:`hsrdyna.kernel_abi.ADVANCE_BATCH_PARAMS`, ``docs/kernel.md``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hsrdyna.kernel_abi import (
    I_FAIL_CASE,
    I_FAIL_ITER,
    I_MAXIT,
    I_N_STEPS,
    I_OUT_N,
    I_REINJECTIONS,
    I_STEP,
    I_STEP0,
    I_STRIDE,
    I_WINDOW,
    IW_CAR,
    IW_COLS,
    IW_DOF,
    IW_SLOT,
    N_WHEEL_F,
    N_WHEEL_I,
    NON_FINITE,
    NOT_CONVERGED,
    O_ETA,
    O_FORCE,
    O_RAIL,
    O_WHEEL,
    OK,
    OUT_OF_MESH,
    P_A0,
    P_CM_RATIO,
    P_DT,
    P_FAIL_RESIDUAL,
    P_FAIL_TIME,
    P_FAIL_X,
    P_HERTZ,
    P_ORIGIN,
    P_SHIFT,
    P_SPEED,
    P_TOL,
    S_ACC,
    S_DISP,
    S_VEL,
    V_DAMPING,
    V_INVERSE,
    V_MASS,
    W_FMAX,
    W_FMIN,
    W_FORCE,
    W_FPREV,
)
from hsrdyna.kernels import (
    band_predictor,
    band_predictor_masked,
    band_product,
    band_solve,
    correct,
    locate_contacts,
    observe,
    reinject,
    solve_contact,
    wheels_finite,
)

__all__ = ["advance_batch"]


@njit(cache=True, _nrt=False)
def cho_solve4(fac, b0, b1, b2, b3, x0, x1, x2, x3):
    """Four bandwidth-3 solves ``A x_k = b_k`` in one loop: each chain is
    :func:`hsrdyna.kernels.cho_solve`'s, operation for operation (x_k may alias b_k); the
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
def band_product7(Md, p_pad, y):
    """``y = M p`` for bandwidth 3 in one pass: each ``y[i]`` summed from 0.0 over the
    diagonals in ascending order, as :func:`hsrdyna.kernels.band_product` does in seven
    passes (the same result, one load and store of ``y`` instead of seven)."""
    m0 = Md[0]
    m1 = Md[1]
    m2 = Md[2]
    m3 = Md[3]
    m4 = Md[4]
    m5 = Md[5]
    m6 = Md[6]
    for i in range(y.shape[0]):
        r = 0.0
        r += m0[i] * p_pad[i]
        r += m1[i] * p_pad[i + 1]
        r += m2[i] * p_pad[i + 2]
        r += m3[i] * p_pad[i + 3]
        r += m4[i] * p_pad[i + 4]
        r += m5[i] * p_pad[i + 5]
        r += m6[i] * p_pad[i + 6]
        y[i] = r


@njit(cache=True, _nrt=False)
def predictor_load(par, Md, Cd, cmask, u, v, a, p_pad, c_pad, rhs):
    """The first half of :func:`hsrdyna.kernels.predict` for one case: the track load
    ``M p + C c`` of the Newmark predictors into ``rhs``, the same operations."""
    n = u.shape[0]
    bw = (Md.shape[0] - 1) // 2
    a0 = par[P_A0]
    a1 = par[P_A0 + 1]
    a2 = par[P_A0 + 2]
    a3 = par[P_A0 + 3]
    a4 = par[P_A0 + 4]
    a5 = par[P_A0 + 5]
    cm_ratio = par[P_CM_RATIO]
    if cm_ratio >= 0.0:  # C = (c/m) M: R = M (p + (c/m) c)
        b0 = a0 + cm_ratio * a1
        b1 = a2 + cm_ratio * a4
        b2 = a3 + cm_ratio * a5
        for i in range(n):
            p_pad[i + bw] = b0 * u[i] + b1 * v[i] + b2 * a[i]
        if bw == 3:
            band_product7(Md, p_pad, rhs)
        else:
            band_product(Md, p_pad, rhs)
    else:
        for i in range(n):
            p_pad[i + bw] = a0 * u[i] + a2 * v[i] + a3 * a[i]
            c_pad[i + bw] = a1 * u[i] + a4 * v[i] + a5 * a[i]
        if bw == 3:
            band_predictor(Md, Cd, p_pad, c_pad, rhs)
        else:
            band_predictor_masked(Md, Cd, cmask, p_pad, c_pad, rhs)


@njit(cache=True, _nrt=False)
def vehicle_predictor(par, vmat, vload, q, qd, qdd, rv, qstar):
    """The second half of :func:`hsrdyna.kernels.predict` for one case: the vehicle
    ``q* = Av⁻¹ (Fg + Mv p + Cv c)`` car by car, the same operations."""
    a0 = par[P_A0]
    a1 = par[P_A0 + 1]
    a2 = par[P_A0 + 2]
    a3 = par[P_A0 + 3]
    a4 = par[P_A0 + 4]
    a5 = par[P_A0 + 5]
    nq = vmat.shape[2]
    for car in range(vmat.shape[1]):
        o = car * nq
        for i in range(nq):
            s_ = vload[o + i]
            for jj in range(nq):
                s_ += vmat[V_MASS, car, i, jj] * (
                    a0 * q[o + jj] + a2 * qd[o + jj] + a3 * qdd[o + jj]
                )
                s_ += vmat[V_DAMPING, car, i, jj] * (
                    a1 * q[o + jj] + a4 * qd[o + jj] + a5 * qdd[o + jj]
                )
            rv[o + i] = s_
        for i in range(nq):
            s_ = 0.0
            for jj in range(nq):
                s_ += vmat[V_INVERSE, car, i, jj] * rv[o + jj]
            qstar[o + i] = s_


@njit(cache=True, _nrt=False)
def predict_all(par, Md, Cd, cmask, fac, vmat, vload, u, v, a, q, qd, qdd, p_pad, c_pad,
                rhs, ustar, rv, qstar):  # fmt: skip
    """Phase 3 for all cases (rows b of the (B, .) arrays): the track loads, the banded
    solves four cases at a time on bandwidth 3 (else one by one), the vehicles."""
    B = u.shape[0]
    for b in range(B):
        predictor_load(par, Md, Cd, cmask, u[b], v[b], a[b], p_pad, c_pad, rhs[b])
    b = 0
    if fac.shape[1] == 7:
        while b + 4 <= B:
            cho_solve4(fac, rhs[b], rhs[b + 1], rhs[b + 2], rhs[b + 3], ustar[b], ustar[b + 1],
                       ustar[b + 2], ustar[b + 3])  # fmt: skip
            b += 4
    while b < B:
        band_solve(fac, rhs[b], ustar[b])
        b += 1
    for b in range(B):
        vehicle_predictor(par, vmat, vload, q[b], qd[b], qdd[b], rv, qstar[b])


@njit(cache=True, _nrt=False)
def flexibility(N, dofs, cols, vmat, iwheel, G):
    """Phase 4a, shared by the cases: the flexibility ``G`` of track + vehicle between the
    contact points, as :func:`hsrdyna.kernels.contact_flexibility` builds it."""
    nw = iwheel.shape[1]
    if nw > 4:  # a train: the track part is symmetric, computed once per pair
        for i in range(nw):
            ci = iwheel[IW_CAR, i]
            li = iwheel[IW_DOF, i]
            for j in range(i, nw):
                o4 = 4 * iwheel[IW_SLOT, j]
                g_ = 0.0
                for c in range(4):
                    for cc in range(4):
                        g_ += N[i, c] * cols[j, o4 + cc, dofs[i, c]] * N[j, cc]
                if iwheel[IW_CAR, j] == ci:
                    g_ += vmat[V_INVERSE, ci, li, iwheel[IW_DOF, j]]
                G[i, j] = g_
                G[j, i] = g_
        return
    for i in range(nw):
        ci = iwheel[IW_CAR, i]
        li = iwheel[IW_DOF, i]
        for j in range(nw):
            g_ = 0.0
            for c in range(4):
                for cc in range(4):
                    g_ += N[i, c] * cols[j, cc, dofs[i, c]] * N[j, cc]
            if iwheel[IW_CAR, j] == ci:
                G[i, j] = g_ + vmat[V_INVERSE, ci, li, iwheel[IW_DOF, j]]
            else:
                G[i, j] = g_


@njit(cache=True, _nrt=False)
def trial_penetration(eta_s, N, dofs, ustar, qstar, nq, iwheel, dstar):
    """Phase 4a for one case: the penetrations without contact force ``dstar`` (``eta_s``:
    this step's irregularity under each wheel), as in
    :func:`hsrdyna.kernels.contact_flexibility`."""
    for i in range(iwheel.shape[1]):
        r = 0.0
        for c in range(4):
            r += N[i, c] * ustar[dofs[i, c]]
        dstar[i] = r + eta_s[i] - qstar[iwheel[IW_CAR, i] * nq + iwheel[IW_DOF, i]]


@njit(cache=True, _nrt=False)
def record_case(k, o, stride, N, dofs, eta_s, u, q, nq, wheel, iwheel, loss, out):
    """Phase 6 for one case (:func:`hsrdyna.kernels.record`): running extremes and
    contact-loss counts; every stride-th global step, row ``o`` of its output block."""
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


@njit(cache=True)
def advance_batch(
    ictl, par, offsets, rail_dof, carry, bands, fac, vmat, vload, eta, rail, veh, wheel,
    iwheel, loss, newton, cols, out, points, obs,
):  # fmt: skip
    """Advance ``B`` cases that share everything but their irregularity
    ``ictl[I_N_STEPS]`` Newmark steps from global step ``ictl[I_STEP0]``.

    The arguments are those of :func:`hsrdyna.kernels.advance` with a case axis
    (:data:`hsrdyna.kernel_abi.ADVANCE_BATCH_PARAMS`): ``eta`` (n_steps, B, nw), ``rail``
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
        OK, NOT_CONVERGED, OUT_OF_MESH or NON_FINITE (:mod:`hsrdyna.kernel_abi`).
    """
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
    corr = np.empty(n)
    bload = np.empty(n)
    flat = rail.reshape((rail.shape[0] * B, n))  # the window shift: every field of every case
    work = np.empty((rail.shape[0] * B, n))
    rv = np.empty(nv)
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
    npt = points.shape[1]
    pguess = np.zeros((B, npt), dtype=np.int64)
    N1 = np.empty((1, 4))
    ncar = vmat.shape[1]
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
    for d in range(2 * bw + 1):
        for i in range(n):
            if Cd[d, i] != 0.0:
                cmask[d] = 1
                break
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
            reinject(offsets, rail_dof, carry, par[P_ORIGIN], new_origin, flat, work)
            par[P_ORIGIN] = new_origin
            for p in range(n_nodes):
                nodes[p] = new_origin + offsets[p]
            if iwheel.shape[0] == N_WHEEL_I + 1:  # no column store: drop the cache
                for j in range(nw):
                    iwheel[IW_COLS, j] = -1
            ictl[I_REINJECTIONS] += 1
        if not locate_contacts(par, xc, t, nodes, rail_dof, fac, wheel0, iwheel, N, dofs, cols):
            return OUT_OF_MESH
        predict_all(par, Md, Cd, cmask, fac, vmat, vload, u, v, a, q, qd, qdd, p_pad, c_pad,
                    rhs, ustar, rv, qstar)  # fmt: skip
        flexibility(N, dofs, cols, vmat, iwheel, G)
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
                fb, dstar, G, par[P_HERTZ], par[P_TOL], maxit, delta, g, gt, dtrial, ftrial, dx,
                bwork, nJ, nA,
            )  # fmt: skip
            newton[b] += it
            if res != res or it > maxit:
                par[P_FAIL_TIME] = t
                par[P_FAIL_RESIDUAL] = res
                par[P_FAIL_X] = xc
                ictl[I_FAIL_ITER] = it
                ictl[I_FAIL_CASE] = b
                return NON_FINITE if res != res else NOT_CONVERGED
            ub = u[b]
            vb = v[b]
            ab = a[b]
            qb = q[b]
            correct(par, N, cols, fb, ustar[b], qstar[b], vmat, iwheel, ub, vb, ab, qb, qd[b],
                    qdd[b], W, corr, fac, dofs, bload)  # fmt: skip
            if not wheels_finite(fb, iwheel, qb, nq):
                par[P_FAIL_TIME] = t
                par[P_FAIL_RESIDUAL] = res
                par[P_FAIL_X] = xc
                ictl[I_FAIL_ITER] = it
                ictl[I_FAIL_CASE] = b
                return NON_FINITE
            if k % stride == 0:
                observe(o, par, points, nodes, rail_dof, ub, ab, vb, qdd[b], nq, ncar, pguess[b],
                        N1, obs[b])  # fmt: skip
            record_case(k, o, stride, N, dofs, eta[s, b], ub, qb, nq, wheel[:, b], iwheel,
                        loss[b], out[:, b])  # fmt: skip
        if k % stride == 0:
            ictl[I_OUT_N] = o + 1
    ictl[I_STEP] = step0 + n_steps
    return OK
