"""The four-lane (four-chain) banded solve of the discrete track (numba), with the factor of
:func:`hsrdyna.solver.chains.chain_factor`.

The window's rows split into four blocks joined by three separators (the layout and the
algebra are in :mod:`hsrdyna.solver.chains`). The four blocks' recurrences are independent
and equally long, so they run as the four lanes of one 256-bit register: every step is one
vector multiply per coefficient and one vector subtraction, for four rows at a time. numba
does not vectorise such a loop by itself (its SLP vectoriser pairs two lanes at best), so the
two sweeps are written as numba intrinsics that emit LLVM's vector instructions directly
(:func:`_make_forward`, :func:`_make_backward`); the rest is plain numba.

The algebra is that of :func:`hsrdyna.solver.chains.chain_solve` (which agrees with it to
round-off); the operations run in a fixed order, without fast-math flags (no reassociation,
no fused multiply-adds): the result is bitwise reproducible, and the same in the ahead-of-time
and in the JIT build, which compile the same instructions.
"""

from __future__ import annotations

from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["chain_solve"]

_DBL = ir.DoubleType()
_V4 = ir.VectorType(_DBL, 4)
_I64 = ir.IntType(64)
_HEAD = 4  # header rows (hsrdyna.solver.chains)


def _c(value: int) -> ir.Constant:
    return ir.Constant(_I64, value)


def _vload(builder, base, k):
    """The 4-vector at doubles ``base + 4 k`` (unaligned)."""
    p = builder.bitcast(builder.gep(base, [_c(4 * k)]), _V4.as_pointer())
    return builder.load(p, align=8)


def _vstore(builder, value, base, k):
    p = builder.bitcast(builder.gep(base, [_c(4 * k)]), _V4.as_pointer())
    builder.store(value, p, align=8)


def _lane_rows(builder, s, b1, b2, n1):
    """The matrix rows of step s in the four lanes."""
    return (s, builder.add(b1, s), builder.sub(b2, s), builder.sub(n1, s))


def _gather(builder, data, rows):
    v = ir.Constant(_V4, [0.0] * 4)
    for lane, i in enumerate(rows):
        v = builder.insert_element(v, builder.load(builder.gep(data, [i])), _c(lane))
    return v


def _scatter(builder, v, data, rows):
    for lane, i in enumerate(rows):
        builder.store(builder.extract_element(v, _c(lane)), builder.gep(data, [i]))


def _data(context, builder, signature, args, k):
    """The data pointers of the intrinsic's first k (array) arguments."""
    return [
        context.make_array(t)(context, builder, v).data
        for t, v in zip(signature.args[:k], args[:k], strict=True)
    ]


def _record(builder, q, first, s, rows):
    """Pointer to row ``first + rows * s`` of the factor (four doubles a row)."""
    return builder.gep(q, [builder.mul(builder.add(first, builder.mul(s, _c(rows))), _c(4))])


def _carried(builder, st):
    """The chain's last five values, from ``st`` (5, 4) into registers (allocas that LLVM
    promotes)."""
    prev = [cgutils.alloca_once(builder, _V4) for _ in range(5)]
    for k in range(5):
        builder.store(_vload(builder, st, k), prev[k])
    return prev


def _advance(builder, prev, p, value):
    """Shift the carried values by one step: ``value`` is the newest."""
    for k in range(4, 0, -1):
        builder.store(p[k - 1], prev[k])
    builder.store(value, prev[0])


def _save(builder, prev, st):
    for k in range(5):
        _vstore(builder, builder.load(prev[k]), st, k)


