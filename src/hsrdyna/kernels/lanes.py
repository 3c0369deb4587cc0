"""The lane kernel: the cases of a batch as SIMD lanes (numba), for the common path.

:func:`advance_lanes` is what :func:`hsrdyna.kernels.batch.advance_batch` runs when a batch
is a single car on continuous Euler-Bernoulli track with mass-proportional damping
(:func:`lanes_apply`): the default study. The track states are kept lane-major for the call,
blocks of ``LANES`` cases with the case index innermost (``(n_blocks, n, LANES)``), so that
one vector register holds one DOF of ``LANES`` cases (the vehicles alike, ``(n_blocks, nv,
LANES)``). The loops that carry the work of a step -- the predictor's load and banded
product, the banded Cholesky solve, the corrector with the Newmark update, and the vehicle's
predictor and corrector -- are written out once per lane (generated below,
:func:`_generate`): every lane runs exactly the floating-point operations of the
one-at-a-time kernel (:func:`hsrdyna.kernels.step.advance`) in the same order, and LLVM's
SLP vectoriser packs the ``LANES`` isomorphic chains into vector instructions (the
ahead-of-time build of the batched module enables it: ``NUMBA_SLP_VECTORIZE=1``,
:mod:`hsrdyna.kernels.build`). No fastmath, no reassociation: each lane's result is bitwise
that of the one-at-a-time kernel, whichever other cases share its block and whatever the
batch's size (lane independence, ``tests/test_lanes.py``).

The rest of a step stays per case: the trial penetrations, the contact Newton
(:func:`hsrdyna.kernels.contact.solve_contact` on the case's own rows, its own iterations: a
converged case does not move, whatever its neighbours do), the finite check, the records.
The window shift maps the states back to the case-by-case layout, re-injects there
(:func:`hsrdyna.kernels.step.reinject_beam`) and back. Padding lanes (a batch that is not a
multiple of ``LANES``) carry zeros and no Newton.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hsrdyna.kernels.abi import (
    I_FAIL_CASE,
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
    P_CORRECTOR,
    P_DT,
    P_GAMMA,
    P_HERTZ,
    P_KGA,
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
)
from hsrdyna.kernels.contact import flexibility, locate_contacts, solve_contact
from hsrdyna.kernels.record import observe
from hsrdyna.kernels.step import note_failure, reinject_beam

__all__ = ["LANES", "advance_lanes", "lanes_apply"]

#: cases per block: one AVX-512 register of float64 (two AVX2 registers)
LANES = 8
#: lanes_steps' status when the window must shift before the step it returns
SHIFT = -1


def _generate(L: int) -> str:
    """The source of the lane loops for ``L`` lanes, each lane's statements those of
    the one-at-a-time kernel's loop (the same operations in the same order)."""
    ln = range(L)
    src = []
    # the predictor: p = b0 u + b1 v + b2 a (padded by 3 rows of zeros), y = M p (7 diagonals)
    src.append("def lanes_load(b0, b1, b2, Md, u, v, a, p, y):")
    src.append("    n = u.shape[0]")
    src.append("    for i in range(n):")
    src += [
        f"        u{k} = u[i, {k}]\n        v{k} = v[i, {k}]\n        a{k} = a[i, {k}]" for k in ln
    ]
    src += [f"        p[i + 3, {k}] = b0 * u{k} + b1 * v{k} + b2 * a{k}" for k in ln]
    src.append("    for i in range(n):")
    src += [f"        m{d} = Md[{d}, i]" for d in range(7)]
    src += [f"        r{k} = 0.0" for k in ln]
    for d in range(7):
        src += [f"        r{k} += m{d} * p[i + {d}, {k}]" for k in ln]
    src += [f"        y[i, {k}] = r{k}" for k in ln]
    # the banded solve (hsrdyna.kernels.banded.cho_solve, lane by lane); x may alias b
    src.append("def lanes_solve(fac, b, x):")
    src.append("    n = fac.shape[0]")
    for s in ("p", "q"):
        src += [f"    {s}1_{k} = 0.0\n    {s}2_{k} = 0.0\n    {s}3_{k} = 0.0" for k in ln]
    src.append("    for j in range(n):")
    src += [f"        f{c} = fac[j, {c}]" for c in range(4)]
    src += [f"        y{k} = b[j, {k}] * f0 - f3 * p3_{k} - f2 * p2_{k}" for k in ln]
    src += [f"        y{k} -= f1 * p1_{k}" for k in ln]
    src += [f"        x[j, {k}] = y{k}" for k in ln]
    src += [f"        p3_{k} = p2_{k}\n        p2_{k} = p1_{k}\n        p1_{k} = y{k}" for k in ln]
    src.append("    for i in range(n - 1, -1, -1):")
    src += [f"        f{c} = fac[i, {c}]" for c in (0, 4, 5, 6)]
    src += [f"        y{k} = x[i, {k}] * f0 - f6 * q3_{k} - f5 * q2_{k}" for k in ln]
    src += [f"        y{k} -= f4 * q1_{k}" for k in ln]
    src += [f"        x[i, {k}] = y{k}" for k in ln]
    src += [f"        q3_{k} = q2_{k}\n        q2_{k} = q1_{k}\n        q1_{k} = y{k}" for k in ln]
    # the corrector (hsrdyna.kernels.step.correct, four wheels) and the Newmark update
    src.append("def lanes_correct(W, cols, ustar, u, v, a, a0, a2, a3, dt, gamma):")
    src.append("    n = u.shape[0]")
    src += [f"    w{jc}_{k} = W[{jc}, {k}]" for jc in range(16) for k in ln]
    src.append("    for i in range(n):")
    src += [f"        c{4 * j + c} = cols[{j}, {c}, i]" for j in range(4) for c in range(4)]
    src += [f"        r{k} = 0.0" for k in ln]
    for jc in range(16):
        src += [f"        r{k} += w{jc}_{k} * c{jc}" for k in ln]
    src += [
        f"        xu{k} = u[i, {k}]\n        xv{k} = v[i, {k}]\n        xa{k} = a[i, {k}]"
        for k in ln
    ]
    src += [f"        un{k} = ustar[i, {k}] - r{k}" for k in ln]
    src += [f"        an{k} = a0 * (un{k} - xu{k}) - a2 * xv{k} - a3 * xa{k}" for k in ln]
    src += [f"        vn{k} = xv{k} + dt * ((1.0 - gamma) * xa{k} + gamma * an{k})" for k in ln]
    src += [f"        v[i, {k}] = vn{k}" for k in ln]
    src += [f"        a[i, {k}] = an{k}" for k in ln]
    src += [f"        u[i, {k}] = un{k}" for k in ln]
    # the vehicle (hsrdyna.kernels.step.vehicle_predictor and correct, one car)
    src.append("def lanes_vehicle(a0, a1, a2, a3, a4, a5, M, C, Ainv, vload, q, qd, qdd, rv, qs):")
    src.append("    nq = M.shape[0]")
    src.append("    for i in range(nq):")
    src += [f"        s{k} = vload[i]" for k in ln]
    src.append("        for jj in range(nq):")
    src.append("            m = M[i, jj]\n            c = C[i, jj]")
    src += [
        f"            x{k} = a0 * q[jj, {k}] + a2 * qd[jj, {k}] + a3 * qdd[jj, {k}]" for k in ln
    ]
    src += [
        f"            y{k} = a1 * q[jj, {k}] + a4 * qd[jj, {k}] + a5 * qdd[jj, {k}]" for k in ln
    ]
    src += [f"            s{k} += m * x{k}\n            s{k} += c * y{k}" for k in ln]
    src += [f"        rv[i, {k}] = s{k}" for k in ln]
    src.append("    for i in range(nq):")
    src += [f"        s{k} = 0.0" for k in ln]
    src.append("        for jj in range(nq):")
    src.append("            g = Ainv[i, jj]")
    src += [f"            s{k} += g * rv[jj, {k}]" for k in ln]
    src += [f"        qs[i, {k}] = s{k}" for k in ln]
    src.append("def lanes_vehicle_correct(Ainv, dof, F, qs, q, qd, qdd, a0, a2, a3, dt, gamma):")
    src.append("    for i in range(qs.shape[0]):")
    src += [f"        s{k} = qs[i, {k}]" for k in ln]
    src.append("        for j in range(dof.shape[0]):")
    src.append("            g = Ainv[i, dof[j]]")
    src += [f"            s{k} += g * F[j, {k}]" for k in ln]
    src += [
        f"        xu{k} = q[i, {k}]\n        xv{k} = qd[i, {k}]\n        xa{k} = qdd[i, {k}]"
        for k in ln
    ]
    src += [f"        an{k} = a0 * (s{k} - xu{k}) - a2 * xv{k} - a3 * xa{k}" for k in ln]
    src += [f"        vn{k} = xv{k} + dt * ((1.0 - gamma) * xa{k} + gamma * an{k})" for k in ln]
    src += [f"        qd[i, {k}] = vn{k}" for k in ln]
    src += [f"        qdd[i, {k}] = an{k}" for k in ln]
    src += [f"        q[i, {k}] = s{k}" for k in ln]
    return "\n".join(src) + "\n"


