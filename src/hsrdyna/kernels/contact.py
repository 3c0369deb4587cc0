"""The contact phases of the kernels (numba): Hermite shape functions and the element search
of the wheels, the contact flexibility (cached inverse columns), the trial penetration and
the Newton iteration on the contact forces (:func:`solve_contact`).
"""

from __future__ import annotations

import math

from numba import njit

from hsrdyna.kernels.abi import (
    IW_CAR,
    IW_COLS,
    IW_DOF,
    IW_ELEM,
    IW_SLOT,
    N_WHEEL_I,
    P_EI,
    P_FAIL_TIME,
    P_FAIL_X,
    P_KGA,
    V_INVERSE,
    W_OFFSET,
)
from hsrdyna.kernels.banded import band_solve

__all__ = [
    "hermite_weights",
    "hermite_weights_dx",
    "iie_weights",
    "iie_rotation_weights",
    "rail_weights",
    "in_element_compliance",
    "add_in_element_compliance",
    "locate",
    "element_dofs",
    "solve_contact",
    "locate_contacts",
    "flexibility",
    "flexibility_cached",
    "trial_penetration",
    "contact_flexibility",
]


@njit(cache=True, _nrt=False)
def hermite_weights(xi, length, N, j):
    """Hermite cubic shape functions at local coordinate xi in [0, 1] into row j of N (., 4)."""
    x2 = xi * xi
    x3 = x2 * xi
    N[j, 0] = 1.0 - 3.0 * x2 + 2.0 * x3
    N[j, 1] = length * (xi - 2.0 * x2 + x3)
    N[j, 2] = 3.0 * x2 - 2.0 * x3
    N[j, 3] = length * (x3 - x2)


@njit(cache=True, _nrt=False)
def hermite_weights_dx(xi, length, dN):
    """x-derivatives of the Hermite shape functions into dN (4,)."""
    x2 = xi * xi
    dN[0] = (-6.0 * xi + 6.0 * x2) / length
    dN[1] = 1.0 - 4.0 * xi + 3.0 * x2
    dN[2] = (6.0 * xi - 6.0 * x2) / length
    dN[3] = 3.0 * x2 - 2.0 * xi


@njit(cache=True, _nrt=False)
def iie_weights(xi, length, phi, N, j):
    """Deflection shape functions N_w of the Timoshenko interdependent interpolation element
    (shear parameter ``phi = 12 EI / (kappa G A h^2)``; 0 gives Hermite's) into row j of N."""
    u = 1.0 - xi
    d = 1.0 / (1.0 + phi)
    N[j, 0] = u * (1.0 + phi + xi - 2.0 * xi * xi) * d
    N[j, 1] = length * xi * u * (2.0 - 2.0 * xi + phi) * 0.5 * d
    N[j, 2] = xi * (phi + 3.0 * xi - 2.0 * xi * xi) * d
    N[j, 3] = -length * xi * u * (2.0 * xi + phi) * 0.5 * d


@njit(cache=True, _nrt=False)
def iie_rotation_weights(xi, length, phi, dN):
    """Rotation shape functions N_theta of the IIE (the cross-section rotation, not dw/dx)
    into dN (4,)."""
    u = 1.0 - xi
    d = 1.0 / (1.0 + phi)
    dN[0] = -6.0 * xi * u / length * d
    dN[1] = u * (1.0 + phi - 3.0 * xi) * d
    dN[2] = 6.0 * xi * u / length * d
    dN[3] = xi * (3.0 * xi - 2.0 + phi) * d


@njit(cache=True, _nrt=False)
def rail_weights(par, xi, length, N, j):
    """The rail's deflection weights at xi into row j of N: Hermite's (Euler-Bernoulli,
    ``par[P_KGA] == 0``, the same operations as :func:`hermite_weights`) or the IIE's with the
    element's own ``Phi = 12 EI / (kappa G A h^2)``."""
    if par[P_KGA] == 0.0:
        hermite_weights(xi, length, N, j)
    else:
        iie_weights(xi, length, 12.0 * par[P_EI] / (par[P_KGA] * length * length), N, j)


