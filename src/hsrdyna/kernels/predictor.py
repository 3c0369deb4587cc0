"""Phase 3 of the kernel's step (numba): the predictor, the states at t + dt without contact,
track ``u* = A⁻¹ (M p + C c)`` (:func:`predictor_load`, then the banded solve) and vehicle
``q* = Av⁻¹ (Fg + Mv p + Cv c)`` car by car (:func:`vehicle_predictor`, from the vehicle
matrices transposed), with the Newmark predictors p, c.

One of the kernel sources (:mod:`hsrdyna.kernels.step` runs the step, ``docs/kernel.md``);
it imports only numba, :mod:`hsrdyna.kernels.abi` and :mod:`hsrdyna.kernels.banded`.
"""

from __future__ import annotations

from numba import njit

from hsrdyna.kernels.abi import P_A0, P_CM_RATIO, P_KGA, V_DAMPING, V_INVERSE, V_MASS
from hsrdyna.kernels.banded import (
    band_predictor,
    band_predictor7_sym,
    band_predictor11_sym,
    band_predictor_masked,
    band_product,
    band_product7,
    band_solve,
    is_band5_pad_mask,
)

__all__ = ["predict", "predictor_load", "transpose_vehicle", "vehicle_predictor"]


@njit(cache=True, _nrt=False)
def transpose_vehicle(vmat, vt):
    """``vt[k, car] = vmat[k, car]ᵀ``: the vehicle matrices with a column contiguous (the
    column-by-column products of :func:`vehicle_predictor` and :func:`correct`)."""
    for k in range(vmat.shape[0]):
        for car in range(vmat.shape[1]):
            for i in range(vmat.shape[2]):
                for jj in range(vmat.shape[3]):
                    vt[k, car, jj, i] = vmat[k, car, i, jj]


@njit(cache=True, _nrt=False, inline="always")
def _vehicle_predictor10(vt, vload, rv, qstar, car, nv):
    """:func:`vehicle_predictor` of car ``car`` with 10 DOFs (the predictors p, c in
    ``rv[nv:]``): the same sums, each in a register."""
    o = car * 10
    r0 = vload[o]
    r1 = vload[o + 1]
    r2 = vload[o + 2]
    r3 = vload[o + 3]
    r4 = vload[o + 4]
    r5 = vload[o + 5]
    r6 = vload[o + 6]
    r7 = vload[o + 7]
    r8 = vload[o + 8]
    r9 = vload[o + 9]
    for jj in range(10):
        pj = rv[nv + jj]
        cj = rv[nv + 10 + jj]
        m = vt[V_MASS, car, jj]
        d = vt[V_DAMPING, car, jj]
        r0 = r0 + m[0] * pj + d[0] * cj
        r1 = r1 + m[1] * pj + d[1] * cj
        r2 = r2 + m[2] * pj + d[2] * cj
        r3 = r3 + m[3] * pj + d[3] * cj
        r4 = r4 + m[4] * pj + d[4] * cj
        r5 = r5 + m[5] * pj + d[5] * cj
        r6 = r6 + m[6] * pj + d[6] * cj
        r7 = r7 + m[7] * pj + d[7] * cj
        r8 = r8 + m[8] * pj + d[8] * cj
        r9 = r9 + m[9] * pj + d[9] * cj
    rv[o] = r0
    rv[o + 1] = r1
    rv[o + 2] = r2
    rv[o + 3] = r3
    rv[o + 4] = r4
    rv[o + 5] = r5
    rv[o + 6] = r6
    rv[o + 7] = r7
    rv[o + 8] = r8
    rv[o + 9] = r9
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    s4 = 0.0
    s5 = 0.0
    s6 = 0.0
    s7 = 0.0
    s8 = 0.0
    s9 = 0.0
    for jj in range(10):
        rj = rv[o + jj]
        w = vt[V_INVERSE, car, jj]
        s0 = s0 + w[0] * rj
        s1 = s1 + w[1] * rj
        s2 = s2 + w[2] * rj
        s3 = s3 + w[3] * rj
        s4 = s4 + w[4] * rj
        s5 = s5 + w[5] * rj
        s6 = s6 + w[6] * rj
        s7 = s7 + w[7] * rj
        s8 = s8 + w[8] * rj
        s9 = s9 + w[9] * rj
    qstar[o] = s0
    qstar[o + 1] = s1
    qstar[o + 2] = s2
    qstar[o + 3] = s3
    qstar[o + 4] = s4
    qstar[o + 5] = s5
    qstar[o + 6] = s6
    qstar[o + 7] = s7
    qstar[o + 8] = s8
    qstar[o + 9] = s9


