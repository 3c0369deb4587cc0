"""The two-chain (twisted) banded solve of the discrete track (numba), with the factor of
:func:`hsrdyna.solver.twisted.twisted_factor`.

The rows of a window split into a top block, solved from the top, and a bottom block, solved
from the bottom, joined through a middle block of five rows (block elimination; the layout
and the algebra are in :mod:`hsrdyna.solver.twisted`). Each loop below advances both chains
by one row: the two recurrences are independent, so the core overlaps them and a sweep costs
about half the time of the one-sided sweep, whose every row waits for the one before. The
result differs from the one-sided Cholesky solve by round-off only; the operations run in a
fixed order (no fastmath), so it is bitwise reproducible and equal between the ahead-of-time
and the JIT build.
"""

from __future__ import annotations

from numba import njit

__all__ = ["twisted_solve5"]


@njit(cache=True, _nrt=False, inline="always")
def _forward(fac, b, x, n, p):
    """Both forward chains: the top rows 0 .. p-1 downwards, the bottom rows n-1 .. p+5
    upwards, one row of each per iteration."""
    y1 = 0.0
    y2 = 0.0
    y3 = 0.0
    y4 = 0.0
    y5 = 0.0
    z1 = 0.0
    z2 = 0.0
    z3 = 0.0
    z4 = 0.0
    z5 = 0.0
    i = n - 1
    for _ in range(n - 5 - 2 * p):  # the bottom block's extra row (n - 5 odd)
        z = b[i] * fac[i, 0]
        x[i] = z
        z1 = z
        i -= 1
    for j in range(p):
        y = b[j] * fac[j, 0] - fac[j, 5] * y5 - fac[j, 4] * y4 - fac[j, 3] * y3
        z = b[i] * fac[i, 0] - fac[i, 5] * z5 - fac[i, 4] * z4 - fac[i, 3] * z3
        y -= fac[j, 2] * y2
        z -= fac[i, 2] * z2
        y -= fac[j, 1] * y1
        z -= fac[i, 1] * z1
        x[j] = y
        x[i] = z
        y5 = y4
        y4 = y3
        y3 = y2
        y2 = y1
        y1 = y
        z5 = z4
        z4 = z3
        z3 = z2
        z2 = z1
        z1 = z
        i -= 1


@njit(cache=True, _nrt=False, inline="always")
def _middle(fac, b, x, n, p):
    """The five middle unknowns from their Schur complement: ``x_M = S⁻¹ (b_M - E_Tᵀ y_T -
    E_Bᵀ z_B)``."""
    g0 = b[p]
    g1 = b[p + 1]
    g2 = b[p + 2]
    g3 = b[p + 3]
    g4 = b[p + 4]
    for r in range(5):
        yt = x[p - 5 + r]
        zb = x[p + 5 + r]
        g0 -= fac[n + r, 0] * yt + fac[n + 5 + r, 0] * zb
        g1 -= fac[n + r, 1] * yt + fac[n + 5 + r, 1] * zb
        g2 -= fac[n + r, 2] * yt + fac[n + 5 + r, 2] * zb
        g3 -= fac[n + r, 3] * yt + fac[n + 5 + r, 3] * zb
        g4 -= fac[n + r, 4] * yt + fac[n + 5 + r, 4] * zb
    for c in range(5):
        s = n + 10 + c
        x[p + c] = (
            fac[s, 0] * g0 + fac[s, 1] * g1 + fac[s, 2] * g2 + fac[s, 3] * g3 + fac[s, 4] * g4
        )


@njit(cache=True, _nrt=False)
def twisted_solve5(fac, b, x):
    """Solve ``A x = b`` with the packed twisted factor (``fac``: (n + 16, 12); n from ``b``).
    x may alias b."""
    n = b.shape[0]
    p = int(fac[n + 15, 0])
    _forward(fac, b, x, n, p)
    _middle(fac, b, x, n, p)
    x1 = x[p]  # the top chain upwards from the middle: x1 = x[i + 1] ...
    x2 = x[p + 1]
    x3 = x[p + 2]
    x4 = x[p + 3]
    x5 = x[p + 4]
    w1 = x[p + 4]  # the bottom chain downwards from it: w1 = x[k - 1] ...
    w2 = x[p + 3]
    w3 = x[p + 2]
    w4 = x[p + 1]
    w5 = x[p]
    k = p + 5
    for i in range(p - 1, -1, -1):
        xi = x[i] * fac[i, 0] - fac[i, 10] * x5 - fac[i, 9] * x4 - fac[i, 8] * x3
        xk = x[k] * fac[k, 0] - fac[k, 10] * w5 - fac[k, 9] * w4 - fac[k, 8] * w3
        xi -= fac[i, 7] * x2
        xk -= fac[k, 7] * w2
        xi -= fac[i, 6] * x1
        xk -= fac[k, 6] * w1
        x[i] = xi
        x[k] = xk
        x5 = x4
        x4 = x3
        x3 = x2
        x2 = x1
        x1 = xi
        w5 = w4
        w4 = w3
        w3 = w2
        w2 = w1
        w1 = xk
        k += 1
    for kk in range(2 * p + 5, n):  # the bottom block's extra row
        k = kk
        xk = x[k] * fac[k, 0] - fac[k, 10] * w5 - fac[k, 9] * w4 - fac[k, 8] * w3
        xk -= fac[k, 7] * w2
        xk -= fac[k, 6] * w1
        x[k] = xk
        w5 = w4
        w4 = w3
        w3 = w2
        w2 = w1
        w1 = xk