@njit(cache=True, _nrt=False)
def in_element_compliance(ei, kga, h, xi):
    """Compliance [m/N] of a Timoshenko element clamped at its nodes under a point load at xi
    (``hsrdyna.physics.timoshenko.in_element_compliance``): what the element's interpolation
    misses of the deflection under the load; 0 at the nodes."""
    p = xi * (1.0 - xi)
    phi = 12.0 * ei / (kga * h * h)
    return (
        h * h * h * p * p * p / (3.0 * ei)
        + h * p / kga
        + h * p * p * (1.0 - 4.0 * p) / (kga * (1.0 + phi))
    )


@njit(cache=True, _nrt=False)
def add_in_element_compliance(par, xc, nodes, wheel, iwheel, G, cw):
    """Timoshenko rail: the in-element compliance ``cw[j]`` of every wheel's contact point
    (a massless spring in series with the Hertz spring), added to the diagonal of ``G``."""
    for j in range(iwheel.shape[1]):
        e = iwheel[IW_ELEM, j]
        L = nodes[e + 1] - nodes[e]
        xi = (xc + wheel[W_OFFSET, j] - nodes[e]) / L
        c = in_element_compliance(par[P_EI], par[P_KGA], L, min(max(xi, 0.0), 1.0))
        cw[j] = c
        G[j, j] += c


@njit(cache=True, _nrt=False)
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


@njit(cache=True, _nrt=False)
def element_dofs(rail_dof, e, out, j):
    """The four track DOFs (w, θ of node e, w, θ of node e + 1) of rail element e into row j
    of out (., 4)."""
    out[j, 0] = rail_dof[e]
    out[j, 1] = rail_dof[e] + 1
    out[j, 2] = rail_dof[e + 1]
    out[j, 3] = rail_dof[e + 1] + 1


@njit(cache=True, _nrt=False)
def _solve_dense(J, g, dx, A, b):
    """dx = -J⁻¹ g, Gaussian elimination with partial pivoting (A, b are work arrays)."""
    n = g.shape[0]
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


@njit(cache=True, _nrt=False)
def _cholesky_element(S, i, j, k0=0):
    """Element (i, j <= i) of the Cholesky factor L (S = L Lᵀ, row by row in place) from the
    elements of rows i and j left of column j: ``S[i, j] - Σ_k L[i, k] L[j, k]`` (four partial
    sums by k mod 4: the dot product is latency-bound with one accumulator) divided by
    ``L[j, j]``, or its square root on the diagonal; False if that pivot is not positive.

    The products for k < ``k0`` (a multiple of 4) are left out: the caller knows them to be
    zero (row i or j starts with zeros), and zeros added to partial sums that start at +0.0
    change no bit."""
    p0 = 0.0
    p1 = 0.0
    p2 = 0.0
    p3 = 0.0
    k4 = j - j % 4
    for k in range(min(k0, k4), k4, 4):
        p0 += S[i, k] * S[j, k]
        p1 += S[i, k + 1] * S[j, k + 1]
        p2 += S[i, k + 2] * S[j, k + 2]
        p3 += S[i, k + 3] * S[j, k + 3]
    for k in range(k4, j):
        p0 += S[i, k] * S[j, k]
    v = S[i, j] - ((p0 + p1) + (p2 + p3))
    if j < i:
        S[i, j] = v / S[j, j]
    elif v > 0.0:
        S[i, i] = math.sqrt(v)
    else:
        return False
    return True