@njit(cache=True, _nrt=False)
def vehicle_predictor(par, vt, vload, q, qd, qdd, rv, qstar):
    """Phase 3c (:func:`predict`): the vehicle ``q* = Av⁻¹ (Fg + Mv p + Cv c)`` car by
    car (``rv``: nv + 2 nq entries, the last 2 nq scratch for a car's p and c).

    ``vt``: the vehicle matrices transposed (:func:`transpose_vehicle`), so that the
    products run column by column, row i innermost and contiguous: every entry is summed in
    the order of a row's dot product, term by term, but the rows' sums are independent
    chains (a dot product per row waits on each addition in turn) and vectorise."""
    a0 = par[P_A0]
    a1 = par[P_A0 + 1]
    a2 = par[P_A0 + 2]
    a3 = par[P_A0 + 3]
    a4 = par[P_A0 + 4]
    a5 = par[P_A0 + 5]
    nq = vt.shape[2]
    nv = q.shape[0]
    for car in range(vt.shape[1]):
        o = car * nq
        for jj in range(nq):  # the predictors p, c of the car's DOFs, once (rv[nv:]: scratch)
            rv[nv + jj] = a0 * q[o + jj] + a2 * qd[o + jj] + a3 * qdd[o + jj]
            rv[nv + nq + jj] = a1 * q[o + jj] + a4 * qd[o + jj] + a5 * qdd[o + jj]
        if nq == 10:  # the 10-DOF car: the sums in registers
            _vehicle_predictor10(vt, vload, rv, qstar, car, nv)
            continue
        r = rv[o : o + nq]
        for i in range(nq):
            r[i] = vload[o + i]
        for jj in range(nq):
            pj = rv[nv + jj]
            cj = rv[nv + nq + jj]
            mj = vt[V_MASS, car, jj]
            dj = vt[V_DAMPING, car, jj]
            for i in range(nq):
                r[i] = r[i] + mj[i] * pj + dj[i] * cj
        qs = qstar[o : o + nq]
        for i in range(nq):
            qs[i] = 0.0
        for jj in range(nq):
            rj = r[jj]
            ij = vt[V_INVERSE, car, jj]
            for i in range(nq):
                qs[i] = qs[i] + ij[i] * rj


@njit(cache=True, _nrt=False)
def predictor_load(par, Md, Cd, cmask, u, v, a, p_pad, c_pad, rhs, fresh=False):
    """Phase 3a (:func:`predict`): the track load ``M p + C c`` of the Newmark predictors
    into ``rhs`` (with C = (c/m) M: ``M (p + (c/m) c)``); ``fresh``: p and c are already in
    ``p_pad``, ``c_pad`` (written by :func:`correct` with the states, the same values)."""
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
        pv = p_pad[bw : bw + n]  # views: i + bw would be bounds-wrapped, a scatter store
        for i in range(n):
            pv[i] = b0 * u[i] + b1 * v[i] + b2 * a[i]
        if bw == 3:
            band_product7(Md, p_pad, rhs)
        else:
            band_product(Md, p_pad, rhs)
    else:
        pv = p_pad[bw : bw + n]
        cv = c_pad[bw : bw + n]
        if not fresh:
            for i in range(n):
                pv[i] = a0 * u[i] + a2 * v[i] + a3 * a[i]
                cv[i] = a1 * u[i] + a4 * v[i] + a5 * a[i]
        if bw == 3 and par[P_KGA] != 0.0:  # Timoshenko rail: one pass, upper diagonals
            band_predictor7_sym(Md, Cd, p_pad, c_pad, rhs)
        elif bw == 3:
            band_predictor(Md, Cd, p_pad, c_pad, rhs)
        elif is_band5_pad_mask(Md, cmask):  # discrete track: one pass, upper diagonals
            band_predictor11_sym(Md, Cd, p_pad, c_pad, rhs)
        else:
            band_predictor_masked(Md, Cd, cmask, p_pad, c_pad, rhs)


@njit(cache=True, _nrt=False)
def predict(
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
    fresh=False,
):
    """Phase 3: the states at t + dt without contact, track ``u* = A⁻¹ (M p + C c)`` and
    vehicle ``q* = Av⁻¹ (Fg + Mv p + Cv c)`` car by car (``vt``: the vehicle matrices
    transposed, :func:`transpose_vehicle`), with the Newmark predictors p, c
    (``fresh``: the track's already in ``p_pad``, ``c_pad``, :func:`predictor_load`)."""
    predictor_load(par, Md, Cd, cmask, u, v, a, p_pad, c_pad, rhs, fresh)
    band_solve(fac, rhs, ustar)
    vehicle_predictor(par, vt, vload, q, qd, qdd, rv, qstar)
