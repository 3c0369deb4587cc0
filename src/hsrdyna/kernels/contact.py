"""The contact phases of the kernels (numba): Hermite shape functions and the element search
of the wheels, the contact flexibility (cached inverse columns), the trial penetration and
the Newton iteration on the contact forces (:func:`solve_contact`, from
:mod:`hsrdyna.kernels.newton`).
"""

from __future__ import annotations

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
from hsrdyna.kernels.newton import (  # the Newton iteration's own module; its names here too
    _backward_rows,  # noqa: F401
    _cholesky_element,  # noqa: F401
    _cholesky_rows,  # noqa: F401
    _forward_rows,  # noqa: F401
    _residual,  # noqa: F401
    _solve_dense,  # noqa: F401
    _solve_spd,  # noqa: F401
    solve_contact,
)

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
    cars = iwheel[IW_CAR]
    wdof = iwheel[IW_DOF]
    for i in range(nw):
        ci = cars[i]
        li = wdof[i]
        n0 = N[i, 0]
        n1 = N[i, 1]
        n2 = N[i, 2]
        n3 = N[i, 3]
        # row i from its diagonal on, as views: the index k = j - i runs from 0
        qv = Q[i, i:]
        zv = qzero[i, i:]
        cv = cars[i:]
        dv = wdof[i:]
        nv = N[i:]
        grow = G[i, i:]
        gcol = G[i:, i]
        inv = vmat[V_INVERSE, ci, li]
        for k in range(nw - i):
            g_ = 0.0
            if zv[k] == 0:
                qk = qv[k]
                nj0 = nv[k, 0]
                nj1 = nv[k, 1]
                nj2 = nv[k, 2]
                nj3 = nv[k, 3]
                g_ += n0 * qk[0] * nj0
                g_ += n0 * qk[1] * nj1
                g_ += n0 * qk[2] * nj2
                g_ += n0 * qk[3] * nj3
                g_ += n1 * qk[4] * nj0
                g_ += n1 * qk[5] * nj1
                g_ += n1 * qk[6] * nj2
                g_ += n1 * qk[7] * nj3
                g_ += n2 * qk[8] * nj0
                g_ += n2 * qk[9] * nj1
                g_ += n2 * qk[10] * nj2
                g_ += n2 * qk[11] * nj3
                g_ += n3 * qk[12] * nj0
                g_ += n3 * qk[13] * nj1
                g_ += n3 * qk[14] * nj2
                g_ += n3 * qk[15] * nj3
            if cv[k] == ci:
                g_ += inv[dv[k]]
            grow[k] = g_
            gcol[k] = g_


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