@njit(cache=True, _nrt=False)
def _cholesky_rows(S, m, first):
    """Cholesky ``S = L Lᵀ`` of the leading m x m block (lower triangle, in place), every
    element as :func:`_cholesky_element` computes it, so bitwise the row-by-row result; False
    at the first pivot that is not positive.

    Four rows go together: their elements left of the four rows' diagonal block depend on
    rows above only, so the four dot products (and their divisions) run side by side, four
    independent dependency chains instead of one; the block's own triangle follows element
    by element.

    ``first[i]`` (a float array of whole numbers): the column of row i's first non-zero
    (wheels of cars far apart do not couple: the track's inverse columns underflow to
    zero). L keeps that profile: left of
    ``first[i]`` every element of the row-by-row factor is +0.0 (+0.0 minus sums of zero
    products, divided by a positive pivot), so those are set, not computed, and each dot
    product starts at the first column, rounded down to a multiple of 4, where both rows can
    hold a non-zero (the products left of it are zeros: no bit changes; S finite)."""
    m4 = m - m % 4
    for i0 in range(0, m4, 4):
        i1 = i0 + 1
        i2 = i0 + 2
        i3 = i0 + 3
        f0 = int(min(min(first[i0], first[i1]), min(first[i2], first[i3])))
        for j in range(min(f0, i0)):
            S[i0, j] = 0.0
            S[i1, j] = 0.0
            S[i2, j] = 0.0
            S[i3, j] = 0.0
        for j in range(min(f0, i0), i0):
            ks = max(f0, int(first[j]))
            ks -= ks % 4
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            a3 = 0.0
            b0 = 0.0
            b1 = 0.0
            b2 = 0.0
            b3 = 0.0
            c0 = 0.0
            c1 = 0.0
            c2 = 0.0
            c3 = 0.0
            d0 = 0.0
            d1 = 0.0
            d2 = 0.0
            d3 = 0.0
            k4 = j - j % 4
            for k in range(min(ks, k4), k4, 4):
                s0 = S[j, k]
                s1 = S[j, k + 1]
                s2 = S[j, k + 2]
                s3 = S[j, k + 3]
                a0 += S[i0, k] * s0
                a1 += S[i0, k + 1] * s1
                a2 += S[i0, k + 2] * s2
                a3 += S[i0, k + 3] * s3
                b0 += S[i1, k] * s0
                b1 += S[i1, k + 1] * s1
                b2 += S[i1, k + 2] * s2
                b3 += S[i1, k + 3] * s3
                c0 += S[i2, k] * s0
                c1 += S[i2, k + 1] * s1
                c2 += S[i2, k + 2] * s2
                c3 += S[i2, k + 3] * s3
                d0 += S[i3, k] * s0
                d1 += S[i3, k + 1] * s1
                d2 += S[i3, k + 2] * s2
                d3 += S[i3, k + 3] * s3
            for k in range(k4, j):
                a0 += S[i0, k] * S[j, k]
                b0 += S[i1, k] * S[j, k]
                c0 += S[i2, k] * S[j, k]
                d0 += S[i3, k] * S[j, k]
            sjj = S[j, j]
            S[i0, j] = (S[i0, j] - ((a0 + a1) + (a2 + a3))) / sjj
            S[i1, j] = (S[i1, j] - ((b0 + b1) + (b2 + b3))) / sjj
            S[i2, j] = (S[i2, j] - ((c0 + c1) + (c2 + c3))) / sjj
            S[i3, j] = (S[i3, j] - ((d0 + d1) + (d2 + d3))) / sjj
        for i in range(i0, i0 + 4):
            for j in range(i0, i + 1):
                ks = int(max(first[i], first[j]))
                if not _cholesky_element(S, i, j, ks - ks % 4):
                    return False
    for i in range(m4, m):
        fi = int(first[i])
        for j in range(min(fi, i)):
            S[i, j] = 0.0
        for j in range(min(fi, i), i + 1):
            ks = max(fi, int(first[j]))
            if not _cholesky_element(S, i, j, ks - ks % 4):
                return False
    return True


