"""The supports of a train's cached inverse columns (numba): where each column of the
column store (:func:`hsrdyna.kernels.contact.locate_contacts`) is not negligible.

The inverse of the effective track matrix ``K + a0 M + a1 C`` decays exponentially away from
its diagonal (the mass term ``a0 M`` dominates at the time steps a contact model needs), so a
column ``A⁻¹ e_k`` is negligible a few metres from row k. The rail correction of a train on
discrete track (:func:`hsrdyna.kernels.step.correct`) sums the columns over these supports
only.
"""

from __future__ import annotations

from numba import njit

from hsrdyna.kernels.abi import IW_COLS, IW_SLOT

__all__ = ["COLUMN_SUPPORT", "column_supports"]

#: a cached inverse column's support: the rows where it exceeds this fraction of its
#: largest entry (the inverse decays exponentially along the rail; about 6 m each side on the
#: default discrete track at dt = 5e-5 s). Outside it the column is treated as zero.
COLUMN_SUPPORT = 1e-20


@njit(cache=True, _nrt=False)
def column_supports(iwheel, cols, supp):
    """The support ``supp[0, e] .. supp[1, e]`` (rows lo .. hi-1) of the four inverse columns
    of element e: the rows where one of them exceeds :data:`COLUMN_SUPPORT` times its largest
    entry; computed for the element each wheel's current columns belong to (``IW_COLS``), the
    first time a wheel meets it (the caller starts ``supp`` at -1).

    The columns of an element are a function of the element and of the factor alone (every
    wheel solves them alike, bitwise, :func:`hsrdyna.kernels.contact.locate_contacts`), so the
    support is kept per element for the whole call: solved anew for the same element (a
    window shift without a column store) or held by another wheel, it is the same."""
    n = cols.shape[2]
    for j in range(iwheel.shape[1]):
        e = iwheel[IW_COLS, j]
        if supp[0, e] >= 0:
            continue
        s = iwheel[IW_SLOT, j]
        lo_s = n
        hi_s = 0
        for c in range(4):
            col = cols[j, 4 * s + c]
            b0 = 0.0  # the largest |entry|, four running maxima (the same maximum)
            b1 = 0.0
            b2 = 0.0
            b3 = 0.0
            n4 = n - n % 4
            for i in range(0, n4, 4):
                b0 = max(b0, abs(col[i]))
                b1 = max(b1, abs(col[i + 1]))
                b2 = max(b2, abs(col[i + 2]))
                b3 = max(b3, abs(col[i + 3]))
            for i in range(n4, n):
                b0 = max(b0, abs(col[i]))
            big = max(max(b0, b1), max(b2, b3))
            small = COLUMN_SUPPORT * big
            lo = 0
            while lo < n and abs(col[lo]) <= small:
                lo += 1
            hi = n
            while hi > lo and abs(col[hi - 1]) <= small:
                hi -= 1
            lo_s = min(lo_s, lo)
            hi_s = max(hi_s, hi)
        supp[0, e] = lo_s
        supp[1, e] = max(hi_s, lo_s)
