"""Banded linear algebra of the kernels (numba): the Cholesky solves with a factor packed by
:func:`hsrdyna.solver.packing.scaled_factor`, the predictor's products with a matrix stored
by diagonals (:func:`hsrdyna.solver.packing.band_diagonals`) and the list of its non-zero
diagonals. Floating-point operations run in a fixed order (no fastmath): bitwise
reproducible, equal between the ahead-of-time and the JIT build.
"""

from __future__ import annotations

from numba import njit

from hsrdyna.kernels.abi import CHAIN_COLS, P_A0, P_DT, P_GAMMA
from hsrdyna.kernels.chains import chain_solve

__all__ = [
    "cho_solve",
    "cho_solve5",
    "cho_solve_band",
    "band_solve",
    "band_predictor",
    "band_predictor7",
    "band_predictor_masked",
    "band_product",
    "band_product7",
    "nonzero_diagonals",
    "band_predictor7_sym",
    "is_band5_pad_mask",
    "band_predictor11_sym",
    "correct_solve5",
]


@njit(cache=True, _nrt=False)
def cho_solve(fac, b, x):
    """Solve ``A x = b`` with a bandwidth-3 factor packed by
    :func:`hsrdyna.solver.packing.scaled_factor`.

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


@njit(cache=True, _nrt=False)
def cho_solve5(fac, b, x):
    """Solve ``A x = b`` with a bandwidth-5 factor (the rail on discrete supports, sleeper and
    ballast DOFs interleaved): :func:`cho_solve`'s register form, the same operation order as
    :func:`cho_solve_band`. x may alias b."""
    n = fac.shape[0]
    y1 = 0.0
    y2 = 0.0
    y3 = 0.0
    y4 = 0.0
    y5 = 0.0
    for j in range(n):  # forward: Uᵀ y = b
        y = b[j] * fac[j, 0] - fac[j, 5] * y5 - fac[j, 4] * y4 - fac[j, 3] * y3
        y -= fac[j, 2] * y2
        y -= fac[j, 1] * y1
        x[j] = y
        y5 = y4
        y4 = y3
        y3 = y2
        y2 = y1
        y1 = y
    x1 = 0.0
    x2 = 0.0
    x3 = 0.0
    x4 = 0.0
    x5 = 0.0
    for i in range(n - 1, -1, -1):  # backward: U x = y
        xi = x[i] * fac[i, 0] - fac[i, 10] * x5 - fac[i, 9] * x4 - fac[i, 8] * x3
        xi -= fac[i, 7] * x2
        xi -= fac[i, 6] * x1
        x[i] = xi
        x5 = x4
        x4 = x3
        x3 = x2
        x2 = x1
        x1 = xi


@njit(cache=True, _nrt=False)
def cho_solve_band(fac, b, x):
    """Solve ``A x = b`` for any half-bandwidth ``bw = (fac.shape[1] - 1) // 2`` (same packed
    factor layout as :func:`cho_solve`); x may alias b. The general path for track matrices
    wider than the rail's (discrete supports)."""
    n = fac.shape[0]
    bw = (fac.shape[1] - 1) // 2
    for j in range(n):  # forward: Uᵀ y = b
        y = b[j] * fac[j, 0]
        for k in range(min(bw, j), 0, -1):
            y -= fac[j, k] * x[j - k]
        x[j] = y
    for i in range(n - 1, -1, -1):  # backward: U x = y
        xi = x[i] * fac[i, 0]
        for k in range(min(bw, n - 1 - i), 0, -1):
            xi -= fac[i, bw + k] * x[i + k]
        x[i] = xi


@njit(cache=True, _nrt=False)
def band_solve(fac, b, x):
    """``x = A⁻¹ b``: the specialised bandwidth-3 solve for the rail, bandwidth 5 for the
    rail on discrete supports (one-sided, or the four-chain factor of ``CHAIN_COLS`` columns:
    :mod:`hsrdyna.kernels.chains`), else the general one."""
    if fac.shape[1] == CHAIN_COLS:
        chain_solve(fac, b, x)
    elif fac.shape[1] == 7:
        cho_solve(fac, b, x)
    elif fac.shape[1] == 11:
        cho_solve5(fac, b, x)
    else:
        cho_solve_band(fac, b, x)