@njit(cache=True, _nrt=False)
def _forward_rows(S, r, m):
    """Forward substitution ``L y = r`` in place (L: the lower triangle of S), row i as
    ``(r[i] - S[i, 0] y[0] - ... - S[i, i-1] y[i-1]) / S[i, i]`` (subtracted in that order),
    four rows side by side over the columns left of their block (independent chains): bitwise
    the row-by-row result."""
    m4 = m - m % 4
    for i0 in range(0, m4, 4):
        v0 = r[i0]
        v1 = r[i0 + 1]
        v2 = r[i0 + 2]
        v3 = r[i0 + 3]
        for k in range(i0):
            rk = r[k]
            v0 -= S[i0, k] * rk
            v1 -= S[i0 + 1, k] * rk
            v2 -= S[i0 + 2, k] * rk
            v3 -= S[i0 + 3, k] * rk
        v0 = v0 / S[i0, i0]
        r[i0] = v0
        v1 -= S[i0 + 1, i0] * v0
        v1 = v1 / S[i0 + 1, i0 + 1]
        r[i0 + 1] = v1
        v2 -= S[i0 + 2, i0] * v0
        v2 -= S[i0 + 2, i0 + 1] * v1
        v2 = v2 / S[i0 + 2, i0 + 2]
        r[i0 + 2] = v2
        v3 -= S[i0 + 3, i0] * v0
        v3 -= S[i0 + 3, i0 + 1] * v1
        v3 -= S[i0 + 3, i0 + 2] * v2
        r[i0 + 3] = v3 / S[i0 + 3, i0 + 3]
    for i in range(m4, m):
        v = r[i]
        for k in range(i):
            v -= S[i, k] * r[k]
        r[i] = v / S[i, i]


@njit(cache=True, _nrt=False)
def _solve_spd(kt, G, g, dx, S, r, first):
    """dx = -J⁻¹ g for J = I + diag(kt) G with G symmetric positive definite (the trains'
    Newton step): wheels out of contact (kt = 0) take dx = -g; the others solve the SPD
    system ``(diag(1/kt) + G) dx = -g/kt - G dx_out`` by Cholesky on the in-contact set, half
    the work of an LU with pivoting (G is symmetric: :func:`contact_flexibility` builds it
    so for trains). False if a pivot is not positive (the caller then falls back to
    :func:`_solve_dense`); S (nw, nw), r (nw,) and ``first`` (nw,) are scratch (``first``:
    each compact row's first non-zero column, :func:`_cholesky_rows`)."""
    n = g.shape[0]
    m = 0
    for i in range(n):
        if kt[i] > 0.0:
            m += 1
        else:
            dx[i] = -g[i]
    # the in-contact wheels in order form the compact system (ia-th of them: wheel i)
    ia = 0
    for i in range(n if m < n else 0):
        if kt[i] <= 0.0:
            continue
        s_ = -g[i] / kt[i]
        for j in range(n):
            if kt[j] <= 0.0:
                s_ -= G[i, j] * dx[j]
        r[ia] = s_
        ja = 0
        for j in range(n):
            if kt[j] <= 0.0:
                continue
            if ja <= ia:  # lower triangle, row ia
                S[ia, ja] = G[i, j]
                if ja == ia:
                    S[ia, ja] += 1.0 / kt[i]
            ja += 1
        ia += 1
    for i in range(n if m == n else 0):  # all in contact: the same values, without the tests
        r[i] = -g[i] / kt[i]
        for j in range(i + 1):
            S[i, j] = G[i, j]
        S[i, i] += 1.0 / kt[i]
    for ia in range(m):  # each row's first non-zero (the diagonal is positive)
        fa = 0
        while fa < ia and S[ia, fa] == 0.0:
            fa += 1
        first[ia] = fa
    if not _cholesky_rows(S, m, first):  # S = L Lᵀ
        return False
    _forward_rows(S, r, m)  # L y = r
    for i in range(m - 1, -1, -1):  # backward: Lᵀ x = y
        v = r[i]
        for k in range(i + 1, m):
            v -= S[k, i] * r[k]
        r[i] = v / S[i, i]
    ia = 0
    for i in range(n):
        if kt[i] > 0.0:
            dx[i] = r[ia]
            ia += 1
    return True


