"""The four-chain factor of a bandwidth-5 track matrix, for the kernel's four-lane solve.

A banded forward or backward substitution is a recurrence: each row's multiply-subtract waits
for the row before, so one sweep of a long window runs at the latency of that chain, not at
the core's throughput. Three separators of ``bw = 5`` rows (the middle one 5 + r rows, r < 4,
so that the four blocks are equally long) cut the window into four blocks that do not couple
to one another::

    rows:  B0 | S1 | B1 | S2 | B2 | S3 | B3        (each block L rows)

Each block is factored on its own (Cholesky), in the order in which its chain runs: B0 and B1
downwards, B2 and B3 upwards, every chain towards one of its separators (its *end*
separator: S1, S2, S2, S3). A block's coupling to its end separator then sits in its last
``bw`` rows (``E``, the factor's entries to the separator rows); B1 and B2 also couple, at
their first rows, to their *start* separator (S1 and S3), and that coupling spreads over the
block (the spike ``W = U⁻ᵀ A_{B,S}``, which decays away from the separator: it is kept down
to ``SPIKE_TOL`` of its peak, about 120 of the 765 rows of an 8-car train's window). Block
elimination then reads, with ``Z = [W, E]`` a block's coupling to its separators::

    y_B = U_B⁻ᵀ b_B                              (four forward chains, side by side)
    S x_S = b_S - Σ_B Z_Bᵀ y_B                   (S = A_SS - Σ_B Z_Bᵀ Z_B, 15 + r unknowns)
    U_B x_B = y_B - Z_B x_S                      (four backward chains)

This is exact in exact arithmetic (but for the spike's tail): the solution differs from the
one-sided Cholesky solve by round-off only. The kernel
(:func:`hsrdyna.kernels.chains.chain_solve`) runs the four chains as the four lanes of one
vector register: one vector multiply-subtract a row for all four.

Packed layout: an array of ``CHAIN_COLS = 4`` columns, one per lane, whose rows hold:

* rows 0-3, the header: ``[L, Lw, ns, r]``, ``[b1, b2, Qb, Ws]``, ``[E, index, Sinv, n]``,
  zeros (b1: B1's first row, b2: B2's last, where its upward chain starts; the others the row
  offsets of the parts below; all as floats);
* ``Qf``, rows ``4 + 6 s + k``: for step s of each lane, ``1/U_ss`` (k = 0) and the forward
  coefficients to the rows 1-5 steps before (k = 1-5, scaled by ``1/U_ss``);
* ``Qb``, rows ``Qb + 6 s + k``: ``1/U_ss`` and the backward coefficients to the rows 1-5
  steps after (to the end separator's rows at the last five steps);
* ``Ws``, rows ``Ws + 5 s + c``: the spike (column c: the start separator's row c), for the
  first Lw steps (lanes 0 and 3: zero);
* ``E``, rows ``E + 5 t + c``: the coupling of the lane's last five steps (t) to its end
  separator's rows in the chain's order (c);
* the indices, rows ``index + c``: the Schur index of the end separator's row c, rows
  ``index + 5 + c``: that of the start separator's row c (-1 without), rows
  ``index + 10 + j // 4`` column ``j % 4``: the matrix row of Schur index j, rows
  ``index + 15 + c`` and ``index + 20 + c``: the matrix rows of the end and the start
  separator's row c (-1 without);
* ``Sinv``, rows ``Sinv + 5 k + j // 4`` column ``j % 4``: ``S⁻¹[j, k]`` (column k of S⁻¹
  in five rows).

Lane l's step s is matrix row ``s``, ``B1 + s``, ``B2 - s`` or ``n - 1 - s``.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import cholesky_banded, solve_banded

from hsrdyna.kernels.abi import CHAIN_COLS

__all__ = [
    "CHAIN_BW",
    "CHAIN_COLS",
    "CHAIN_MIN_ROWS",
    "SPIKE_TOL",
    "chain_factor",
    "chain_rows",
    "chain_solve",
]

#: the half-bandwidth the four-chain form is built for (the rail on discrete supports)
CHAIN_BW = 5
#: the fewest rows the form is built for (each block at least two bandwidths long)
CHAIN_MIN_ROWS = 55
#: the spike is kept where it exceeds this fraction of its peak (2⁻¹⁰⁰: what is dropped lies
#: some 14 orders of magnitude below the round-off of the terms kept)
SPIKE_TOL = 2.0**-100

_HEAD = 4


def chain_rows(n: int) -> dict[str, int]:
    """The blocks of an n-row window: block length ``L``, the middle separator's extra rows
    ``r`` and the first rows of S1 (``s1``), B1 (``b1``), S2 (``s2``), B2's last (``b2``,
    where its upward chain starts), S3 (``s3``)."""
    L = (n - 15) // 4
    r = n - 15 - 4 * L
    s1 = L
    s2 = s1 + 5 + L
    s3 = s2 + 5 + r + L
    return {"L": L, "r": r, "s1": s1, "b1": s1 + 5, "s2": s2, "b2": s3 - 1, "s3": s3}


def _lane_rows(n: int, lane: int, m: int) -> np.ndarray:
    """The matrix rows of lane ``lane``'s first m steps."""
    g = chain_rows(n)
    base = (0, g["b1"], g["b2"], n - 1)[lane]
    step = (1, 1, -1, -1)[lane]
    return base + step * np.arange(m)


