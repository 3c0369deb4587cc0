"""Build the ahead-of-time kernel module: ``python -m hsrdyna._aot_build KERNELS_PY OUTPUT``.

Called by :mod:`hsrdyna.backend` in a subprocess (so that numba's compiler never loads into
the process that runs cases). Compiles :mod:`hsrdyna.kernels` with ``numba.pycc`` for this
machine's CPU, with C-contiguous array signatures (what the integrator passes; contiguous
layouts let LLVM vectorise as the JIT does), and moves the result into place atomically.
"""

from __future__ import annotations

import os
import sys
import tempfile
import types
import warnings
from pathlib import Path

F1, F2, F3, I1 = "f8[::1]", "f8[:, ::1]", "f8[:, :, ::1]", "i8[::1]"

#: advance(n_steps, step0, dt, speed, nm, gamma, Md, Cd, cm_ratio, fac, Mv, Cv, Avinv, Fg,
#:   wdofs, d_off, k_h, tol, maxit, offsets, origin, window, shift, eta, u, v, a, q, qd, qdd,
#:   f, elem, cols, col_base, stride, out_f, out_w, out_r, out_eta, out_n, fmax, fmin,
#:   loss_steps, stats, info)
ADVANCE = (
    f"Tuple((i8, i8))(i8, i8, f8, f8, {F1}, f8, {F2}, {F2}, f8, {F2}, {F2}, {F2}, {F2}, {F1}, "
    f"{I1}, {F1}, f8, f8, i8, {F1}, {F1}, b1, f8, {F2}, {F1}, {F1}, {F1}, {F1}, {F1}, {F1}, "
    f"{F1}, {I1}, {F3}, {I1}, i8, {F2}, {F2}, {F2}, {F2}, {I1}, {F1}, {F1}, {I1}, {I1}, {F1})"
)
REINJECT = f"void({F1}, f8, f8, {F2}, {F2})"


def build(source: Path, output: Path) -> None:
    """Compile the kernels in ``source`` into the extension module file ``output``."""
    warnings.simplefilter("ignore")
    import llvmlite.binding as llvm
    from numba.pycc import CC

    # a private copy of the module, with numba's on-disk JIT cache off: its entries would name
    # this stand-alone module and break the package's own JIT cache
    kernels = types.ModuleType("hsrdyna_kernels_source")
    kernels.__file__ = str(source)
    code = source.read_text().replace("@njit(cache=True)", "@njit(cache=False)")
    exec(compile(code, str(source), "exec"), kernels.__dict__)  # noqa: S102 - our own source
    with tempfile.TemporaryDirectory(dir=output.parent) as tmp:
        cc = CC("_hsrdyna_kernels")
        cc.output_dir = tmp
        cc.target_cpu = llvm.get_host_cpu_name()
        cc.verbose = False
        cc.export("advance", ADVANCE)(kernels.advance.py_func)
        cc.export("reinject", REINJECT)(kernels.reinject.py_func)
        cc.compile()
        (built,) = Path(tmp).glob("_hsrdyna_kernels*")
        os.replace(built, output)


if __name__ == "__main__":
    build(Path(sys.argv[1]), Path(sys.argv[2]))