@njit(cache=True, _nrt=False)
def band_predictor(Md, Cd, p_pad, c_pad, y):
    """``y = M p + C c`` for M, C given by their ``2 bw + 1`` diagonals
    (``hsrdyna.solver.packing.band_diagonals``); ``p_pad`` and ``c_pad`` hold p and c at
    offset bw with bw zeros at each end. Diagonal by diagonal, each inner loop is a contiguous
    multiply-add that vectorises."""
    n = y.shape[0]
    for i in range(n):
        y[i] = 0.0
    for d in range(Md.shape[0]):
        for i in range(n):
            y[i] += Md[d, i] * p_pad[i + d] + Cd[d, i] * c_pad[i + d]


@njit(cache=True, _nrt=False)
def band_predictor_masked(Md, Cd, cmask, p_pad, c_pad, y):
    """:func:`band_predictor` that skips the diagonals of C flagged zero in ``cmask`` (discrete
    supports: the damping sits at the pads, sleepers and ballast only, on few diagonals); the
    same sums in the same order where C is not skipped."""
    n = y.shape[0]
    for i in range(n):
        y[i] = 0.0
    for d in range(Md.shape[0]):
        if cmask[d]:
            for i in range(n):
                y[i] += Md[d, i] * p_pad[i + d] + Cd[d, i] * c_pad[i + d]
        else:
            for i in range(n):
                y[i] += Md[d, i] * p_pad[i + d]


@njit(cache=True, _nrt=False)
def band_product(Md, p_pad, y):
    """``y = M p`` for M given by its diagonals, p padded as in :func:`band_predictor`."""
    n = y.shape[0]
    for i in range(n):
        y[i] = 0.0
    if Md.shape[0] == 7:  # the rail's bandwidth 3: a constant trip count
        for d in range(7):
            for i in range(n):
                y[i] += Md[d, i] * p_pad[i + d]
        return
    for d in range(Md.shape[0]):
        for i in range(n):
            y[i] += Md[d, i] * p_pad[i + d]


