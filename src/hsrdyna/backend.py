"""Which compiled kernel runs the time stepping, and the array layouts it expects.

The kernels have one source, :mod:`hsrdyna.kernels` (numba). They run

* **ahead of time** (default): compiled once per machine with ``numba.pycc`` into an
  extension module in a cache folder (``HSRDYNA_CACHE_DIR``, else the package's
  ``__pycache__``, else ``~/.cache/hsrdyna``), then loaded without importing numba. The first
  run on a machine builds it (about 20 s, in a subprocess); a changed kernel source, numba,
  Python or CPU gets a build of its own. This keeps numba's compiler and JIT (≈ 115 MB) out of
  every process that only runs cases;
* **just in time** (fallback, or ``HSRDYNA_KERNEL=jit``): numba's JIT with its on-disk cache,
  used when the ahead-of-time build is not possible.

Both are the same code; the tests check that they give bitwise identical results.
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.metadata
import importlib.util
import os
import platform
import subprocess
import sys
import sysconfig
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import ModuleType

import numpy as np

__all__ = [
    "OK",
    "NOT_CONVERGED",
    "OUT_OF_MESH",
    "Kernels",
    "load_kernels",
    "prepare_kernels",
    "scaled_factor",
    "band_diagonals",
    "aot_path",
]

# status codes of advance() (kernels.py holds the same numbers; a test checks)
OK = 0
NOT_CONVERGED = 1
OUT_OF_MESH = 2

KERNEL_SOURCE = Path(__file__).with_name("kernels.py")
AOT_MODULE = "_hsrdyna_kernels"


@dataclass(frozen=True)
class Kernels:
    """The compiled entry points and how they were built (``"aot"`` or ``"jit"``)."""

    advance: object
    reinject: object
    kind: str


def scaled_factor(cb: np.ndarray) -> np.ndarray:
    """Pack an upper banded Cholesky factor (bandwidth 3, ``A = Uᵀ U``) for the kernel's solve.

    Row ``j`` of the result holds ``1 / U[j, j]``, the forward coefficients
    ``U[j-k, j] / U[j, j]`` (k = 1..3) and the backward ones ``U[j, j+k] / U[j, j]``. Dividing by
    the diagonal once here leaves one multiply-add on the critical path of each row, and one
    cache line holds all a row needs.
    """
    n = cb.shape[1]
    inv = 1.0 / cb[3]
    fac = np.zeros((n, 7))
    fac[:, 0] = inv
    for k in range(1, 4):
        fac[k:, k] = cb[3 - k, k:] * inv[k:]
        fac[: n - k, 3 + k] = cb[3 - k, k:] * inv[: n - k]
    return fac


def band_diagonals(ab: np.ndarray) -> np.ndarray:
    """Symmetric upper-banded storage (4, n) -> the 7 diagonals (7, n) with
    ``D[3 + d, i] = A[i, i + d]`` (zero outside the matrix), the kernel's predictor layout."""
    n = ab.shape[1]
    D = np.zeros((7, n))
    D[3] = ab[3]
    for d in range(1, 4):
        D[3 + d, : n - d] = ab[3 - d, d:]
        D[3 - d, d:] = ab[3 - d, d:]
    return D


def _cpu_signature() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith(("flags", "Features")):
                return line
    except OSError:
        pass
    return platform.processor()


def _build_tag() -> str:
    h = hashlib.sha256(KERNEL_SOURCE.read_bytes())
    for part in (
        importlib.metadata.version("numba"),
        sys.version,
        platform.machine(),
        _cpu_signature(),
    ):
        h.update(part.encode())
    return h.hexdigest()[:16]


def _cache_dir() -> Path:
    env = os.environ.get("HSRDYNA_CACHE_DIR")
    if env:
        return Path(env)
    here = Path(__file__).with_name("__pycache__")
    if os.access(here if here.exists() else here.parent, os.W_OK):
        return here
    return Path.home() / ".cache" / "hsrdyna"


def aot_path() -> Path:
    """Where the ahead-of-time build for this source, numba, Python and CPU lives."""
    suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
    return _cache_dir() / f"{AOT_MODULE}-{_build_tag()}{suffix}"


def _build_aot(path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    print(
        "hsrdyna: compiling the time-stepping kernel for this machine (once, about 15 s)",
        file=sys.stderr,
    )
    proc = subprocess.run(
        [sys.executable, "-m", "hsrdyna._aot_build", str(KERNEL_SOURCE), str(path)],
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    if proc.returncode != 0 or not path.is_file():
        raise RuntimeError(f"ahead-of-time kernel build failed:\n{proc.stderr[-3000:]}")


def _load_aot(path: Path) -> ModuleType:
    loader = importlib.machinery.ExtensionFileLoader(AOT_MODULE, str(path))
    spec = importlib.util.spec_from_file_location(AOT_MODULE, str(path), loader=loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def prepare_kernels() -> None:
    """Build the ahead-of-time kernels now if they are missing (without loading them).

    The study calls this once before its jobs start (Snakefile ``onstart``), so that parallel
    jobs do not each build them. Does nothing with ``HSRDYNA_KERNEL=jit``; a failed build is
    left for :func:`load_kernels` to report and fall back from.
    """
    if os.environ.get("HSRDYNA_KERNEL", "auto") == "jit":
        return
    path = aot_path()
    if not path.is_file():
        try:
            _build_aot(path)
        except Exception as exc:  # load_kernels falls back to the JIT and says so
            print(f"hsrdyna: {exc}", file=sys.stderr)


@cache
def load_kernels() -> Kernels:
    """The kernels this process runs (built ahead of time when possible; see the module doc).

    ``HSRDYNA_KERNEL=aot`` makes a failed ahead-of-time build an error, ``jit`` skips it.
    """
    mode = os.environ.get("HSRDYNA_KERNEL", "auto")
    if mode not in ("auto", "aot", "jit"):
        raise ValueError(f"HSRDYNA_KERNEL = {mode!r}: must be auto, aot or jit")
    if mode != "jit":
        try:
            path = aot_path()
            if not path.is_file():
                _build_aot(path)
            module = _load_aot(path)
            return Kernels(module.advance, module.reinject, "aot")
        except Exception as exc:
            if mode == "aot":
                raise
            print(f"hsrdyna: using numba's JIT kernels ({exc})", file=sys.stderr)
    from . import kernels

    return Kernels(kernels.advance, kernels.reinject, "jit")
