"""Compiled (numba) kernels of the fast time integrator.

This file is the one source of the kernels. :mod:`hsrdyna.backend` runs it either compiled
ahead of time from this very source (``numba.pycc``, the default: no JIT runtime in memory) or
just in time by numba (the fallback). It imports nothing from the package, so that the
ahead-of-time build can load it on its own.

Readable reference versions of the same equations live in :mod:`hsrdyna.integrator`
(``integrate_reference``: monolithic Newton-Raphson with scipy) and :mod:`hsrdyna.window`
(numpy re-injection); the tests run both and compare.

Why numba: a converged case takes 10^4-10^5 time steps on ~200 rail DOFs. Each step is a few
thousand floating-point operations, far less than the ~5-10 µs interpreter overhead of every
numpy/scipy call, so a pure-Python loop is dominated by call overhead (≈ 30x slower).

Storage conventions: symmetric banded matrices in LAPACK upper form
(``ab[u + i - j, j] = A[i, j]``), Cholesky factors from ``scipy.linalg.cholesky_banded``
(upper, ``A = Uᵀ U``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# status codes returned by advance() (the same numbers as hsrdyna.backend's)
OK = 0
NOT_CONVERGED = 1
OUT_OF_MESH = 2


@njit(cache=True)
def cho_solve(fac, b, x):
    """Solve ``A x = b`` with a factor packed by :func:`hsrdyna.backend.scaled_factor`.

    x may alias b.

    The three previous unknowns stay in registers and the newest is subtracted last, so each
    row's dependency chain is one multiply and one subtraction: this solve is the sequential
    part of a step.
    """
    n = fac.shape[0]
    y1 = 0.0
    y2 = 0.0
    y3 = 0.0
    for j in range(n):  # forward: Uᵀ y = b
        y = b[j] * fac[j, 0] - fac[j, 3] * y3 - fac[j, 2] * y2
        y -= fac[j, 1] * y1
        x[j] = y
        y3 = y2
        y2 = y1
        y1 = y
    x1 = 0.0
    x2 = 0.0
    x3 = 0.0
    for i in range(n - 1, -1, -1):  # backward: U x = y
        xi = x[i] * fac[i, 0] - fac[i, 6] * x3 - fac[i, 5] * x2
        xi -= fac[i, 4] * x1
        x[i] = xi
        x3 = x2
        x2 = x1
        x1 = xi


@njit(cache=True)
def band_predictor(Md, Cd, p_pad, c_pad, y):
    """``y = M p + C c`` for M, C given by their diagonals (``backend.band_diagonals``);
    ``p_pad`` and ``c_pad`` hold p and c at offset 3 with three zeros at each end. Diagonal
    by diagonal, each inner loop is a contiguous multiply-add that vectorises."""
    n = y.shape[0]
    for i in range(n):
        y[i] = 0.0
    for d in range(7):
        m = Md[d]
        c = Cd[d]
        for i in range(n):
            y[i] += m[i] * p_pad[i + d] + c[i] * c_pad[i + d]


@njit(cache=True)
def band_product(Md, p_pad, y):
    """``y = M p`` for M given by its diagonals, p padded as in :func:`band_predictor`."""
    n = y.shape[0]
    for i in range(n):
        y[i] = 0.0
    for d in range(7):
        m = Md[d]
        for i in range(n):
            y[i] += m[i] * p_pad[i + d]


@njit(cache=True)
def hermite_weights(xi, length, N):
    """Hermite cubic shape functions at local coordinate xi in [0, 1] into N (4,)."""
    x2 = xi * xi
    x3 = x2 * xi
    N[0] = 1.0 - 3.0 * x2 + 2.0 * x3
    N[1] = length * (xi - 2.0 * x2 + x3)
    N[2] = 3.0 * x2 - 2.0 * x3
    N[3] = length * (x3 - x2)


@njit(cache=True)
def hermite_weights_dx(xi, length, dN):
    """x-derivatives of the Hermite shape functions into dN (4,)."""
    x2 = xi * xi
    dN[0] = (-6.0 * xi + 6.0 * x2) / length
    dN[1] = 1.0 - 4.0 * xi + 3.0 * x2
    dN[2] = (6.0 * xi - 6.0 * x2) / length
    dN[3] = 3.0 * x2 - 2.0 * xi


@njit(cache=True)
def locate(nodes, x, guess):
    """Index e of the element with nodes[e] <= x <= nodes[e+1], searching from ``guess``;
    -1 if x is outside the mesh."""
    n = nodes.shape[0]
    if x < nodes[0] or x > nodes[n - 1]:
        return -1
    e = min(max(guess, 0), n - 2)
    while e < n - 2 and nodes[e + 1] < x:
        e += 1
    while e > 0 and nodes[e] > x:
        e -= 1
    return e


@njit(cache=True)
def reinject(offsets, old_origin, new_origin, fields, work):
    """Map rail fields from the mesh at ``old_origin`` to the same pattern at ``new_origin``.

    ``fields`` (k, n_dof) holds nodal (value, slope) pairs of k fields (deflection, velocity,
    acceleration); each new node takes the Hermite interpolant of the old element that
    contains it (value and x-derivative); a node that coincides with an old node copies it;
    nodes beyond the old mesh (entering at the front) start at rest.
    """
    n_nodes = offsets.shape[0]
    k = fields.shape[0]
    N = np.empty(4)
    dN = np.empty(4)
    e = 0
    old0 = old_origin + offsets[0]
    old_end = old_origin + offsets[n_nodes - 1]
    for p in range(n_nodes):
        x = new_origin + offsets[p]
        if x > old_end + 1e-9:
            for f in range(k):
                work[f, 2 * p] = 0.0
                work[f, 2 * p + 1] = 0.0
            continue
        if x < old0 - 1e-9:
            for f in range(k):
                work[f, 2 * p] = 0.0
                work[f, 2 * p + 1] = 0.0
            continue
        while e < n_nodes - 2 and old_origin + offsets[e + 1] < x - 1e-9:
            e += 1
        xl = old_origin + offsets[e]
        xr = old_origin + offsets[e + 1]
        L = xr - xl
        xi = (x - xl) / L
        if abs(xi) < 1e-9:
            for f in range(k):
                work[f, 2 * p] = fields[f, 2 * e]
                work[f, 2 * p + 1] = fields[f, 2 * e + 1]
            continue
        if abs(xi - 1.0) < 1e-9:
            for f in range(k):
                work[f, 2 * p] = fields[f, 2 * e + 2]
                work[f, 2 * p + 1] = fields[f, 2 * e + 3]
            continue
        hermite_weights(xi, L, N)
        hermite_weights_dx(xi, L, dN)
        for f in range(k):
            w = 0.0
            t = 0.0
            for a in range(4):
                w += N[a] * fields[f, 2 * e + a]
                t += dN[a] * fields[f, 2 * e + a]
            work[f, 2 * p] = w
            work[f, 2 * p + 1] = t
    for f in range(k):
        for i in range(2 * n_nodes):
            fields[f, i] = work[f, i]


@njit(cache=True)
def _solve4(J, g, dx, A, b):
    """dx = -J^-1 g for a 4x4 system, Gaussian elimination with partial pivoting (A, b are
    work arrays)."""
    n = 4
    for r in range(n):
        b[r] = -g[r]
        for k in range(n):
            A[r, k] = J[r, k]
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        if p != c:
            for k in range(n):
                A[c, k], A[p, k] = A[p, k], A[c, k]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            m = A[r, c] / A[c, c]
            for k in range(c, n):
                A[r, k] -= m * A[c, k]
            b[r] -= m * b[c]
    for r in range(n - 1, -1, -1):
        s = b[r]
        for k in range(r + 1, n):
            s -= A[r, k] * dx[k]
        dx[r] = s / A[r, r]


@njit(cache=True)
def _residual(f, dstar, G, k_h, delta, g):
    """g = f - K_H max(delta,0)^1.5 with delta = dstar - G f; returns max |g|."""
    res = 0.0
    for i in range(4):
        s = dstar[i]
        for j in range(4):
            s -= G[i, j] * f[j]
        delta[i] = s
        h = k_h * s * math.sqrt(s) if s > 0.0 else 0.0
        g[i] = f[i] - h
        if abs(g[i]) > res:
            res = abs(g[i])
    return res


@njit(cache=True)
def solve_contact(f, dstar, G, k_h, tol, maxit, delta, work, J, A):
    """Newton-Raphson (with backtracking) for the four contact forces of one step.

    Solves ``f_i = K_H max(delta_i, 0)^1.5`` with ``delta = dstar - G f``, where ``G`` is the
    flexibility of rail + vehicle at the contact points for this step. ``f`` holds the
    starting guess and receives the solution. ``work`` (6, 4), ``J`` and ``A`` (4, 4) are
    scratch arrays (no allocation per step). Returns (iterations, final residual); the
    iteration count exceeds ``maxit`` if it did not converge.
    """
    g = work[0]
    gt = work[1]
    dt_ = work[2]
    ft = work[3]
    dx = work[4]
    bw = work[5]
    res = _residual(f, dstar, G, k_h, delta, g)
    it = 0
    while res > tol:
        it += 1
        if it > maxit:
            return it, res
        for i in range(4):
            kt = 1.5 * k_h * math.sqrt(delta[i]) if delta[i] > 0.0 else 0.0
            for j in range(4):
                J[i, j] = kt * G[i, j]
            J[i, i] += 1.0
        _solve4(J, g, dx, A, bw)
        lam = 1.0
        while True:
            for i in range(4):
                ft[i] = f[i] + lam * dx[i]
            rt = _residual(ft, dstar, G, k_h, dt_, gt)
            if rt < res or lam < 1e-6:
                break
            lam *= 0.5
        for i in range(4):
            f[i] = ft[i]
            g[i] = gt[i]
            delta[i] = dt_[i]
        res = rt
    # a wheel out of contact carries exactly no force (not a round-off remainder)
    for i in range(4):
        if delta[i] <= 0.0:
            f[i] = 0.0
    return it, res


@njit(cache=True)
def advance(
    n_steps,
    step0,
    dt,
    speed,
    nm,
    gamma,
    Md,
    Cd,
    cm_ratio,
    fac,
    Mv,
    Cv,
    Avinv,
    Fg,
    wdofs,
    d_off,
    k_h,
    tol,
    maxit,
    offsets,
    origin,
    window,
    shift,
    eta,
    u,
    v,
    a,
    q,
    qd,
    qdd,
    f,
    elem,
    cols,
    col_base,
    stride,
    out_f,
    out_w,
    out_r,
    out_eta,
    out_n,
    fmax,
    fmin,
    loss_steps,
    stats,
    info,
):
    """Advance the coupled system ``n_steps`` Newmark steps from global step ``step0``.

    Parameters (all SI; arrays are modified in place)
    -------------------------------------------------
    nm : (6,) Newmark constants a0..a5; gamma : Newmark delta.
    Md, Cd : rail mass and damping as diagonals (``backend.band_diagonals``); cm_ratio : c/m when
        the rail damping is that multiple of its mass matrix (consistent Kelvin foundation), so
        that one banded product serves both, or -1; fac : the Cholesky
        factor of the rail's ``K + a0 M + a1 C`` packed by ``backend.scaled_factor``.
    Mv, Cv, Avinv, Fg : vehicle mass, damping, inverse effective stiffness, gravity load.
    wdofs, d_off : wheel DOF indices and wheel offsets [m].
    offsets, origin (1,), window, shift : mesh node offsets, current mesh origin [m], whether the
        mesh is re-injected, and by how much [m].
    eta : (n_steps, 4) irregularity at the wheels at each new step.
    u, v, a, q, qd, qdd, f : rail and vehicle state and contact forces at step0.
    elem, cols, col_base : per-wheel element index and cached columns of the inverse effective
        rail matrix for the element's four DOFs (``cols[j, k, :] = A⁻¹ e_{col_base[j]+k}``).
    stride, out_* , out_n (1,): store every ``stride``-th global step into out_* at out_n[0].
    fmax, fmin, loss_steps : running extremes of the contact force and count of steps out of
        contact per wheel. stats (2,): Newton iterations, re-injections (accumulated).
    info (4,): on failure, time, residual, wheel position, iterations.

    Returns
    -------
    status, step : int
        OK/NOT_CONVERGED/OUT_OF_MESH and the global step index reached.
    """
    n = u.shape[0]
    a0, a1, a2, a3, a4, a5 = nm[0], nm[1], nm[2], nm[3], nm[4], nm[5]
    n_nodes = offsets.shape[0]
    nodes = np.empty(n_nodes)
    for p in range(n_nodes):
        nodes[p] = origin[0] + offsets[p]
    p_pad = np.zeros(n + 6)
    c_pad = np.zeros(n + 6)
    rhs = np.empty(n)
    ustar = np.empty(n)
    fields = np.empty((3, n))
    work = np.empty((3, n))
    rv = np.empty(10)
    qstar = np.empty(10)
    N = np.empty((4, 4))
    G = np.empty((4, 4))
    W = np.empty((4, 4))
    dstar = np.empty(4)
    delta = np.empty(4)
    nwork = np.empty((6, 4))
    nJ = np.empty((4, 4))
    nA = np.empty((4, 4))
    for s in range(n_steps):
        k = step0 + s + 1
        t = k * dt
        xc = speed * t
        # --- move the window: shift the mesh pattern and re-inject the rail state
        if window and xc > origin[0] + shift + 1e-12:
            new_origin = origin[0] + shift
            for i in range(n):
                fields[0, i] = u[i]
                fields[1, i] = v[i]
                fields[2, i] = a[i]
            reinject(offsets, origin[0], new_origin, fields, work)
            for i in range(n):
                u[i] = fields[0, i]
                v[i] = fields[1, i]
                a[i] = fields[2, i]
            origin[0] = new_origin
            for p in range(n_nodes):
                nodes[p] = new_origin + offsets[p]
            for j in range(4):
                col_base[j] = -1
            stats[1] += 1
        # --- contact points: element, Hermite weights, cached inverse columns
        for j in range(4):
            x = xc + d_off[j]
            e = locate(nodes, x, elem[j])
            if e < 0:
                info[0] = t
                info[2] = x
                return OUT_OF_MESH, k
            elem[j] = e
            L = nodes[e + 1] - nodes[e]
            hermite_weights((x - nodes[e]) / L, L, N[j])
            if col_base[j] != 2 * e:
                col_base[j] = 2 * e
                for c in range(4):
                    col = cols[j, c]
                    col[:] = 0.0
                    col[2 * e + c] = 1.0
                    cho_solve(fac, col, col)
        # --- predictor: rail u* = A^-1 (M p + C c), vehicle q* = Av^-1 (Fg + Mv p + Cv c)
        if cm_ratio >= 0.0:  # C = (c/m) M: R = M (p + (c/m) c)
            b0 = a0 + cm_ratio * a1
            b1 = a2 + cm_ratio * a4
            b2 = a3 + cm_ratio * a5
            for i in range(n):
                p_pad[i + 3] = b0 * u[i] + b1 * v[i] + b2 * a[i]
            band_product(Md, p_pad, rhs)
        else:
            for i in range(n):
                p_pad[i + 3] = a0 * u[i] + a2 * v[i] + a3 * a[i]
                c_pad[i + 3] = a1 * u[i] + a4 * v[i] + a5 * a[i]
            band_predictor(Md, Cd, p_pad, c_pad, rhs)
        cho_solve(fac, rhs, ustar)
        for i in range(10):
            s_ = Fg[i]
            for jj in range(10):
                s_ += Mv[i, jj] * (a0 * q[jj] + a2 * qd[jj] + a3 * qdd[jj])
                s_ += Cv[i, jj] * (a1 * q[jj] + a4 * qd[jj] + a5 * qdd[jj])
            rv[i] = s_
        for i in range(10):
            s_ = 0.0
            for jj in range(10):
                s_ += Avinv[i, jj] * rv[jj]
            qstar[i] = s_
        # --- flexibility at the contact points and trial penetrations
        for i in range(4):
            bi = col_base[i]
            r = 0.0
            for c in range(4):
                r += N[i, c] * ustar[bi + c]
            dstar[i] = r + eta[s, i] - qstar[wdofs[i]]
            for j in range(4):
                g_ = 0.0
                for c in range(4):
                    for cc in range(4):
                        g_ += N[i, c] * cols[j, cc, bi + c] * N[j, cc]
                G[i, j] = g_ + Avinv[wdofs[i], wdofs[j]]
        it, res = solve_contact(f, dstar, G, k_h, tol, maxit, delta, nwork, nJ, nA)
        stats[0] += it
        if it > maxit:
            info[0] = t
            info[1] = res
            info[2] = xc
            info[3] = it
            return NOT_CONVERGED, k
        # --- corrector: states at t + dt, then Newmark velocities and accelerations
        for j in range(4):
            for c in range(4):
                W[j, c] = f[j] * N[j, c]
        for i in range(n):
            corr = 0.0
            for j in range(4):
                for c in range(4):
                    corr += W[j, c] * cols[j, c, i]
            unew = ustar[i] - corr
            anew = a0 * (unew - u[i]) - a2 * v[i] - a3 * a[i]
            v[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * anew)
            a[i] = anew
            u[i] = unew
        for i in range(10):
            qnew = qstar[i]
            for j in range(4):
                qnew += Avinv[i, wdofs[j]] * f[j]
            anew = a0 * (qnew - q[i]) - a2 * qd[i] - a3 * qdd[i]
            qd[i] = qd[i] + dt * ((1.0 - gamma) * qdd[i] + gamma * anew)
            qdd[i] = anew
            q[i] = qnew
        for j in range(4):
            if f[j] > fmax[j]:
                fmax[j] = f[j]
            if f[j] < fmin[j]:
                fmin[j] = f[j]
            if f[j] <= 0.0:
                loss_steps[j] += 1
        if k % stride == 0:
            o = out_n[0]
            for j in range(4):
                bj = col_base[j]
                r = 0.0
                for c in range(4):
                    r += N[j, c] * u[bj + c]
                out_f[o, j] = f[j]
                out_w[o, j] = q[wdofs[j]]
                out_r[o, j] = r
                out_eta[o, j] = eta[s, j]
            out_n[0] = o + 1
    return OK, step0 + n_steps