@njit(cache=True, _nrt=False)
def band_product7(Md, p_pad, y):
    """``y = M p`` for bandwidth 3 in one pass: each ``y[i]`` summed from 0.0 over the
    diagonals in ascending order, as :func:`hsrdyna.kernels.step.band_product` does in seven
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
def band_predictor7(Md, Cd, p_pad, c_pad, y):
    """:func:`band_predictor` for bandwidth 3 in one pass (the Timoshenko rail, whose
    damping is not a multiple of its mass): each ``y[i]`` summed from 0.0 over the diagonals
    in ascending order, the same sums as :func:`band_predictor`, one load and store of ``y``
    instead of seven."""
    m0 = Md[0]
    m1 = Md[1]
    m2 = Md[2]
    m3 = Md[3]
    m4 = Md[4]
    m5 = Md[5]
    m6 = Md[6]
    c0 = Cd[0]
    c1 = Cd[1]
    c2 = Cd[2]
    c3 = Cd[3]
    c4 = Cd[4]
    c5 = Cd[5]
    c6 = Cd[6]
    for i in range(y.shape[0]):
        r = 0.0
        r += m0[i] * p_pad[i] + c0[i] * c_pad[i]
        r += m1[i] * p_pad[i + 1] + c1[i] * c_pad[i + 1]
        r += m2[i] * p_pad[i + 2] + c2[i] * c_pad[i + 2]
        r += m3[i] * p_pad[i + 3] + c3[i] * c_pad[i + 3]
        r += m4[i] * p_pad[i + 4] + c4[i] * c_pad[i + 4]
        r += m5[i] * p_pad[i + 5] + c5[i] * c_pad[i + 5]
        r += m6[i] * p_pad[i + 6] + c6[i] * c_pad[i + 6]
        y[i] = r


@njit(cache=True, _nrt=False)
def nonzero_diagonals(Cd, cmask):
    """``cmask[d] = 1`` where diagonal d of C holds a non-zero, else 0."""
    for d in range(Cd.shape[0]):
        cmask[d] = 0
        for i in range(Cd.shape[1]):
            if Cd[d, i] != 0.0:
                cmask[d] = 1
                break


@njit(cache=True, _nrt=False)
def is_band5_pad_mask(Md, cmask):
    """True if the fused discrete-track predictor :func:`predict_solve5` applies: bandwidth 5
    and C non-zero on exactly its five central diagonals (the pads, sleepers and ballast)."""
    if Md.shape[0] != 11:
        return False
    for d in range(11):
        if cmask[d] != (1 if 3 <= d <= 7 else 0):
            return False
    return True


@njit(cache=True, _nrt=False)
def band_predictor11_sym(Md, Cd, p_pad, c_pad, y):
    """:func:`band_predictor_masked` for bandwidth 5 with C on its five central diagonals
    (:func:`is_band5_pad_mask`: the discrete track) in one pass, each ``y[i]`` summed from 0.0
    over the diagonals in ascending order (the same sums), reading only the upper diagonals
    of M and C (``Md[5 + d]``, ``d = 0..5``; C on ``Cd[5..7]``): a lower diagonal of a
    symmetric matrix is its upper one shifted, ``Md[5 - d][i] = Md[5 + d][i - d]``
    (:func:`hsrdyna.solver.packing.band_diagonals` stores exactly that), so the same values
    enter in the same order (the same result, bitwise) from 9 streams of the matrices
    instead of 16, and one load and store of ``y`` instead of eleven. The first five rows,
    where ``i - d < 0``, keep the plain form."""
    n = y.shape[0]
    m5 = Md[5]
    m6 = Md[6]
    m7 = Md[7]
    m8 = Md[8]
    m9 = Md[9]
    m10 = Md[10]
    c5 = Cd[5]
    c6 = Cd[6]
    c7 = Cd[7]
    for i in range(min(5, n)):
        r = 0.0
        r += Md[0, i] * p_pad[i]
        r += Md[1, i] * p_pad[i + 1]
        r += Md[2, i] * p_pad[i + 2]
        r += Md[3, i] * p_pad[i + 3] + Cd[3, i] * c_pad[i + 3]
        r += Md[4, i] * p_pad[i + 4] + Cd[4, i] * c_pad[i + 4]
        r += m5[i] * p_pad[i + 5] + c5[i] * c_pad[i + 5]
        r += m6[i] * p_pad[i + 6] + c6[i] * c_pad[i + 6]
        r += m7[i] * p_pad[i + 7] + c7[i] * c_pad[i + 7]
        r += m8[i] * p_pad[i + 8]
        r += m9[i] * p_pad[i + 9]
        r += m10[i] * p_pad[i + 10]
        y[i] = r
    for j in range(n - 5):  # row i = j + 5
        r = 0.0
        r += m10[j] * p_pad[j + 5]
        r += m9[j + 1] * p_pad[j + 6]
        r += m8[j + 2] * p_pad[j + 7]
        r += m7[j + 3] * p_pad[j + 8] + c7[j + 3] * c_pad[j + 8]
        r += m6[j + 4] * p_pad[j + 9] + c6[j + 4] * c_pad[j + 9]
        r += m5[j + 5] * p_pad[j + 10] + c5[j + 5] * c_pad[j + 10]
        r += m6[j + 5] * p_pad[j + 11] + c6[j + 5] * c_pad[j + 11]
        r += m7[j + 5] * p_pad[j + 12] + c7[j + 5] * c_pad[j + 12]
        r += m8[j + 5] * p_pad[j + 13]
        r += m9[j + 5] * p_pad[j + 14]
        r += m10[j + 5] * p_pad[j + 15]
        y[j + 5] = r


@njit(cache=True, _nrt=False)
def correct_solve5(par, fac, b, j0, ustar, u, v, a, x):
    """The rail's Newmark correction of the discrete track: ``x = A⁻¹ b`` (``b``: the
    assembled contact load, zero before row ``j0``) by :func:`cho_solve5`, with the state
    update ``u = u* - x``, ``a = a0 (u - u_old) - a2 v - a3 a``, ``v = v + dt ((1 - γ) a_old
    + γ a)`` done row by row inside the backward sweep (``par``: the kernel's parameters).

    The forward sweep starts at row ``j0``: above it b is zero and so is every ``y`` of the
    full sweep (``+0.0 · f - f · (+0.0)`` is ``+0.0``). The same operations in the same order
    as ``band_solve`` and then the update loop of ``correct``: bitwise the same state."""
    n = u.shape[0]
    dt = par[P_DT]
    gamma = par[P_GAMMA]
    a0 = par[P_A0]
    a2 = par[P_A0 + 2]
    a3 = par[P_A0 + 3]
    for j in range(min(j0, n)):
        x[j] = 0.0
    y1 = 0.0
    y2 = 0.0
    y3 = 0.0
    y4 = 0.0
    y5 = 0.0
    for j in range(j0, n):  # forward: Uᵀ y = b
        y = b[j] * fac[j, 0] - fac[j, 5] * y5 - fac[j, 4] * y4 - fac[j, 3] * y3
        y -= fac[j, 2] * y2
        y -= fac[j, 1] * y1
        x[j] = y
        y5 = y4
        y4 = y3
        y3 = y2
        y2 = y1
        y1 = y
    x1 = 0.0
    x2 = 0.0
    x3 = 0.0
    x4 = 0.0
    x5 = 0.0
    for i in range(n - 1, -1, -1):  # backward: U x = y, and the update of row i
        xi = x[i] * fac[i, 0] - fac[i, 10] * x5 - fac[i, 9] * x4 - fac[i, 8] * x3
        xi -= fac[i, 7] * x2
        xi -= fac[i, 6] * x1
        x[i] = xi
        x5 = x4
        x4 = x3
        x3 = x2
        x2 = x1
        x1 = xi
        unew = ustar[i] - xi
        anew = a0 * (unew - u[i]) - a2 * v[i] - a3 * a[i]
        v[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * anew)
        a[i] = anew
        u[i] = unew


@njit(cache=True, _nrt=False)
def band_predictor7_sym(Md, Cd, p_pad, c_pad, y):
    """:func:`band_predictor7` reading only the upper diagonals of M and C (``Md[3 + d]``,
    ``d = 0..3``): a lower diagonal of a symmetric matrix is its upper one shifted,
    ``Md[3 - d][i] = Md[3 + d][i - d]`` (:func:`hsrdyna.solver.packing.band_diagonals` stores
    exactly that), so the same values enter in the same order (the same result, bitwise)
    from 8 streams of the matrices instead of 14. The first three rows, where ``i - d < 0``,
    use the stored lower diagonals."""
    n = y.shape[0]
    m0 = Md[0]
    m1 = Md[1]
    m2 = Md[2]
    m3 = Md[3]
    m4 = Md[4]
    m5 = Md[5]
    m6 = Md[6]
    c0 = Cd[0]
    c1 = Cd[1]
    c2 = Cd[2]
    c3 = Cd[3]
    c4 = Cd[4]
    c5 = Cd[5]
    c6 = Cd[6]
    for i in range(min(3, n)):
        r = 0.0
        r += m0[i] * p_pad[i] + c0[i] * c_pad[i]
        r += m1[i] * p_pad[i + 1] + c1[i] * c_pad[i + 1]
        r += m2[i] * p_pad[i + 2] + c2[i] * c_pad[i + 2]
        r += m3[i] * p_pad[i + 3] + c3[i] * c_pad[i + 3]
        r += m4[i] * p_pad[i + 4] + c4[i] * c_pad[i + 4]
        r += m5[i] * p_pad[i + 5] + c5[i] * c_pad[i + 5]
        r += m6[i] * p_pad[i + 6] + c6[i] * c_pad[i + 6]
        y[i] = r
    for j in range(n - 3):  # row i = j + 3
        r = 0.0
        r += m6[j] * p_pad[j + 3] + c6[j] * c_pad[j + 3]
        r += m5[j + 1] * p_pad[j + 4] + c5[j + 1] * c_pad[j + 4]
        r += m4[j + 2] * p_pad[j + 5] + c4[j + 2] * c_pad[j + 5]
        r += m3[j + 3] * p_pad[j + 6] + c3[j + 3] * c_pad[j + 6]
        r += m4[j + 3] * p_pad[j + 7] + c4[j + 3] * c_pad[j + 7]
        r += m5[j + 3] * p_pad[j + 8] + c5[j + 3] * c_pad[j + 8]
        r += m6[j + 3] * p_pad[j + 9] + c6[j + 3] * c_pad[j + 9]
        y[j + 3] = r