_generated: dict = {}
exec(compile(_generate(LANES), f"<hsrdyna lanes L={LANES}>", "exec"), _generated)  # noqa: S102
lanes_load = njit(_nrt=False)(_generated["lanes_load"])
lanes_solve = njit(_nrt=False)(_generated["lanes_solve"])
lanes_correct = njit(_nrt=False)(_generated["lanes_correct"])
lanes_vehicle = njit(_nrt=False)(_generated["lanes_vehicle"])
lanes_vehicle_correct = njit(_nrt=False)(_generated["lanes_vehicle_correct"])


@njit(cache=True, _nrt=False)
def lanes_apply(par, fac, iwheel, nw):
    """True when :func:`advance_lanes` covers the batch: one car (four wheels, the corrector
    from the cached columns, no column store), bandwidth 3, mass-proportional track damping,
    Euler-Bernoulli rail. Everything else runs the case-by-case batched kernel."""
    for j in range(iwheel.shape[1]):
        if iwheel[IW_CAR, j] != 0:
            return False
    return (
        nw == 4
        and fac.shape[1] == 7
        and par[P_CM_RATIO] >= 0.0
        and par[P_CORRECTOR] == 0.0
        and par[P_KGA] == 0.0
        and iwheel.shape[0] == N_WHEEL_I + 1
    )