@njit(cache=True, _nrt=False)
def _residual(f, dstar, G, k_h, delta, g, sym=False):
    """g = f - K_H max(delta,0)^1.5 with delta = dstar - G f; returns max |g|, or NaN when
    a component of g or delta is NaN or infinite (so that no comparison can take it for
    converged: NaN > tol is False).

    ``sym``: G is symmetric, bit for bit (:func:`flexibility_cached` builds it so); then
    ``G f`` runs column by column (row j of G is its column j), every ``delta[i]`` still
    subtracted in the order of j, but the rows' sums independent and vectorised instead of
    one chain of nw subtractions per row."""
    n = f.shape[0]
    res = 0.0
    finite = True
    if sym:
        for i in range(n):
            delta[i] = dstar[i]
        for j in range(n):
            fj = f[j]
            gj = G[j]
            for i in range(n):
                delta[i] = delta[i] - gj[i] * fj
    else:
        for i in range(n):
            s = dstar[i]
            for j in range(n):
                s -= G[i, j] * f[j]
            delta[i] = s
    for i in range(n):
        s = delta[i]
        if not math.isfinite(s):  # a NaN penetration would otherwise read as no contact
            finite = False
        h = k_h * s * math.sqrt(s) if s > 0.0 else 0.0
        g[i] = f[i] - h
        if abs(g[i]) > res:
            res = abs(g[i])
        elif not abs(g[i]) <= res:
            finite = False
    if not finite or res == math.inf:
        return math.nan
    return res


@njit(cache=True, _nrt=False)
def solve_contact(f, dstar, G, k_h, tol, maxit, delta, g, gt, dt_, ft, dx, bw, J, A, sym=False):
    """Newton-Raphson (with backtracking) for the nw contact forces of one step.

    Solves ``f_i = K_H max(delta_i, 0)^1.5`` with ``delta = dstar - G f``, where ``G`` is the
    flexibility of track + vehicle at the contact points for this step. ``f`` holds the
    starting guess and receives the solution. ``g, gt, dt_, ft, dx, bw`` (nw,), ``J`` and
    ``A`` (nw, nw) are scratch arrays (no allocation per step). Returns (iterations, final
    residual); the iteration count exceeds ``maxit`` if it did not converge, and the
    residual is NaN if it became non-finite (the iteration stops there). ``sym``: G is
    symmetric bit for bit (the residual's product by columns, :func:`_residual`).
    """
    n = f.shape[0]
    res = _residual(f, dstar, G, k_h, delta, g, sym)
    it = 0
    if res != res:
        return it, res
    while res > tol:
        it += 1
        if it > maxit:
            return it, res
        if n > 4:  # a train: the symmetric positive definite form, half the work
            for i in range(n):
                gt[i] = 1.5 * k_h * math.sqrt(delta[i]) if delta[i] > 0.0 else 0.0
            if not _solve_spd(gt, G, g, dx, A, bw, J[0]):  # J: scratch until the fallback
                for i in range(n):
                    for j in range(n):
                        J[i, j] = gt[i] * G[i, j]
                    J[i, i] += 1.0
                _solve_dense(J, g, dx, A, bw)
        else:
            for i in range(n):
                kt = 1.5 * k_h * math.sqrt(delta[i]) if delta[i] > 0.0 else 0.0
                for j in range(n):
                    J[i, j] = kt * G[i, j]
                J[i, i] += 1.0
            _solve_dense(J, g, dx, A, bw)
        lam = 1.0
        while True:
            for i in range(n):
                ft[i] = f[i] + lam * dx[i]
            rt = _residual(ft, dstar, G, k_h, dt_, gt, sym)
            if rt < res or lam < 1e-6:
                break
            lam *= 0.5
        for i in range(n):
            f[i] = ft[i]
            g[i] = gt[i]
            delta[i] = dt_[i]
        res = rt
        if res != res:
            return it, res
    # a wheel out of contact carries exactly no force (not a round-off remainder)
    for i in range(n):
        if delta[i] <= 0.0:
            f[i] = 0.0
    return it, res