def _entries(ab: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Entries ``A[i, j]`` of the symmetric matrix in upper banded storage (zero outside)."""
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    d = hi - lo
    inside = d <= CHAIN_BW
    return np.where(inside, ab[CHAIN_BW - np.where(inside, d, 0), hi], 0.0)


def chain_factor(ab: np.ndarray) -> np.ndarray:
    """The packed four-chain factor of a symmetric positive definite matrix of half-bandwidth 5.

    Parameters
    ----------
    ab : numpy.ndarray, shape (6, n)
        The matrix in upper banded storage (``ab[bw - d, j] = A[j - d, j]``), n ≥ 55.

    Returns
    -------
    numpy.ndarray, shape (rows, 4)
        The layout of the module docstring.
    """
    bw, n = ab.shape[0] - 1, ab.shape[1]
    if bw != CHAIN_BW or n < CHAIN_MIN_ROWS:
        raise ValueError(
            f"four-chain factor: half-bandwidth {bw}, {n} rows "
            f"(needs {CHAIN_BW} and >= {CHAIN_MIN_ROWS})"
        )
    g = chain_rows(n)
    L, r = g["L"], g["r"]
    ns = 15 + r
    sep = np.concatenate(
        [g["s1"] + np.arange(5), g["s2"] + np.arange(5 + r), g["s3"] + np.arange(5)]
    )
    schur_of = {int(row): j for j, row in enumerate(sep)}
    S = _entries(ab, sep[:, None], sep[None, :])
    qf = np.zeros((L, 6, 4))
    qb = np.zeros((L, 6, 4))
    spike = np.zeros((L, 5, 4))
    E = np.zeros((5, 5, 4))
    end_idx = np.zeros((5, 4), dtype=np.int64)
    start_idx = np.full((5, 4), -1, dtype=np.int64)
    end_rows = np.zeros((5, 4), dtype=np.int64)
    start_rows = np.full((5, 4), -1, dtype=np.int64)
    k = np.arange(1, 6)
    for lane in range(4):
        rows = _lane_rows(n, lane, L + 5)  # the block, then its end separator's rows
        t = np.arange(L + 5)
        d = np.arange(bw, -1, -1)[:, None]  # storage row bw - d holds distance d
        tt = t[None, :] - d
        sub = np.where(tt >= 0, _entries(ab, rows[np.maximum(tt, 0)], rows[None, :]), 0.0)
        cb = cholesky_banded(sub, lower=False)
        inv = 1.0 / cb[bw, :L]
        qf[:, 0, lane] = inv
        qb[:, 0, lane] = inv
        for kk in k:
            qf[kk:, kk, lane] = cb[bw - kk, kk:L] * inv[kk:]
            qb[:, kk, lane] = cb[bw - kk, kk : L + kk] * inv
        z = np.zeros((L, 5 + (5 if lane in (1, 2) else 0)))
        for c in range(5):  # E: U[s, L + c] for the last five steps s
            s = np.arange(L - 5, L)
            dd = L + c - s
            E[:, c, lane] = np.where(dd <= bw, cb[bw - np.minimum(dd, bw), L + c], 0.0)
            z[L - 5 :, -5 + c] = E[:, c, lane]
        end_idx[:, lane] = [schur_of[int(x)] for x in rows[L:]]
        end_rows[:, lane] = rows[L:]
        cols = list(end_idx[:, lane])
        if lane in (1, 2):  # the spike of the start separator S1 (B1) or S3 (B2)
            s0 = g["s1"] + np.arange(5) if lane == 1 else g["s3"] + np.arange(5)
            a0 = _entries(ab, rows[:L, None], s0[None, :])
            lb = np.zeros((bw + 1, L))  # Uᵀ in lower banded storage: lb[k, j] = U[j, j + k]
            for kk in range(bw + 1):
                lb[kk, : L - kk] = cb[bw - kk, kk:L]
            w = solve_banded((bw, 0), lb, a0)
            spike[:, :, lane] = w
            z[:, :5] = w
            start_idx[:, lane] = [schur_of[int(x)] for x in s0]
            start_rows[:, lane] = s0
            cols = list(start_idx[:, lane]) + cols
        S[np.ix_(cols, cols)] -= z.T @ z
    peak = np.max(np.abs(spike), axis=(1, 2))
    keep = np.nonzero(peak > SPIKE_TOL * peak.max())[0]
    Lw = int(keep[-1]) + 1
    o_qb = _HEAD + 6 * L
    o_ws = o_qb + 6 * L
    o_e = o_ws + 5 * Lw
    o_i = o_e + 25
    o_s = o_i + 25
    out = np.zeros((o_s + 5 * ns, 4))
    out[0] = [L, Lw, ns, r]
    out[1] = [g["b1"], g["b2"], o_qb, o_ws]
    out[2] = [o_e, o_i, o_s, n]
    out[_HEAD:o_qb] = qf.reshape(6 * L, 4)
    out[o_qb:o_ws] = qb.reshape(6 * L, 4)
    out[o_ws:o_e] = spike[:Lw].reshape(5 * Lw, 4)
    out[o_e:o_i] = E.reshape(25, 4)
    out[o_i : o_i + 5] = end_idx
    out[o_i + 5 : o_i + 10] = start_idx
    out[o_i + 10 : o_i + 15].flat[:ns] = sep
    out[o_i + 15 : o_i + 20] = end_rows
    out[o_i + 20 : o_i + 25] = start_rows
    sinv = np.zeros((ns, 20))  # row k: column k of S⁻¹
    sinv[:, :ns] = np.linalg.inv(S).T
    out[o_s:] = sinv.reshape(5 * ns, 4)
    return out


def chain_solve(fac: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``A⁻¹ b`` from the packed four-chain factor, in numpy, lane by lane and row by row: the
    readable reference the kernel's :func:`hsrdyna.kernels.chains.chain_solve` is tested
    against."""
    n = b.shape[0]
    L, Lw, ns, _ = (int(v) for v in fac[0])
    o_qb, o_ws = int(fac[1, 2]), int(fac[1, 3])
    o_e, o_i, o_s = (int(v) for v in fac[2, :3])
    qf = fac[_HEAD:o_qb].reshape(L, 6, 4)
    qb = fac[o_qb:o_ws].reshape(L, 6, 4)
    ws = np.zeros((L, 5, 4))
    ws[:Lw] = fac[o_ws:o_e].reshape(Lw, 5, 4)
    E = fac[o_e:o_i].reshape(5, 5, 4)
    end_idx = fac[o_i : o_i + 5].astype(np.int64)
    start_idx = fac[o_i + 5 : o_i + 10].astype(np.int64)
    sep = fac[o_i + 10 : o_i + 15].ravel()[:ns].astype(np.int64)
    sinv = fac[o_s:].reshape(ns, 20)[:, :ns].T
    x = np.zeros(n)
    y = np.zeros((L, 4))
    gs = b[sep].astype(float)
    for lane in range(4):
        rows = _lane_rows(n, lane, L)
        for s in range(L):
            prev = sum(qf[s, kk, lane] * y[s - kk, lane] for kk in range(1, 6) if s >= kk)
            y[s, lane] = b[rows[s]] * qf[s, 0, lane] - prev
        gs[end_idx[:, lane]] -= E[:, :, lane].T @ y[L - 5 :, lane]
        if start_idx[0, lane] >= 0:
            gs[start_idx[:, lane]] -= ws[:, :, lane].T @ y[:, lane]
    xs = sinv @ gs
    x[sep] = xs
    for lane in range(4):
        rows = _lane_rows(n, lane, L)
        xl = np.concatenate([np.zeros(L), xs[end_idx[:, lane]]])
        u = xs[start_idx[:, lane]] if start_idx[0, lane] >= 0 else np.zeros(5)
        for s in range(L - 1, -1, -1):
            after = sum(qb[s, kk, lane] * xl[s + kk] for kk in range(1, 6))
            xl[s] = (y[s, lane] - ws[s, :, lane] @ u) * qb[s, 0, lane] - after
        x[rows] = xl[:L]
    return x
