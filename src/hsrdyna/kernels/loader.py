"""Which compiled kernel runs the time stepping, and the array layouts it expects.

The kernels have one source, :mod:`hsrdyna.kernels.step` (numba), whose packed-array interface is
defined in :mod:`hsrdyna.kernels.abi`. They run

* **ahead of time** (default): compiled once per machine with ``numba.pycc`` into an
  extension module in the user's cache folder (``HSRDYNA_CACHE_DIR`` if set, else
  ``platformdirs.user_cache_dir("hsrdyna")``, e.g. ``~/.cache/hsrdyna`` on Linux), then loaded
  without importing numba. The first run on a machine builds it (about 80 s on 2 cores, in
  subprocesses; docs/kernel.md); a changed kernel source or interface, numba, Python or CPU
  gets a build of its own. This
  keeps numba's compiler and JIT (≈ 115 MB) out of every process that only runs cases;
* **just in time** (fallback, or ``HSRDYNA_KERNEL=jit``): numba's JIT with its on-disk cache
  (in a folder of the cache folder named for the same build tag, :func:`use_keyed_jit_cache`),
  used when the ahead-of-time build is not possible (no C compiler, no setuptools, a
  read-only cache folder); one line on stderr says why.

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

from hsrdyna.kernels.abi import NON_FINITE, NOT_CONVERGED, OK, OUT_OF_MESH

__all__ = [
    "OK",
    "NOT_CONVERGED",
    "OUT_OF_MESH",
    "NON_FINITE",
    "Kernels",
    "BatchKernels",
    "load_kernels",
    "load_batch_kernels",
    "build_all",
    "prepare_kernels",
    "aot_path",
    "cache_dir",
    "build_aot",
    "KernelBuildError",
    "jit_cache_dir",
    "use_keyed_jit_cache",
]

#: every file the compiled modules depend on: all the modules of this package (the kernel
#: sources, their interface, this loader and the build); one build tag hashes them all
KERNEL_FILES = tuple(sorted(Path(__file__).parent.glob("*.py")))
AOT_MODULE = "_hsrdyna_kernels"
#: the two ahead-of-time modules: the one-at-a-time kernel and the batched one (built in
#: parallel, each from the same sources)
AOT_MODULES = {"single": AOT_MODULE, "batch": "_hsrdyna_batch"}


@dataclass(frozen=True)
class Kernels:
    """The compiled entry points and how they were built (``"aot"`` or ``"jit"``)."""

    advance: object
    reinject: object
    kind: str
    #: the random profile's evaluation (:mod:`hsrdyna.kernels.profile`)
    hermite_profile: object = None


@dataclass(frozen=True)
class BatchKernels:
    """The batched kernel's entry point (:mod:`hsrdyna.kernels.batch`) and its build."""

    advance_batch: object
    kind: str


def _cpu_signature() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith(("flags", "Features")):
                return line
    except OSError:
        pass
    return platform.processor()


def _build_tag() -> str:
    h = hashlib.sha256()
    for file in KERNEL_FILES:
        h.update(file.read_bytes())
    for part in (
        importlib.metadata.version("numba"),
        sys.version,
        platform.machine(),
        _cpu_signature(),
    ):
        h.update(part.encode())
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    """Folder of the ahead-of-time builds: ``HSRDYNA_CACHE_DIR``, else the user's cache folder
    (``platformdirs.user_cache_dir("hsrdyna")``), never the installed package."""
    env = os.environ.get("HSRDYNA_CACHE_DIR")
    if env:
        return Path(env)
    import platformdirs

    return Path(platformdirs.user_cache_dir("hsrdyna", appauthor=False))


def aot_path(kind: str = "single") -> Path:
    """Where the ahead-of-time build of module ``kind`` (``"single"``: the one-at-a-time
    kernel, ``"batch"``: the batched one) for this source, numba, Python and CPU lives."""
    suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
    return cache_dir() / f"{AOT_MODULES[kind]}-{_build_tag()}{suffix}"


def jit_cache_dir() -> Path:
    """Where numba's JIT keeps its on-disk cache of the kernels: a folder of the cache folder
    named for the same build tag as the ahead-of-time modules (every file of this package,
    numba, Python and the CPU)."""
    return cache_dir() / f"jit-{_build_tag()}"