@njit(cache=True, _nrt=False)
def to_lanes(rail, B, UL, VL, AL):
    """Case-by-case states rail (3, B, n) into the lane blocks (n_blocks, n, LANES)."""
    n = rail.shape[2]
    for b in range(B):
        blk = b // LANES
        k = b % LANES
        for i in range(n):
            UL[blk, i, k] = rail[S_DISP, b, i]
            VL[blk, i, k] = rail[S_VEL, b, i]
            AL[blk, i, k] = rail[S_ACC, b, i]


@njit(cache=True, _nrt=False)
def from_lanes(UL, VL, AL, B, rail):
    """The lane blocks back into the case-by-case states rail (3, B, n)."""
    n = rail.shape[2]
    for b in range(B):
        blk = b // LANES
        k = b % LANES
        for i in range(n):
            rail[S_DISP, b, i] = UL[blk, i, k]
            rail[S_VEL, b, i] = VL[blk, i, k]
            rail[S_ACC, b, i] = AL[blk, i, k]


@njit(cache=True, _nrt=False)
def lane_finite(f, iwheel, QL, ln):
    """:func:`hsrdyna.kernels.step.wheels_finite` for lane ``ln`` (one car): False if a contact
    force or a wheel displacement is NaN or infinite."""
    for j in range(f.shape[0]):
        if not math.isfinite(f[j]):
            return False
        if not math.isfinite(QL[iwheel[IW_DOF, j], ln]):
            return False
    return True


@njit(cache=True, _nrt=False)
def record_lane(k, o, stride, N, dofs, eta_s, UL, blk, ln, QL, wheel, b, iwheel, loss, out):
    """:func:`hsrdyna.kernels.record.record_case` for lane ``ln`` of block ``blk`` (case b)."""
    nw = iwheel.shape[1]
    for j in range(nw):
        fj = wheel[W_FORCE, b, j]
        if fj > wheel[W_FMAX, b, j]:
            wheel[W_FMAX, b, j] = fj
        if fj < wheel[W_FMIN, b, j]:
            wheel[W_FMIN, b, j] = fj
        if fj <= 0.0:
            loss[b, j] += 1
    if k % stride == 0:
        for j in range(nw):
            r = 0.0
            for c in range(4):
                r += N[j, c] * UL[blk, dofs[j, c], ln]
            out[O_FORCE, b, o, j] = wheel[W_FORCE, b, j]
            out[O_WHEEL, b, o, j] = QL[iwheel[IW_DOF, j], ln]
            out[O_RAIL, b, o, j] = r
            out[O_ETA, b, o, j] = eta_s[j]