def _make_forward(spike: bool):
    """The forward sweep over steps ``s0 .. s1-1``: ``y = b ⊙ q0 - q5 ⊙ y₋₅ - … - q1 ⊙ y₋₁``
    for four rows at a time, y written to x's rows; the chain's last five values in ``st``
    (5, 4) on entry and on return (row k: k + 1 steps back). ``spike``: also ``acc[c] +=
    w_c ⊙ y`` (the start separators' sums, ``acc`` (5, 4) in and out)."""

    @intrinsic
    def forward(typingctx, fac, b, x, st, acc, s0, s1, b1, b2, n1, o_w):
        sig = types.void(fac, b, x, st, acc, s0, s1, b1, b2, n1, o_w)

        def codegen(context, builder, signature, args):
            q, bb, xx, sa, ac = _data(context, builder, signature, args, 5)
            s0_, s1_, b1_, b2_, n1_, ow_ = args[5:]
            prev = _carried(builder, sa)
            sums = [cgutils.alloca_once(builder, _V4) for _ in range(5)]
            if spike:
                for c in range(5):
                    builder.store(_vload(builder, ac, c), sums[c])
            with cgutils.for_range_slice(builder, s0_, s1_, _c(1)) as (s, _):
                rec = _record(builder, q, _c(_HEAD), s, 6)
                rows = _lane_rows(builder, s, b1_, b2_, n1_)
                p = [builder.load(v) for v in prev]
                y = builder.fmul(_gather(builder, bb, rows), _vload(builder, rec, 0))
                for k in range(5, 0, -1):
                    y = builder.fsub(y, builder.fmul(_vload(builder, rec, k), p[k - 1]))
                _scatter(builder, y, xx, rows)
                if spike:
                    wrec = _record(builder, q, ow_, s, 5)
                    for c in range(5):
                        acc_c = builder.fadd(
                            builder.load(sums[c]), builder.fmul(_vload(builder, wrec, c), y)
                        )
                        builder.store(acc_c, sums[c])
                _advance(builder, prev, p, y)
            _save(builder, prev, sa)
            if spike:
                for c in range(5):
                    _vstore(builder, builder.load(sums[c]), ac, c)
            return context.get_dummy_value()

        return sig, codegen

    return forward


def _make_backward(spike: bool):
    """The backward sweep over steps ``s1-1`` down to ``s0``: ``x = (y - w ⊙ u) ⊙ q0 - q5 ⊙
    x₊₅ - … - q1 ⊙ x₊₁`` for four rows at a time (y read from x's rows, x written there;
    the ``w ⊙ u`` terms, the start separators' values ``u`` (5, 4), with ``spike`` only); the
    chain's last five values in ``st`` (5, 4) on entry and on return."""

    @intrinsic
    def backward(typingctx, fac, x, st, u, s0, s1, b1, b2, n1, o_b, o_w):
        sig = types.void(fac, x, st, u, s0, s1, b1, b2, n1, o_b, o_w)

        def codegen(context, builder, signature, args):
            q, xx, sa, ua = _data(context, builder, signature, args, 4)
            s0_, s1_, b1_, b2_, n1_, ob_, ow_ = args[4:]
            prev = _carried(builder, sa)
            uv = [_vload(builder, ua, c) for c in range(5)] if spike else []
            with cgutils.for_range_slice(builder, s0_, s1_, _c(1)) as (j, _):
                s = builder.sub(builder.add(s0_, builder.sub(s1_, j)), _c(1))
                rec = _record(builder, q, ob_, s, 6)
                rows = _lane_rows(builder, s, b1_, b2_, n1_)
                p = [builder.load(v) for v in prev]
                v = _gather(builder, xx, rows)
                if spike:
                    wrec = _record(builder, q, ow_, s, 5)
                    for c in range(5):
                        v = builder.fsub(v, builder.fmul(_vload(builder, wrec, c), uv[c]))
                v = builder.fmul(v, _vload(builder, rec, 0))
                for k in range(5, 0, -1):
                    v = builder.fsub(v, builder.fmul(_vload(builder, rec, k), p[k - 1]))
                _scatter(builder, v, xx, rows)
                _advance(builder, prev, p, v)
            _save(builder, prev, sa)
            return context.get_dummy_value()

        return sig, codegen

    return backward


_forward_spike = _make_forward(True)
_forward = _make_forward(False)
_backward_spike = _make_backward(True)
_backward = _make_backward(False)