@njit(cache=True, _nrt=False)
def locate_contacts(par, xc, t, nodes, rail_dof, fac, wheel, iwheel, N, dofs, cols):
    """Phase 2: element, Hermite (IIE) weights and DOFs under every wheel, and the cached columns
    ``cols[j, c] = A⁻¹ e_{dofs[j, c]}`` of the inverse effective track matrix (recomputed when
    the wheel enters another element or the window moved). False if a wheel left the mesh.

    Trains keep ``S + 1 = iwheel.shape[0] - N_WHEEL_I`` column sets per wheel
    (``cols[j, 4 s .. 4 s + 3]`` of element ``iwheel[N_WHEEL_I + s, j]``, the current one in
    set ``iwheel[IW_SLOT, j]``): a wheel cycles through the same few elements of the pattern
    between window shifts, so after the first cycle its columns are looked up, not solved
    for."""
    nstore = iwheel.shape[0] - N_WHEEL_I - 1
    for j in range(wheel.shape[1]):
        x = xc + wheel[W_OFFSET, j]
        e = locate(nodes, x, iwheel[IW_ELEM, j])
        if e < 0:
            par[P_FAIL_TIME] = t
            par[P_FAIL_X] = x
            return False
        iwheel[IW_ELEM, j] = e
        L = nodes[e + 1] - nodes[e]
        rail_weights(par, (x - nodes[e]) / L, L, N, j)
        element_dofs(rail_dof, e, dofs, j)
        if iwheel[IW_COLS, j] != e and nstore > 0:
            slot = -1
            for s_ in range(nstore + 1):
                if iwheel[N_WHEEL_I + s_, j] == e:
                    slot = s_
            if slot < 0:  # solve into an empty slot, else the one farthest from e
                far = -1
                for s_ in range(nstore + 1):
                    tag = iwheel[N_WHEEL_I + s_, j]
                    dist = 1 << 40 if tag < 0 else abs(tag - e)
                    if dist > far:
                        far = dist
                        slot = s_
                iwheel[N_WHEEL_I + slot, j] = e
                for c in range(4):
                    col = cols[j, 4 * slot + c]
                    col[:] = 0.0
                    col[dofs[j, c]] = 1.0
                    band_solve(fac, col, col)
            iwheel[IW_COLS, j] = e
            iwheel[IW_SLOT, j] = slot
            continue
        if iwheel[IW_COLS, j] != e:
            iwheel[IW_COLS, j] = e
            for c in range(4):
                col = cols[j, c]
                col[:] = 0.0
                col[dofs[j, c]] = 1.0
                band_solve(fac, col, col)
    return True


#: a train's wheel pair whose track coupling is below this fraction of a wheel's own
#: flexibility counts as uncoupled through the track (about 9 m apart on the default discrete
#: track at dt = 5e-5 s; the coupling through the car's suspension stays)
FAR_PAIR = 1e-30


@njit(cache=True, _nrt=False)
def _far_pair(dofs, cols, o4, i, j, ratio=FAR_PAIR):
    """True if the sixteen track entries of wheel pair (i, j) (wheel j's columns, set
    ``o4 // 4``, at wheel i's element DOFs) are all at most ``ratio`` (:data:`FAR_PAIR`) times
    the largest of wheel j's own four: the pair's track coupling is then dropped, a change far
    below round-off (the inverse decays exponentially along the rail)."""
    scale = 0.0
    for cc in range(4):
        scale = max(scale, abs(cols[j, o4 + cc, dofs[j, cc]]))
    small = ratio * scale
    for c in range(4):
        for cc in range(4):
            if abs(cols[j, o4 + cc, dofs[i, c]]) > small:
                return False
    return True


@njit(cache=True, _nrt=False)
def flexibility(N, dofs, cols, vmat, iwheel, G):
    """Phase 4a (:func:`contact_flexibility`; shared by the cases of a batch): the
    flexibility ``G`` of track + vehicle between the contact points (wheels of different cars
    couple only through the track)."""
    nw = iwheel.shape[1]
    if nw > 4:  # a train: the track part is symmetric, computed once per pair
        for i in range(nw):
            ci = iwheel[IW_CAR, i]
            li = iwheel[IW_DOF, i]
            for j in range(i, nw):
                o4 = 4 * iwheel[IW_SLOT, j]
                g_ = 0.0
                if not _far_pair(dofs, cols, o4, i, j):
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
def _flexibility_block(dofs, cols, iwheel, i, j, Q, qzero):
    """Fill ``Q[i, j, 4 c + cc] = cols[j, 4 s_j + cc, dofs[i, c]]`` (the track's inverse at
    wheel i's element DOFs for wheel j's unit loads) and ``qzero[i, j]`` (1: all sixteen are
    below :data:`FAR_PAIR` times the largest of wheel j's own entries: wheels far apart,
    where the inverse has decayed by 30 orders of magnitude; their track coupling is dropped,
    a change far below round-off)."""
    o4 = 4 * iwheel[IW_SLOT, j]
    for c in range(4):
        for cc in range(4):
            Q[i, j, 4 * c + cc] = cols[j, o4 + cc, dofs[i, c]]
    qzero[i, j] = 1 if _far_pair(dofs, cols, o4, i, j) else 0
    if qzero[i, j] == 1 and _far_pair(dofs, cols, o4, i, j, FAR_PAIR * FAR_PAIR):
        qzero[i, j] = 2  # so far apart that one element more cannot bring it near


