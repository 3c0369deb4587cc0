"""Compiled (numba) kernels of the fast time integrator: the time step and its driver.

The kernel sources are this module, :mod:`hsrdyna.kernels.banded` (banded solves and
products), :mod:`hsrdyna.kernels.contact` (element search, flexibility, contact Newton) and
:mod:`hsrdyna.kernels.batch` (the batched driver). :mod:`hsrdyna.kernels.loader` runs them
either compiled ahead of time from these very sources (``numba.pycc``, the default: no JIT
runtime in memory) or just in time by numba (the fallback). Apart from numba and numpy they
import only each other and :mod:`hsrdyna.kernels.abi` (the packed-array layout and the status
codes, pure constants), so that the ahead-of-time build can load them on their own.

Readable reference versions of the same equations live in :mod:`hsrdyna.solver.newmark`
(``integrate_reference``: monolithic Newton-Raphson with scipy) and :mod:`hsrdyna.solver.reference`
(numpy re-injection); the tests run both and compare.

Why numba: a converged case takes 10^4-10^5 time steps on ~200 rail DOFs. Each step is a few
thousand floating-point operations, far less than the ~5-10 µs interpreter overhead of every
numpy/scipy call, so a pure-Python loop is dominated by call overhead (≈ 30x slower).

One step of :func:`advance` runs six phases, each a function of its own: :func:`shift_window`
(window shift and re-injection), :func:`locate_contacts` (contact elements, Hermite weights,
cached inverse columns), :func:`predict` (track and vehicle without contact),
:func:`contact_flexibility` and :func:`solve_contact` (flexibility at the contact points and
the Newton iteration on the contact forces), :func:`correct` (states at t + dt) and
:func:`record` (extremes and sampled histories). The layout of the packed arguments is that of
:mod:`hsrdyna.kernels.abi`; ``docs/kernel.md`` describes it.

Functions that allocate nothing are compiled with ``_nrt=False`` (no numba reference counting):
otherwise every array argument is reference-counted at every call, which cost about 15 % of a
step once the body was split into phases. Only :func:`advance` (its scratch arrays),
:func:`reinject` and :func:`shift_window` allocate.

Storage conventions: symmetric banded matrices of half-bandwidth ``bw`` by diagonals
(``hsrdyna.solver.packing.band_diagonals``), Cholesky factors from
``scipy.linalg.cholesky_banded`` (upper, ``A = Uᵀ U``) packed by
``hsrdyna.solver.packing.scaled_factor``. Floating-point operations run in a fixed order
(no fastmath), so a result is bitwise reproducible and equal between the ahead-of-time
and the JIT build.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hsrdyna.kernels.abi import (
    CARRY_RAIL,
    CHAIN_COLS,
    I_FAIL_ITER,
    I_MAXIT,
    I_N_STEPS,
    I_NEWTON,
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
    N_WHEEL_I,
    NON_FINITE,
    NOT_CONVERGED,
    O_RAIL,
    OK,
    OUT_OF_MESH,
    P_A0,
    P_CM_RATIO,
    P_CORRECTOR,
    P_DT,
    P_EI,
    P_FAIL_RESIDUAL,
    P_FAIL_TIME,
    P_FAIL_X,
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
    V_INVERSE,
    W_FORCE,
)
from hsrdyna.kernels.banded import (
    band_solve,
    correct_solve5,
    nonzero_diagonals,
)
from hsrdyna.kernels.columns import column_supports
from hsrdyna.kernels.contact import (
    add_in_element_compliance,
    contact_flexibility,
    element_dofs,
    flexibility_cached,
    hermite_weights,
    hermite_weights_dx,
    iie_rotation_weights,
    iie_weights,
    locate_contacts,
    solve_contact,
    trial_penetration,
)
from hsrdyna.kernels.predictor import predict, transpose_vehicle
from hsrdyna.kernels.record import observe, record

__all__ = ["advance", "reinject", "reinject_beam"]


@njit(cache=True)
def reinject(offsets, rail_dof, carry, old_origin, new_origin, fields, work):
    """Map track fields from the mesh at ``old_origin`` to the same pattern at ``new_origin``
    (Euler-Bernoulli rail: :func:`reinject_beam` with Hermite's shape functions)."""
    reinject_beam(offsets, rail_dof, carry, old_origin, new_origin, fields, work, 0.0, 0.0)


@njit(cache=True)
def reinject_beam(offsets, rail_dof, carry, old_origin, new_origin, fields, work, ei, kga):
    """Map track fields from the mesh at ``old_origin`` to the same pattern at ``new_origin``.

    ``kga`` = 0: Euler-Bernoulli rail (Hermite value and x-derivative); else a Timoshenko rail
    of bending stiffness ``ei`` [N m^2] and shear stiffness ``kga`` [N]: the deflection and the
    cross-section rotation of the old element's IIE shape functions (its own Phi).

    ``fields`` (k, n) holds k fields (displacement, velocity, acceleration) of every track DOF.
    Rail DOFs (``carry[i] == CARRY_RAIL``; node p's deflection at ``rail_dof[p]``, its slope
    next to it) take the Hermite interpolant of the old element that contains the node (value
    and x-derivative); a node that coincides with an old node copies it; nodes beyond the old
    mesh (entering at the front) start at rest. Every other DOF i takes old DOF ``carry[i]``
    (it travels with its support), or starts at rest where ``carry[i]`` is -1.
    """
    n_nodes = offsets.shape[0]
    k = fields.shape[0]
    N = np.empty((1, 4))
    dN = np.empty(4)
    ix = np.empty((1, 4), dtype=np.int64)
    e = 0
    old0 = old_origin + offsets[0]
    old_end = old_origin + offsets[n_nodes - 1]
    for p in range(n_nodes):
        x = new_origin + offsets[p]
        dp = rail_dof[p]
        if x > old_end + 1e-9:
            for f in range(k):
                work[f, dp] = 0.0
                work[f, dp + 1] = 0.0
            continue
        if x < old0 - 1e-9:
            for f in range(k):
                work[f, dp] = 0.0
                work[f, dp + 1] = 0.0
            continue
        while e < n_nodes - 2 and old_origin + offsets[e + 1] < x - 1e-9:
            e += 1
        xl = old_origin + offsets[e]
        xr = old_origin + offsets[e + 1]
        L = xr - xl
        xi = (x - xl) / L
        element_dofs(rail_dof, e, ix, 0)
        if abs(xi) < 1e-9:
            for f in range(k):
                work[f, dp] = fields[f, ix[0, 0]]
                work[f, dp + 1] = fields[f, ix[0, 1]]
            continue
        if abs(xi - 1.0) < 1e-9:
            for f in range(k):
                work[f, dp] = fields[f, ix[0, 2]]
                work[f, dp + 1] = fields[f, ix[0, 3]]
            continue
        if kga == 0.0:
            hermite_weights(xi, L, N, 0)
            hermite_weights_dx(xi, L, dN)
        else:
            phi = 12.0 * ei / (kga * L * L)
            iie_weights(xi, L, phi, N, 0)
            iie_rotation_weights(xi, L, phi, dN)
        for f in range(k):
            w = 0.0
            t = 0.0
            for a in range(4):
                w += N[0, a] * fields[f, ix[0, a]]
                t += dN[a] * fields[f, ix[0, a]]
            work[f, dp] = w
            work[f, dp + 1] = t
    n = fields.shape[1]
    for i in range(n):
        c = carry[i]
        if c == CARRY_RAIL:
            continue
        for f in range(k):
            work[f, i] = fields[f, c] if c >= 0 else 0.0
    for f in range(k):
        for i in range(n):
            fields[f, i] = work[f, i]


@njit(cache=True)
def shift_window(ictl, par, offsets, rail_dof, carry, rail, work, nodes, iwheel):
    """Phase 1: move the mesh pattern by one shift and re-inject the track state onto it."""
    new_origin = par[P_ORIGIN] + par[P_SHIFT]
    reinject_beam(
        offsets, rail_dof, carry, par[P_ORIGIN], new_origin, rail, work, par[P_EI], par[P_KGA]
    )
    par[P_ORIGIN] = new_origin
    for p in range(offsets.shape[0]):
        nodes[p] = new_origin + offsets[p]
    if iwheel.shape[0] == N_WHEEL_I + 1:  # no column store: drop the cache (single car)
        for j in range(iwheel.shape[1]):
            iwheel[IW_COLS, j] = -1
    # with a store (trains) the columns stay valid: the shifted pattern has the same matrix
    ictl[I_REINJECTIONS] += 1


@njit(cache=True, _nrt=False)
def correct(
    par,
    N,
    cols,
    f,
    ustar,
    qstar,
    vt,
    iwheel,
    u,
    v,
    a,
    q,
    qd,
    qdd,
    W,
    corr,
    fac,
    dofs,
    b,
    supp,
    p_pad,
    c_pad,
):
    """Phase 5: the states at t + dt with the contact forces ``f``, then the Newmark
    velocities and accelerations.

    The rail correction ``A⁻¹ Σ_j f_j b_j`` comes from the cached columns (``P_CORRECTOR``
    0: 16 n multiply-adds per wheel, the single car's order) or from one banded solve of the
    assembled contact load (``P_CORRECTOR`` 1: O(n) whatever the number of wheels, the
    train's form; the same value to round-off; on discrete track the solve and the rail's
    update fused, :func:`hsrdyna.kernels.banded.correct_solve5`, the same result).

    A train on discrete track (the cached columns over their supports ``supp``) also writes
    the next step's track predictors p, c into ``p_pad``, ``c_pad`` from the new states, as
    :func:`predictor_load` would (the same operations), and returns True; otherwise (and
    when ``p_pad`` is empty) it returns False. On that path ``corr`` must be all zeros on entry
    (the caller allocates it so) and is left so. ``qstar`` is overwritten (the vehicle's new
    displacements). ``vt``: the vehicle matrices transposed (:func:`transpose_vehicle`)."""
    n = u.shape[0]
    nw = iwheel.shape[1]
    dt = par[P_DT]
    gamma = par[P_GAMMA]
    a0 = par[P_A0]
    a2 = par[P_A0 + 2]
    a3 = par[P_A0 + 3]
    fused = False
    for j in range(nw):
        for c in range(4):
            W[j, c] = f[j] * N[j, c]
    if par[P_CORRECTOR] != 0.0 and fac.shape[1] == CHAIN_COLS:  # a train on discrete track: the
        for j in range(nw):  # cached columns over their support (supp), wheel by wheel, into
            # corr, all zeros here (the caller starts it so; the update below zeroes it again)
            sl = iwheel[IW_SLOT, j]
            lo = supp[0, iwheel[IW_COLS, j]]
            hi = supp[1, iwheel[IW_COLS, j]]
            w0 = W[j, 0]
            w1 = W[j, 1]
            w2 = W[j, 2]
            w3 = W[j, 3]
            c0 = cols[j, 4 * sl, lo:hi]  # views: a loop from 0 vectorises
            c1 = cols[j, 4 * sl + 1, lo:hi]
            c2 = cols[j, 4 * sl + 2, lo:hi]
            c3 = cols[j, 4 * sl + 3, lo:hi]
            cs = corr[lo:hi]
            for i in range(hi - lo):
                cs[i] += (w0 * c0[i] + w1 * c1[i]) + (w2 * c2[i] + w3 * c3[i])
        bw = (p_pad.shape[0] - n) // 2
        if p_pad.shape[0] > 0 and par[P_CM_RATIO] < 0.0 and bw >= 0:  # fused predictors
            fused = True
            a1 = par[P_A0 + 1]
            a4 = par[P_A0 + 4]
            a5 = par[P_A0 + 5]
            pv = p_pad[bw : bw + n]
            cv = c_pad[bw : bw + n]
            for i in range(n):
                unew = ustar[i] - corr[i]
                corr[i] = 0.0
                anew = a0 * (unew - u[i]) - a2 * v[i] - a3 * a[i]
                vnew = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * anew)
                v[i] = vnew
                a[i] = anew
                u[i] = unew
                pv[i] = a0 * unew + a2 * vnew + a3 * anew
                cv[i] = a1 * unew + a4 * vnew + a5 * anew
        else:
            for i in range(n):
                unew = ustar[i] - corr[i]
                corr[i] = 0.0
                anew = a0 * (unew - u[i]) - a2 * v[i] - a3 * a[i]
                v[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * anew)
                a[i] = anew
                u[i] = unew
    elif par[P_CORRECTOR] != 0.0 and fac.shape[1] == 11:  # discrete track: solve and update
        j0 = n  # fused (banded.correct_solve5), the forward sweep from the first loaded row
        for j in range(nw):
            for c in range(4):
                j0 = min(j0, dofs[j, c])
        for i in range(j0, n):
            b[i] = 0.0
        for j in range(nw):
            for c in range(4):
                b[dofs[j, c]] += W[j, c]
        correct_solve5(par, fac, b, j0, ustar, u, v, a, corr)
    elif par[P_CORRECTOR] != 0.0:  # one banded solve of the assembled contact load
        for i in range(n):
            b[i] = 0.0
        for j in range(nw):
            for c in range(4):
                b[dofs[j, c]] += W[j, c]
        band_solve(fac, b, corr)
        for i in range(n):
            unew = ustar[i] - corr[i]
            anew = a0 * (unew - u[i]) - a2 * v[i] - a3 * a[i]
            v[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * anew)
            a[i] = anew
            u[i] = unew
    elif nw == 4:  # one car: the wheel loops have constant bounds, fully unrolled
        for i in range(n):
            cr = 0.0
            for j in range(4):
                for c in range(4):
                    cr += W[j, c] * cols[j, c, i]
            unew = ustar[i] - cr
            anew = a0 * (unew - u[i]) - a2 * v[i] - a3 * a[i]
            v[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * anew)
            a[i] = anew
            u[i] = unew
    else:
        # corr = Σ_j Σ_c W[j, c] cols[j, c], each corr[i] summed from 0 in the order j, c (the
        # same order as above), four wheels per pass, i innermost so that it vectorises
        for i in range(n):
            corr[i] = 0.0
        n4 = nw - nw % 4
        for j0 in range(0, n4, 4):
            o0 = 4 * iwheel[IW_SLOT, j0]
            o1 = 4 * iwheel[IW_SLOT, j0 + 1]
            o2 = 4 * iwheel[IW_SLOT, j0 + 2]
            o3 = 4 * iwheel[IW_SLOT, j0 + 3]
            for i in range(n):
                r = corr[i]
                for c in range(4):
                    r += W[j0, c] * cols[j0, o0 + c, i]
                for c in range(4):
                    r += W[j0 + 1, c] * cols[j0 + 1, o1 + c, i]
                for c in range(4):
                    r += W[j0 + 2, c] * cols[j0 + 2, o2 + c, i]
                for c in range(4):
                    r += W[j0 + 3, c] * cols[j0 + 3, o3 + c, i]
                corr[i] = r
        for j in range(n4, nw):
            o4 = 4 * iwheel[IW_SLOT, j]
            for i in range(n):
                r = corr[i]
                for c in range(4):
                    r += W[j, c] * cols[j, o4 + c, i]
                corr[i] = r
        for i in range(n):
            unew = ustar[i] - corr[i]
            anew = a0 * (unew - u[i]) - a2 * v[i] - a3 * a[i]
            v[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * anew)
            a[i] = anew
            u[i] = unew
    nq = vt.shape[2]
    for j in range(nw):  # q* + Av⁻¹ f: each entry in the order of the wheels, into qstar
        car = iwheel[IW_CAR, j]
        d = iwheel[IW_DOF, j]
        fj = f[j]
        qs = qstar[car * nq : car * nq + nq]
        col = vt[V_INVERSE, car, d]  # column d of Av⁻¹ (vt: transposed)
        for i in range(nq):
            qs[i] = qs[i] + col[i] * fj
    for car in range(vt.shape[1]):
        o = car * nq
        for i in range(nq):
            qnew = qstar[o + i]
            anew = a0 * (qnew - q[o + i]) - a2 * qd[o + i] - a3 * qdd[o + i]
            qd[o + i] = qd[o + i] + dt * ((1.0 - gamma) * qdd[o + i] + gamma * anew)
            qdd[o + i] = anew
            q[o + i] = qnew
    return fused


