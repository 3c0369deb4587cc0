"""The Newton-Raphson iteration on the contact forces of one step (numba):
:func:`solve_contact`, its residual, and the small dense solves of its Jacobian (the
trains' symmetric positive definite form by a profile Cholesky, four rows side by side).

One of the kernel sources (``docs/kernel.md``); it imports only numba. The names are also
importable from :mod:`hsrdyna.kernels.contact`, the contact phases that call it.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["solve_contact"]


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
def _backward_rows(S, r, m, first):
    """Backward substitution ``Lᵀ x = y`` in place (L: the lower triangle of S, with the
    profile ``first`` of :func:`_cholesky_rows`), row i as ``(y[i] - L[i+1, i] x[i+1] - ...
    - L[m-1, i] x[m-1]) / L[i, i]`` subtracted in that order: bitwise that loop.

    Below row ``kmax`` (the last row whose profile reaches column i) every ``L[k, i]`` is
    zero, and subtracting a zero product changes no bit of a sum that is not zero: those
    products come last, and are left out unless the sum is zero (then they are subtracted,
    as the full loop does)."""
    kmax = m - 1  # the last row k with first[k] <= i: it only moves up as i does
    for i in range(m - 1, -1, -1):
        while kmax > i and first[kmax] > i:
            kmax -= 1
        v = r[i]
        col = S[i + 1 : kmax + 1, i]  # views: indices from 0
        rr = r[i + 1 : kmax + 1]
        for k in range(kmax - i):
            v -= col[k] * rr[k]
        if v == 0.0:  # a zero sum: the left-out terms, as the full loop has them
            for k in range(kmax + 1, m):
                v -= S[k, i] * r[k]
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
    _backward_rows(S, r, m, first)  # Lᵀ x = y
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
