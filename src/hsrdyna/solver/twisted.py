"""The twisted (two-sided) Cholesky factor of a bandwidth-5 track matrix, for the kernel's
two-chain solve.

A banded forward or backward substitution is a recurrence: each row's multiply-subtract waits
for the row before, so one sweep of a long window runs at the latency of that chain, not at
the core's throughput. Splitting the rows into a top block T, a middle block M of ``bw`` rows
and a bottom block B (no row of T couples to a row of B: they are more than ``bw`` apart)
gives two independent chains of half the length each::

    A = [A_TT  A_TM   0  ]      A_TT = Uᵀ U   (Cholesky from the top: the first rows of the
        [A_MT  A_MM  A_MB]                    full matrix's factor)
        [ 0    A_BM  A_BB]      R A_BB R = Vᵀ V (Cholesky from the bottom, R the reversal)

    y_T = U⁻ᵀ b_T,  z_B = V⁻ᵀ R b_B                        (two forward chains, side by side)
    S x_M = b_M - E_Tᵀ y_T - E_Bᵀ z_B                      (S = A_MM - E_Tᵀ E_T - E_Bᵀ E_B)
    U x_T = y_T - E_T x_M,  V R x_B = z_B - E_B x_M        (two backward chains)

with ``E_T = U⁻ᵀ A_TM`` and ``E_B = V⁻ᵀ R A_BM`` (each non-zero only in its ``bw`` rows next to
the middle: the off-diagonal entries of the two factors). This is block elimination, exact in
exact arithmetic: the solution differs from the one-sided Cholesky solve by round-off only.

Packed layout (``n + TWIST_EXTRA`` rows, 12 columns; the 12th column marks the form for the
kernel, :func:`hsrdyna.kernels.banded.band_solve`):

* rows ``0 .. p-1``: the top factor as :func:`hsrdyna.solver.packing.scaled_factor` packs it
  (``1/U_jj``, the forward coefficients to rows above, the backward ones to rows below);
* rows ``p .. p+4``: the middle, unused (zero);
* rows ``p+5 .. n-1``: the bottom factor in the original row order: column 0 ``1/V_ii``,
  columns 1-5 the forward coefficients to rows ``i+1 .. i+5`` (the bottom chain runs upwards),
  columns 6-10 the backward ones to rows ``i-1 .. i-5``;
* rows ``n .. n+4``: ``E_T`` (row r: factor row ``p-5+r``; column c: middle row ``p+c``);
* rows ``n+5 .. n+9``: ``E_B`` (row r: factor row ``p+5+r``);
* rows ``n+10 .. n+14``: ``S⁻¹``;
* row ``n+15``: column 0 holds ``p``.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import cholesky_banded

__all__ = ["TWIST_BW", "TWIST_EXTRA", "twisted_factor", "twisted_solve"]

#: the half-bandwidth the twisted form is built for (the rail on discrete supports)
TWIST_BW = 5
#: rows packed after the n factor rows
TWIST_EXTRA = 16


def _scaled(cb: np.ndarray) -> np.ndarray:
    """:func:`hsrdyna.solver.packing.scaled_factor` (kept local: no import cycle)."""
    bw, n = cb.shape[0] - 1, cb.shape[1]
    inv = 1.0 / cb[bw]
    fac = np.zeros((n, 2 * bw + 1))
    fac[:, 0] = inv
    for k in range(1, bw + 1):
        fac[k:, k] = cb[bw - k, k:] * inv[k:]
        fac[: n - k, bw + k] = cb[bw - k, k:] * inv[: n - k]
    return fac


def _upper(cb: np.ndarray, i: int, j: int) -> float:
    """Entry (i, j) of an upper banded factor ``cb`` (zero outside the band)."""
    bw = cb.shape[0] - 1
    return float(cb[bw - (j - i), j]) if 0 <= j - i <= bw else 0.0


def twisted_factor(ab: np.ndarray) -> np.ndarray:
    """The packed twisted factor of a symmetric positive definite matrix of half-bandwidth 5.

    Parameters
    ----------
    ab : numpy.ndarray, shape (6, n)
        The matrix in upper banded storage (``ab[bw - d, j] = A[j - d, j]``), n ≥ 20.

    Returns
    -------
    numpy.ndarray, shape (n + 16, 12)
        The layout of the module docstring.
    """
    bw, n = ab.shape[0] - 1, ab.shape[1]
    if bw != TWIST_BW or n < 4 * TWIST_BW:
        raise ValueError(f"twisted factor: half-bandwidth {bw}, {n} rows (needs 5 and >= 20)")
    m = bw
    p = (n - m) // 2
    cb = cholesky_banded(ab, lower=False)  # its first p rows factor A_TT
    abr = np.empty_like(ab)  # R A R in the same storage
    for d in range(bw + 1):
        abr[bw - d, :d] = 0.0
        abr[bw - d, d:] = ab[bw - d, d:][::-1]
    cbr = cholesky_banded(abr, lower=False)  # its first n - p - m rows factor R A_BB R
    top, bot = _scaled(cb), _scaled(cbr)
    out = np.zeros((n + TWIST_EXTRA, 12))
    out[:p, :11] = top[:p]
    rows = np.arange(p + m, n)
    out[rows, :11] = bot[n - 1 - rows]
    et = np.array([[_upper(cb, p - m + r, p + c) for c in range(m)] for r in range(m)])
    # E_B in the original order: factor row p+m+r (reversed n-1-(p+m+r)), middle row p+c
    eb = np.array(
        [[_upper(cbr, n - 1 - (p + m + r), n - 1 - (p + c)) for c in range(m)] for r in range(m)]
    )
    amm = np.zeros((m, m))
    for c in range(m):
        for c2 in range(m):
            i, j = sorted((p + c, p + c2))
            amm[c, c2] = ab[bw - (j - i), j]
    schur = amm - et.T @ et - eb.T @ eb
    out[n : n + m, :m] = et
    out[n + m : n + 2 * m, :m] = eb
    out[n + 2 * m : n + 3 * m, :m] = np.linalg.inv(schur)
    out[n + 3 * m, 0] = p
    return out


def twisted_solve(tw: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``A⁻¹ b`` from the packed twisted factor, in numpy, row by row: the readable reference
    the kernel's :func:`hsrdyna.kernels.banded.twisted_solve5` is tested against."""
    n = b.shape[0]
    m = TWIST_BW
    p = int(tw[n + 3 * m, 0])
    x = np.zeros(n)
    for j in range(p):  # top, downwards
        x[j] = b[j] * tw[j, 0] - sum(tw[j, k] * x[j - k] for k in range(1, m + 1) if j >= k)
    for i in range(n - 1, p + m - 1, -1):  # bottom, upwards
        x[i] = b[i] * tw[i, 0] - sum(tw[i, k] * x[i + k] for k in range(1, m + 1) if i + k < n)
    g = (
        b[p : p + m]
        - tw[n : n + m, :m].T @ x[p - m : p]
        - tw[n + m : n + 2 * m, :m].T @ x[p + m : p + 2 * m]
    )
    x[p : p + m] = tw[n + 2 * m : n + 3 * m, :m] @ g
    for i in range(p - 1, -1, -1):
        x[i] = x[i] * tw[i, 0] - sum(tw[i, m + k] * x[i + k] for k in range(1, m + 1))
    for i in range(p + m, n):
        x[i] = x[i] * tw[i, 0] - sum(tw[i, m + k] * x[i - k] for k in range(1, m + 1))
    return x