@njit(cache=True, _nrt=False)
def flexibility_cached(N, dofs, cols, vmat, iwheel, Q, qzero, qkey, G):
    """:func:`flexibility` of a train (nw > 4) from a cache ``Q`` (nw, nw, 16) of the column
    entries each pair needs, bitwise the same ``G``.

    ``qkey`` (2, nw) holds the element and column slot (``IW_COLS``, ``IW_SLOT``) each wheel's
    row and column of ``Q`` were gathered with (-1: not yet): a wheel that moved to another
    element has its pairs gathered anew from ``cols`` (a few per step, instead of all 16 nw
    (nw + 1) / 2 scattered reads of a 30 MB store), the others are read contiguously. A pair
    whose sixteen entries are all zero (wheels of cars far apart, the columns underflowed)
    gets ``G = 0`` at once: the sum of its zero products is +0.0. The caller starts ``qkey``
    at -1 and ``qzero`` at 0 whenever ``cols`` may have changed otherwise (a new kernel
    call)."""
    nw = iwheel.shape[1]
    for w in range(nw):
        if qkey[0, w] != iwheel[IW_COLS, w] or qkey[1, w] != iwheel[IW_SLOT, w]:
            qkey[0, w] = iwheel[IW_COLS, w]
            qkey[1, w] = iwheel[IW_SLOT, w]
            for j in range(w, nw):  # pairs 1e-60 apart (qzero 2) stay apart: the wheels
                if qzero[w, j] != 2:  # keep their distances
                    _flexibility_block(dofs, cols, iwheel, w, j, Q, qzero)
            for i in range(w):
                if qzero[i, w] != 2:
                    _flexibility_block(dofs, cols, iwheel, i, w, Q, qzero)
    for i in range(nw):
        ci = iwheel[IW_CAR, i]
        li = iwheel[IW_DOF, i]
        for j in range(i, nw):
            g_ = 0.0
            if qzero[i, j] == 0:
                for c in range(4):
                    for cc in range(4):
                        g_ += N[i, c] * Q[i, j, 4 * c + cc] * N[j, cc]
            if iwheel[IW_CAR, j] == ci:
                g_ += vmat[V_INVERSE, ci, li, iwheel[IW_DOF, j]]
            G[i, j] = g_
            G[j, i] = g_


@njit(cache=True, _nrt=False)
def trial_penetration(eta_s, N, dofs, ustar, qstar, nq, iwheel, dstar):
    """Phase 4a (:func:`contact_flexibility`) for one case: the penetrations without
    contact force ``dstar`` (``eta_s``: this step's irregularity under each wheel)."""
    for i in range(iwheel.shape[1]):
        r = 0.0
        for c in range(4):
            r += N[i, c] * ustar[dofs[i, c]]
        dstar[i] = r + eta_s[i] - qstar[iwheel[IW_CAR, i] * nq + iwheel[IW_DOF, i]]


@njit(cache=True, _nrt=False)
def contact_flexibility(s, eta, N, dofs, cols, ustar, qstar, vmat, iwheel, dstar, G):
    """Phase 4a: trial penetrations ``dstar`` (no contact force, :func:`trial_penetration`)
    and the flexibility ``G`` of track + vehicle between the contact points
    (:func:`flexibility`)."""
    trial_penetration(eta[s], N, dofs, ustar, qstar, vmat.shape[2], iwheel, dstar)
    flexibility(N, dofs, cols, vmat, iwheel, G)