def use_keyed_jit_cache() -> None:
    """Point numba's on-disk JIT cache at :func:`jit_cache_dir` (unless ``NUMBA_CACHE_DIR``
    is set), before the kernel sources are compiled.

    numba checks a cached function against its own source file only, not against the files
    of the functions it calls: after a change of ``chains.py`` alone, the cached
    ``banded.band_solve`` would still hold the old solve. A folder per build tag cannot hold
    such a stale entry. Call it before the first import of a kernel source (numba reads
    ``NUMBA_CACHE_DIR`` when it is imported; if it already is, its configuration is set,
    which holds for the functions decorated after it)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    folder = str(jit_cache_dir())
    os.environ["NUMBA_CACHE_DIR"] = folder
    if "numba" in sys.modules:
        from numba.core import config

        config.CACHE_DIR = folder


class KernelBuildError(RuntimeError):
    """The ahead-of-time build failed; the message is one line saying why."""


#: prefix of the one line in which the build subprocess states why it failed
BUILD_FAILURE_PREFIX = "hsrdyna-build-failure: "


def _start_build(path: Path, kind: str) -> subprocess.Popen:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise KernelBuildError(f"cannot create the cache folder {path.parent} ({exc})") from exc
    env = dict(os.environ)
    if kind == "batch":  # the lane kernel's loops need LLVM's SLP vectoriser (kernels.lanes)
        env["NUMBA_SLP_VECTORIZE"] = "1"
    return subprocess.Popen(
        [sys.executable, "-m", "hsrdyna.kernels.build", str(path), kind],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _finish_build(proc: subprocess.Popen, path: Path) -> None:
    try:
        _, stderr = proc.communicate(timeout=900)
    except subprocess.TimeoutExpired as exc:
        proc.kill()
        raise KernelBuildError("the kernel build took more than 900 s") from exc
    if proc.returncode != 0 or not path.is_file():
        reasons = [
            line[len(BUILD_FAILURE_PREFIX) :]
            for line in stderr.splitlines()
            if line.startswith(BUILD_FAILURE_PREFIX)
        ]
        tail = stderr.strip().splitlines()[-1:] or [f"exit status {proc.returncode}"]
        raise KernelBuildError((reasons or tail)[-1])


def build_aot(path: Path, kind: str = "single") -> None:
    """Build the ahead-of-time kernel module ``kind`` into ``path`` in a subprocess.

    Raises
    ------
    KernelBuildError
        With one line saying why (no setuptools, no C compiler, a read-only cache folder...).
    """
    build_all({kind: path})


def build_all(paths: dict[str, Path]) -> None:
    """Build the ahead-of-time modules ``{kind: path}`` at the same time, one subprocess
    each (the two modules take about the same time: on two cores the build costs the time
    of one)."""
    print(
        "hsrdyna: compiling the time-stepping kernels for this machine "
        "(once, about 80 s on 2 cores)",
        file=sys.stderr,
    )
    procs = {kind: _start_build(path, kind) for kind, path in paths.items()}
    errors = []
    for kind, proc in procs.items():
        try:
            _finish_build(proc, paths[kind])
        except KernelBuildError as exc:
            errors.append(exc)
    if errors:
        raise errors[0]


def _load_aot(path: Path, name: str = AOT_MODULE) -> ModuleType:
    loader = importlib.machinery.ExtensionFileLoader(name, str(path))
    spec = importlib.util.spec_from_file_location(name, str(path), loader=loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def prepare_kernels() -> None:
    """Build the ahead-of-time kernels now if they are missing (without loading them).

    The study calls this once before its jobs start (Snakefile ``onstart``), so that parallel
    jobs do not each build them; the two modules build in parallel. Does nothing with
    ``HSRDYNA_KERNEL=jit``; a failed build is left for :func:`load_kernels` to report and
    fall back from.
    """
    if os.environ.get("HSRDYNA_KERNEL", "auto") == "jit":
        return
    missing = {k: aot_path(k) for k in AOT_MODULES if not aot_path(k).is_file()}
    if missing:
        try:
            build_all(missing)
        except Exception as exc:  # load_kernels falls back to the JIT and says so
            print(_fallback_message(exc), file=sys.stderr)


def _fallback_message(exc: BaseException) -> str:
    why = str(exc).strip().replace("\n", " ") or type(exc).__name__
    return (
        f"hsrdyna: the ahead-of-time kernel build is not available ({why}); using numba's JIT "
        "kernels instead (same results; slower start, more memory)"
    )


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
                build_aot(path)
            module = _load_aot(path)
            return Kernels(module.advance, module.reinject, "aot", module.hermite_profile)
        except Exception as exc:
            if mode == "aot":
                raise
            print(_fallback_message(exc), file=sys.stderr)
    use_keyed_jit_cache()
    from hsrdyna.kernels import profile
    from hsrdyna.kernels import step as kernels

    return Kernels(kernels.advance, kernels.reinject, "jit", profile.hermite_profile)


@cache
def load_batch_kernels() -> BatchKernels:
    """The batched kernel this process runs (:func:`load_kernels`'s choice and fallback)."""
    mode = os.environ.get("HSRDYNA_KERNEL", "auto")
    if mode not in ("auto", "aot", "jit"):
        raise ValueError(f"HSRDYNA_KERNEL = {mode!r}: must be auto, aot or jit")
    if mode != "jit":
        try:
            path = aot_path("batch")
            if not path.is_file():
                build_aot(path, "batch")
            module = _load_aot(path, AOT_MODULES["batch"])
            return BatchKernels(module.advance_batch, "aot")
        except Exception as exc:
            if mode == "aot":
                raise
            print(_fallback_message(exc), file=sys.stderr)
    use_keyed_jit_cache()
    from hsrdyna.kernels import batch as kernels_batch

    # without LLVM's SLP vectoriser (numba's default) the lane loops run scalar and slower
    # than the case-by-case path: do not make the JIT compile them at all
    if os.environ.get("NUMBA_SLP_VECTORIZE", "0") in ("", "0"):
        return BatchKernels(kernels_batch.advance_cases, "jit")
    return BatchKernels(kernels_batch.advance_batch, "jit")
