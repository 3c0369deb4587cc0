"""The random track profile at many points (numba): the cubic Hermite interpolant of the
harmonic sum on its grid, times the raised-cosine taper, as
:meth:`hsrdyna.physics.irregularity.random_profile.RandomProfile.__call__` computes it with
numpy, operation for operation (the same value at every point, bitwise: numpy's element-wise
arithmetic is the scalar IEEE arithmetic, and both call the C library's cosine).

One of the kernel sources, exported by the ahead-of-time module beside ``advance``
(:mod:`hsrdyna.kernels.loader`), called by :func:`hsrdyna.solver.chunks.irregularity_chunk`
for a random profile's chunks: a long run evaluates the irregularity under every wheel at
every step, 9 million points for the ICE3 over 1 km, and numpy's twenty-odd passes over
each block of points cost about 3 % of such a run, this loop a third of that.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["hermite_profile"]


@njit(cache=True, _nrt=False)
def hermite_profile(values, slopes, spacing, start, length, taper, x, out):
    """``out[i]`` = the tapered profile at ``x[i]`` [m]: zero outside [start, start +
    length]; the arguments are those of :data:`hsrdyna.kernels.abi.PROFILE_PARAMS`."""
    h = spacing
    last = values.shape[0] - 2
    for i in range(x.shape[0]):
        s = x[i] - start
        if s != s:  # a position that is not a number: no profile either
            out[i] = math.nan
            continue
        if not (s >= 0.0 and s <= length):  # outside: numpy's where(inside, p, 0)
            p = 0.0
        else:
            sc = min(max(s, 0.0), length)  # np.clip (s is inside: sc = s)
            j = min(int(sc / h), last)
            t = sc / h - j
            t2 = t * t
            t3 = t2 * t
            p = (
                (2.0 * t3 - 3.0 * t2 + 1.0) * values[j]
                + (t3 - 2.0 * t2 + t) * h * slopes[j]
                + (-2.0 * t3 + 3.0 * t2) * values[j + 1]
                + (t3 - t2) * h * slopes[j + 1]
            )
        w = 1.0
        if taper != 0.0:
            d = min(s, length - s)
            if d < taper:
                w = 0.5 * (1.0 - math.cos(math.pi * min(max(d, 0.0), taper) / taper))
        out[i] = p * w