@njit(cache=True)
def advance_lanes(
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
    """:func:`hsrdyna.kernels.batch.advance_batch` for the batches of :func:`lanes_apply`,
    with the track states in lane blocks (the same arguments, results and status; bitwise
    each case's one-at-a-time result)."""
    B = rail.shape[1]
    n = rail.shape[2]
    nw = wheel.shape[2]
    nv = veh.shape[2]
    a0 = par[P_A0]
    a2 = par[P_A0 + 2]
    a3 = par[P_A0 + 3]
    cm_ratio = par[P_CM_RATIO]
    l0 = a0 + cm_ratio * par[P_A0 + 1]  # predictor_load's b0, b1, b2, the same operations
    l1 = a2 + cm_ratio * par[P_A0 + 4]
    l2 = a3 + cm_ratio * par[P_A0 + 5]
    n_nodes = offsets.shape[0]
    nodes = np.empty(n_nodes)
    for p in range(n_nodes):
        nodes[p] = par[P_ORIGIN] + offsets[p]
    nb = (B + LANES - 1) // LANES
    UL = np.zeros((nb, n, LANES))
    VL = np.zeros((nb, n, LANES))
    AL = np.zeros((nb, n, LANES))
    SL = np.zeros((nb, n, LANES))  # u* (the right-hand side, solved in place)
    PL = np.zeros((nb, n + 6, LANES))  # the predictor p, 3 rows of zeros at each end
    WL = np.zeros((nb, 16, LANES))  # f_j N_jc of every lane
    FL = np.zeros((nb, nw, LANES))  # the contact forces of every lane
    VX = np.zeros((5, nb, nv, LANES))  # the vehicles: q, q', q'', q* and the predictor load
    to_lanes(rail, B, UL, VL, AL)
    to_lanes(veh, B, VX[0], VX[1], VX[2])
    flat = rail.reshape((rail.shape[0] * B, n))
    work = np.empty((rail.shape[0] * B, n))
    N = np.empty((nw, 4))
    dofs = np.empty((nw, 4), dtype=np.int64)
    G = np.empty((nw, nw))
    dstar = np.empty(nw)
    delta = np.empty(nw)
    nwork = np.empty((6, nw))
    nJ = np.empty((nw, nw))
    nA = np.empty((nw, nw))
    npt = points.shape[1]
    pguess = np.zeros((B, npt), dtype=np.int64)
    N1 = np.empty((1, 4))
    wheel0 = np.empty((N_WHEEL_F, nw))  # the shared wheel offsets, for the element search
    for r in range(N_WHEEL_F):
        for j in range(nw):
            wheel0[r, j] = wheel[r, 0, j]
    its = np.zeros(B, dtype=np.int64)  # this step's Newton iterations and residual per case
    ress = np.zeros(B)
    ictl[I_FAIL_CASE] = -1
    s = 0
    shifted = False
    while True:
        status, s = lanes_steps(
            s,
            shifted,
            ictl,
            par,
            nodes,
            rail_dof,
            fac,
            bands[0],
            vmat,
            vload,
            eta,
            veh,
            wheel,
            iwheel,
            loss,
            newton,
            cols,
            out,
            points,
            obs,
            UL,
            VL,
            AL,
            SL,
            PL,
            WL,
            VX,
            FL,
            N,
            dofs,
            G,
            dstar,
            delta,
            nwork,
            nJ,
            nA,
            pguess,
            N1,
            wheel0,
            its,
            ress,
            l0,
            l1,
            l2,
        )
        if status != SHIFT:
            break
        new_origin = par[P_ORIGIN] + par[P_SHIFT]  # the window shift, in the case layout
        from_lanes(UL, VL, AL, B, rail)
        reinject_beam(offsets, rail_dof, carry, par[P_ORIGIN], new_origin, flat, work, 0.0, 0.0)
        to_lanes(rail, B, UL, VL, AL)
        par[P_ORIGIN] = new_origin
        for p in range(n_nodes):
            nodes[p] = new_origin + offsets[p]
        for j in range(nw):
            iwheel[IW_COLS, j] = -1
        ictl[I_REINJECTIONS] += 1
        shifted = True
    from_lanes(UL, VL, AL, B, rail)
    from_lanes(VX[0], VX[1], VX[2], B, veh)
    if status == OK:
        ictl[I_STEP] = ictl[I_STEP0] + ictl[I_N_STEPS]
    return status


@njit(cache=True, _nrt=False)
def lanes_steps(
    s0,
    shifted,
    ictl,
    par,
    nodes,
    rail_dof,
    fac,
    Md,
    vmat,
    vload,
    eta,
    veh,
    wheel,
    iwheel,
    loss,
    newton,
    cols,
    out,
    points,
    obs,
    UL,
    VL,
    AL,
    SL,
    PL,
    WL,
    VX,
    FL,
    N,
    dofs,
    G,
    dstar,
    delta,
    nwork,
    nJ,
    nA,
    pguess,
    N1,
    wheel0,
    its,
    ress,
    l0,
    l1,
    l2,
):
    """The steps of :func:`advance_lanes` from step ``s0`` of the call (no reference counting
    in the step loop: the scratch arrays come from the caller). Returns ``(status, s)``:
    ``SHIFT`` when step s needs the window shift first (``shifted``: step s0 has had it)."""
    B = veh.shape[1]
    nw = wheel.shape[2]
    nq = vmat.shape[2]
    n_steps = ictl[I_N_STEPS]
    step0 = ictl[I_STEP0]
    maxit = ictl[I_MAXIT]
    stride = ictl[I_STRIDE]
    window = ictl[I_WINDOW] != 0
    dt = par[P_DT]
    speed = par[P_SPEED]
    shift = par[P_SHIFT]
    a0 = par[P_A0]
    pa1 = par[P_A0 + 1]
    a2 = par[P_A0 + 2]
    a3 = par[P_A0 + 3]
    pa4 = par[P_A0 + 4]
    pa5 = par[P_A0 + 5]
    pa0 = a0
    gamma = par[P_GAMMA]
    nb = UL.shape[0]
    ncar = vmat.shape[1]
    f = wheel[W_FORCE]
    g = nwork[0]
    gt = nwork[1]
    dtrial = nwork[2]
    ftrial = nwork[3]
    dx = nwork[4]
    bwork = nwork[5]
    status = OK
    for s in range(s0, n_steps):
        k = step0 + s + 1
        t = k * dt
        xc = speed * t
        ictl[I_STEP] = k
        if window and not (shifted and s == s0) and xc > par[P_ORIGIN] + shift + 1e-12:
            return SHIFT, s
        if not locate_contacts(par, xc, t, nodes, rail_dof, fac, wheel0, iwheel, N, dofs, cols):
            return OUT_OF_MESH, s
        for blk in range(nb):
            lanes_load(l0, l1, l2, Md, UL[blk], VL[blk], AL[blk], PL[blk], SL[blk])
            lanes_solve(fac, SL[blk], SL[blk])
        for blk in range(nb):
            lanes_vehicle(
                pa0,
                pa1,
                a2,
                a3,
                pa4,
                pa5,
                vmat[V_MASS, 0],
                vmat[V_DAMPING, 0],
                vmat[V_INVERSE, 0],
                vload,
                VX[0, blk],
                VX[1, blk],
                VX[2, blk],
                VX[4, blk],
                VX[3, blk],
            )
        flexibility(N, dofs, cols, vmat, iwheel, G)
        for b in range(B):
            blk = b // LANES
            ln = b % LANES
            fb = f[b]
            es = eta[s, b]
            for i in range(nw):  # hsrdyna.kernels.contact.trial_penetration
                r = 0.0
                for c in range(4):
                    r += N[i, c] * SL[blk, dofs[i, c], ln]
                dstar[i] = r + es[i] - VX[3, blk, iwheel[IW_DOF, i], ln]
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
            its[b] = it
            ress[b] = res
            if res != res or it > maxit:
                note_failure(par, ictl, t, res, xc, it)
                ictl[I_FAIL_CASE] = b
                status = NON_FINITE if res != res else NOT_CONVERGED
                break
            for j in range(nw):
                FL[blk, j, ln] = fb[j]
                for c in range(4):
                    WL[blk, 4 * j + c, ln] = fb[j] * N[j, c]
        if status != OK:
            break
        for blk in range(nb):
            lanes_correct(WL[blk], cols, SL[blk], UL[blk], VL[blk], AL[blk], a0, a2, a3, dt, gamma)
            lanes_vehicle_correct(
                vmat[V_INVERSE, 0],
                iwheel[IW_DOF],
                FL[blk],
                VX[3, blk],
                VX[0, blk],
                VX[1, blk],
                VX[2, blk],
                a0,
                a2,
                a3,
                dt,
                gamma,
            )
        o = ictl[I_OUT_N]
        for b in range(B):
            blk = b // LANES
            ln = b % LANES
            if not lane_finite(f[b], iwheel, VX[0, blk], ln):
                note_failure(par, ictl, t, ress[b], xc, its[b])
                ictl[I_FAIL_CASE] = b
                status = NON_FINITE
                break
            if k % stride == 0:
                ub = UL[blk, :, ln]
                observe(
                    o,
                    par,
                    points,
                    nodes,
                    rail_dof,
                    ub,
                    AL[blk, :, ln],
                    VL[blk, :, ln],
                    VX[2, blk, :, ln],
                    nq,
                    ncar,
                    pguess[b],
                    N1,
                    obs[b],
                )
            record_lane(
                k,
                o,
                stride,
                N,
                dofs,
                eta[s, b],
                UL,
                blk,
                ln,
                VX[0, blk],
                wheel,
                b,
                iwheel,
                loss,
                out,
            )
        if status != OK:
            break
        if k % stride == 0:
            ictl[I_OUT_N] = o + 1
    return status, n_steps