@njit(cache=True, _nrt=False)
def wheels_finite(f, iwheel, q, nq):
    """False if a contact force or a wheel displacement is NaN or infinite."""
    for j in range(f.shape[0]):
        if not math.isfinite(f[j]):
            return False
        if not math.isfinite(q[iwheel[IW_CAR, j] * nq + iwheel[IW_DOF, j]]):
            return False
    return True


@njit(cache=True, _nrt=False)
def note_failure(par, ictl, t, res, x, it):
    """Say where a step failed: time, contact residual, car-centre position, Newton
    iterations (``par[P_FAIL_*]``, ``ictl[I_FAIL_ITER]``)."""
    par[P_FAIL_TIME] = t
    par[P_FAIL_RESIDUAL] = res
    par[P_FAIL_X] = x
    ictl[I_FAIL_ITER] = it


@njit(cache=True)
def advance(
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
    cols,
    out,
    points,
    obs,
):
    """Advance the coupled system ``ictl[I_N_STEPS]`` Newmark steps from global step
    ``ictl[I_STEP0]``.

    The arguments are the packed arrays of :data:`hsrdyna.kernels.abi.ADVANCE_PARAMS` (layout,
    shapes and slots there and in ``docs/kernel.md``); the state arrays, counters, the mesh
    origin and the output block are updated in place. ``ictl[I_STEP]`` receives the global
    step reached (the failing one on an error); on an error ``par[P_FAIL_*]`` and
    ``ictl[I_FAIL_ITER]`` say where.

    Returns
    -------
    status : int
        OK, NOT_CONVERGED, OUT_OF_MESH or NON_FINITE (:mod:`hsrdyna.kernels.abi`).
    """
    n = rail.shape[1]
    nw = wheel.shape[1]
    nv = veh.shape[1]
    nq = vmat.shape[2]
    bw = (bands.shape[1] - 1) // 2
    n_steps = ictl[I_N_STEPS]
    step0 = ictl[I_STEP0]
    maxit = ictl[I_MAXIT]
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
    rhs = np.empty(n)
    ustar = np.empty(n)
    corr = np.zeros(n)  # (a train on discrete track: zeros at every step's correction)
    work = np.empty((rail.shape[0], n))
    rv = np.empty(nv + 2 * nq)
    qstar = np.empty(nv)
    N = np.empty((nw, 4))
    dofs = np.empty((nw, 4), dtype=np.int64)
    G = np.empty((nw, nw))
    W = np.empty((nw, 4))
    dstar = np.empty(nw)
    delta = np.empty(nw)
    nwork = np.empty((6, nw))
    nJ = np.empty((nw, nw))
    nA = np.empty((nw, nw))
    bload = np.empty(n)
    fprev = np.empty(nw)  # trains: the previous step's forces, for the Newton's first guess
    for j in range(nw):
        fprev[j] = wheel[W_FORCE, j]
    pguess = np.zeros(points.shape[1], dtype=np.int64)
    supp = np.full((2, n_nodes), -1, dtype=np.int64)  # trains: column supports, by element
    supported = par[P_CORRECTOR] != 0.0 and fac.shape[1] == CHAIN_COLS
    Q = np.empty((nw, nw, 16))  # trains: the column entries of each wheel pair
    qzero = np.zeros((nw, nw), dtype=np.int64)
    qkey = np.full((2, nw), -1, dtype=np.int64)  # gathered anew in every call
    N1 = np.empty((1, 4))
    ncar = vmat.shape[1]
    vt = np.empty_like(vmat)  # the vehicle matrices transposed (predictor and correction)
    transpose_vehicle(vmat, vt)
    timoshenko = par[P_KGA] != 0.0
    cw = np.zeros(nw)  # Timoshenko rail: the in-element compliance under each wheel [m/N]
    # row views made once per call (a view made inside the step loop costs reference counting)
    f = wheel[W_FORCE]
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
    fresh = False  # p_pad, c_pad hold the track predictors of the states (correct's return)
    for s in range(n_steps):
        k = step0 + s + 1
        t = k * dt
        xc = speed * t
        ictl[I_STEP] = k
        if window and xc > par[P_ORIGIN] + shift + 1e-12:
            shift_window(ictl, par, offsets, rail_dof, carry, rail, work, nodes, iwheel)
            fresh = False  # the states re-injected: the predictors anew
        if not locate_contacts(par, xc, t, nodes, rail_dof, fac, wheel, iwheel, N, dofs, cols):
            return OUT_OF_MESH
        if supported:
            column_supports(iwheel, cols, supp)
        predict(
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
            fresh,
        )
        if nw > 4:  # a train: the flexibility from the cache of its column entries
            trial_penetration(eta[s], N, dofs, ustar, qstar, nq, iwheel, dstar)
            flexibility_cached(N, dofs, cols, vmat, iwheel, Q, qzero, qkey, G)
        else:
            contact_flexibility(s, eta, N, dofs, cols, ustar, qstar, vmat, iwheel, dstar, G)
        if timoshenko:
            add_in_element_compliance(par, xc, nodes, wheel, iwheel, G, cw)
        if nw > 4:  # start the Newton from the forces extrapolated linearly in time
            for j in range(nw):
                fj = f[j]
                if fj > 0.0 and fprev[j] > 0.0:
                    f[j] = max(2.0 * fj - fprev[j], 0.0)
                fprev[j] = fj
        it, res = solve_contact(
            f,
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
            nw > 4,  # a train: G from flexibility_cached, symmetric bit for bit
        )
        ictl[I_NEWTON] += it
        if res != res or it > maxit:
            note_failure(par, ictl, t, res, xc, it)
            return NON_FINITE if res != res else NOT_CONVERGED
        fresh = correct(
            par,
            N,
            cols,
            f,
            ustar,
            qstar,
            vt,
            iwheel,
            u,
            v,
            a,
            q,
            qd,
            qdd,
            W,
            corr,
            fac,
            dofs,
            bload,
            supp,
            p_pad,
            c_pad,
        )
        if not wheels_finite(f, iwheel, q, nq):
            note_failure(par, ictl, t, res, xc, it)
            return NON_FINITE
        if k % ictl[I_STRIDE] == 0:
            observe(
                ictl[I_OUT_N], par, points, nodes, rail_dof, u, a, v, qdd, nq, ncar, pguess, N1, obs
            )
        record(k, s, ictl, N, dofs, eta, u, q, nq, wheel, iwheel, out)
        if timoshenko and k % ictl[I_STRIDE] == 0:  # the rail under the wheel: N u - c f
            for j in range(nw):
                out[O_RAIL, ictl[I_OUT_N] - 1, j] -= cw[j] * f[j]
    ictl[I_STEP] = step0 + n_steps
    return OK