@intrinsic
def _stack_rows(typingctx, rows):
    """A ``(rows, 4)`` float64 array on the stack (``rows`` a literal): the sweeps' carried
    values, the spike sums, the separators' right-hand side; no heap allocation in the kernel.
    Valid until the calling function returns."""
    if not isinstance(rows, types.IntegerLiteral):
        return None
    m = rows.literal_value
    arr = types.Array(types.float64, 2, "C")
    sig = arr(rows)

    def codegen(context, builder, signature, args):
        data = cgutils.alloca_once(builder, _DBL, size=4 * m)
        out = context.make_array(arr)(context, builder)
        intp = context.get_value_type(types.intp)
        context.populate_array(
            out,
            data=data,
            shape=[ir.Constant(intp, m), ir.Constant(intp, 4)],
            strides=[ir.Constant(intp, 32), ir.Constant(intp, 8)],
            itemsize=ir.Constant(intp, 8),
            meminfo=None,
        )
        return out._getvalue()

    return sig, codegen


@njit(cache=True, _nrt=False)
def chain_solve(fac, b, x):
    """Solve ``A x = b`` with the packed four-chain factor (``fac``: (rows, 4)); x may alias
    b."""
    n = b.shape[0]
    L = int(fac[0, 0])
    Lw = int(fac[0, 1])
    ns = int(fac[0, 2])
    b1 = int(fac[1, 0])
    b2 = int(fac[1, 1])
    o_b = int(fac[1, 2])
    o_w = int(fac[1, 3])
    o_e = int(fac[2, 0])
    o_i = int(fac[2, 1])
    o_s = int(fac[2, 2])
    work = _stack_rows(30)
    st = work[0:5]  # the chains' last five values (row k: k + 1 steps back)
    acc = work[5:10]  # the spikes' sums, by start-separator row
    u = work[10:15]  # the start separators' values
    z = work[15:20]  # the lanes' end couplings Eᵀ y, by end-separator row
    g = work[20:25]  # the separators' right-hand side, entry j at [j >> 2, j & 3] ...
    xs = work[25:30]  # ... and their values
    for k in range(30):
        for lane in range(4):
            work[k, lane] = 0.0
    _forward_spike(fac, b, x, st, acc, 0, Lw, b1, b2, n - 1, o_w)
    _forward(fac, b, x, st, acc, Lw, L, b1, b2, n - 1, o_w)
    for c in range(5):  # z = Eᵀ y over the last five steps, the four lanes at once
        for lane in range(4):
            z[c, lane] = fac[o_e + c, lane] * st[4, lane]
        for t in range(1, 5):
            for lane in range(4):
                z[c, lane] += fac[o_e + 5 * t + c, lane] * st[4 - t, lane]
    for j in range(ns):  # the separators: g = b_S - Σ Zᵀ y
        g[j >> 2, j & 3] = b[int(fac[o_i + 10 + (j >> 2), j & 3])]
    for lane in range(4):
        for c in range(5):
            jj = int(fac[o_i + c, lane])
            g[jj >> 2, jj & 3] -= z[c, lane]
        if fac[o_i + 5, lane] >= 0.0:
            for c in range(5):
                jj = int(fac[o_i + 5 + c, lane])
                g[jj >> 2, jj & 3] -= acc[c, lane]
    for k in range(ns):  # x_S = S⁻¹ g, column by column of S⁻¹ (each sum in the order of k)
        gk = g[k >> 2, k & 3]
        for jb in range(5):
            for lane in range(4):
                xs[jb, lane] += fac[o_s + 5 * k + jb, lane] * gk
    for j in range(ns):
        x[int(fac[o_i + 10 + (j >> 2), j & 3])] = xs[j >> 2, j & 3]
    for lane in range(4):  # the chains start from their separators' values
        for k in range(5):
            st[k, lane] = x[int(fac[o_i + 15 + k, lane])]
            if fac[o_i + 20 + k, lane] >= 0.0:
                u[k, lane] = x[int(fac[o_i + 20 + k, lane])]
    _backward(fac, x, st, u, Lw, L, b1, b2, n - 1, o_b, o_w)
    _backward_spike(fac, x, st, u, 0, Lw, b1, b2, n - 1, o_b, o_w)
