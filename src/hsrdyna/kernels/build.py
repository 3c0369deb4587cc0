"""Build an ahead-of-time kernel module:
``python -m hsrdyna.kernels.build OUTPUT single|batch``.

``single`` builds the one-at-a-time kernel (``advance``, ``reinject``), ``batch`` the batched
kernel (``advance_batch``); both from the kernel sources of this package
(:data:`SOURCES`). Called by :mod:`hsrdyna.kernels.loader`
in a subprocess per module (so that numba's compiler never loads into the process that runs
cases, and the two modules build in parallel). Compiles the kernels with ``numba.pycc`` for this
machine's CPU, with the C-contiguous array signatures derived from the parameter tables of
:mod:`hsrdyna.kernels.abi` (what the integrator passes; contiguous layouts let LLVM vectorise
as the JIT does), and moves the result into place atomically.

The batched module is compiled with LLVM's SLP vectoriser on (``NUMBA_SLP_VECTORIZE=1``,
off in numba by default): the lane kernel's loops (:mod:`hsrdyna.kernels.lanes`) need it.

``numba.pycc`` needs setuptools (its ``distutils``) and a C compiler. On failure the build
prints one line starting with ``hsrdyna-build-failure:`` that says why, which the caller
reports before it falls back to the JIT.
"""

from __future__ import annotations

import os
import sys
import tempfile
import types
import warnings
from pathlib import Path

from hsrdyna.kernels.abi import (
    ADVANCE_BATCH_PARAMS,
    ADVANCE_PARAMS,
    ADVANCE_RETURN,
    PROFILE_PARAMS,
    PROFILE_RETURN,
    REINJECT_PARAMS,
    REINJECT_RETURN,
    signature,
)

ADVANCE = signature(ADVANCE_PARAMS, ADVANCE_RETURN)
REINJECT = signature(REINJECT_PARAMS, REINJECT_RETURN)
PROFILE = signature(PROFILE_PARAMS, PROFILE_RETURN)
ADVANCE_BATCH = signature(ADVANCE_BATCH_PARAMS, ADVANCE_RETURN)
FAILURE_PREFIX = "hsrdyna-build-failure: "  # the same as backend.BUILD_FAILURE_PREFIX


#: the kernel sources (modules of this package), each after the ones it imports
SOURCES = (
    "profile",
    "chains",
    "banded",
    "columns",
    "newton",
    "contact",
    "record",
    "predictor",
    "step",
    "lanes",
    "batch",
)


def _private_copy(name: str) -> types.ModuleType:
    """A private copy of kernel source ``name``, with numba's on-disk JIT cache off (its
    entries would name this stand-alone module and break the package's own JIT cache),
    registered under the module's own name so that the sources after it import this copy."""
    source = Path(__file__).with_name(f"{name}.py")
    module = types.ModuleType(f"hsrdyna.kernels.{name}")
    module.__file__ = str(source)
    code = source.read_text().replace("@njit(cache=True", "@njit(cache=False")
    sys.modules[module.__name__] = module
    exec(compile(code, str(source), "exec"), module.__dict__)  # noqa: S102 - our own source
    return module


def build(output: Path, kind: str) -> None:
    """Compile the kernel ``kind`` (``"single"`` or ``"batch"``) into the extension module
    file ``output``."""
    if kind not in ("single", "batch"):
        raise ValueError(f"kind = {kind!r}: must be single or batch")
    if kind == "batch":  # the lane loops need LLVM's SLP vectoriser (hsrdyna.kernels.lanes);
        # numba reads its configuration when it is first imported, below
        os.environ["NUMBA_SLP_VECTORIZE"] = "1"
    # numba's deprecation warning for pycc is expected (docs/kernel.md: the JIT fallback)
    warnings.simplefilter("ignore")
    import llvmlite.binding as llvm

    try:
        from numba.pycc import CC
    except ImportError as exc:
        raise RuntimeError(
            f"numba.pycc cannot be imported ({exc}); it needs setuptools: "
            "python -m pip install setuptools"
        ) from exc

    batch_only = ("lanes", "batch")
    copies = {
        name: _private_copy(name) for name in SOURCES if kind == "batch" or name not in batch_only
    }
    name = "_hsrdyna_kernels" if kind == "single" else "_hsrdyna_batch"
    with tempfile.TemporaryDirectory(dir=output.parent) as tmp:
        cc = CC(name)
        cc.output_dir = tmp
        cc.target_cpu = llvm.get_host_cpu_name()
        cc.verbose = False
        if kind == "single":
            cc.export("advance", ADVANCE)(copies["step"].advance.py_func)
            cc.export("reinject", REINJECT)(copies["step"].reinject.py_func)
            cc.export("hermite_profile", PROFILE)(copies["profile"].hermite_profile.py_func)
        else:
            cc.export("advance_batch", ADVANCE_BATCH)(copies["batch"].advance_batch.py_func)
        cc.compile()
        (built,) = Path(tmp).glob(f"{name}*")
        os.replace(built, output)


def main(argv: list[str]) -> int:
    """Build, and on failure print the one-line reason; the exit status says which."""
    try:
        build(Path(argv[0]), argv[1])
    except Exception as exc:  # the caller falls back to the JIT and reports this line
        import traceback

        traceback.print_exc()
        why = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        print(f"{FAILURE_PREFIX}{type(exc).__name__}: {why}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
