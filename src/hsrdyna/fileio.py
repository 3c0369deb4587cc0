"""Writing result files safely: atomic replacement and output paths checked before a run.

Every file hsrdyna writes goes through :func:`atomic_write`: the content is written to a
temporary file in the destination folder (``.NAME.XXXX.tmp``) and renamed over the destination,
so a reader never sees a half-written file and a killed writer leaves at most a temporary file,
which :func:`remove_stale_temporaries` clears on the next run.
"""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Callable, Iterable
from functools import lru_cache
from pathlib import Path

__all__ = [
    "atomic_write",
    "cache_root",
    "check_output_path",
    "check_not_an_input",
    "OutputWriteError",
    "remove_stale_temporaries",
    "TMP_SUFFIX",
]

TMP_SUFFIX = ".tmp"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_output_path(path: str | os.PathLike, what: str = "output file") -> Path:
    """Refuse, before any work is done, an output path that cannot be written.

    Refused: an empty name, an existing directory, an existing non-regular file (a device, a
    FIFO: only regular files are replaced), a parent that is a file, a parent folder that is not
    writable. A missing parent folder is fine if it can be created.

    Parameters
    ----------
    path : str or PathLike
        The destination.
    what : str
        How to name it in the message (e.g. ``"--output"``).

    Returns
    -------
    Path

    Raises
    ------
    hsrdyna.ConfigError
        Naming the path and what is wrong with it.
    """
    from hsrdyna.errors import ConfigError

    if path is None or str(path).strip() == "":
        raise ConfigError(f"{what}: the file name is empty")
    p = Path(path)
    if p.exists() or p.is_symlink():
        try:
            mode = p.stat().st_mode
        except OSError as exc:
            raise ConfigError(f"{what} {p}: cannot be examined ({exc.strerror})") from None
        if stat.S_ISDIR(mode):
            raise ConfigError(f"{what} {p}: is a directory; give a file name")
        if not stat.S_ISREG(mode):
            raise ConfigError(
                f"{what} {p}: exists and is not a regular file; refusing to replace it"
            )
    parent = p.parent if str(p.parent) else Path(".")
    probe = parent
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if probe.exists() and not probe.is_dir():
        raise ConfigError(f"{what} {p}: {probe} is not a directory")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise ConfigError(f"{what} {p}: the folder {probe} is not writable")
    kernel = _pseudo_filesystem(probe)
    if kernel is not None:
        raise ConfigError(
            f"{what} {p}: {kernel} is the kernel's own file system, not a place for result "
            "files; give a path on a disk"
        )
    if probe.is_dir():
        reason = _cannot_create_in(str(probe.resolve()))
        if reason is not None:
            raise ConfigError(f"{what} {p}: no file can be created in {probe} ({reason})")
    return p


@lru_cache(maxsize=256)
def _cannot_create_in(folder: str) -> str | None:
    """Why no file can be created in ``folder`` (None: it can): what ``os.access`` cannot
    tell, a read-only or pseudo file system. A probe file, removed at once; once per folder."""
    try:
        fd, name = tempfile.mkstemp(prefix=".hsrdyna-probe.", suffix=TMP_SUFFIX, dir=folder)
    except OSError as exc:
        return exc.strerror or str(exc)
    os.close(fd)
    os.unlink(name)
    return None


#: Mount points of the kernel's pseudo file systems: files there are not result files.
_PSEUDO_ROOTS = ("/proc", "/sys", "/dev")


def _pseudo_filesystem(folder: Path) -> str | None:
    """The pseudo file system (``/proc``, ``/sys``, ``/dev``) ``folder`` lies in, or None."""
    try:
        real = folder.resolve()
    except OSError:
        return None
    for root in _PSEUDO_ROOTS:
        if real == Path(root) or Path(root) in real.parents:
            return root
    return None


def check_not_an_input(
    path: Path | None, inputs: Iterable[str | os.PathLike | None], what: str = "output file"
) -> None:
    """Refuse an output path that is one of the run's input files (a config file, a
    measured profile): writing the result there would destroy the input.

    Raises
    ------
    hsrdyna.ConfigError
        Naming the output option and the input it would overwrite.
    """
    from hsrdyna.errors import ConfigError

    if path is None or not path.exists():
        return
    for item in inputs:
        if item is None or str(item) == "":
            continue
        try:
            same = Path(item).exists() and os.path.samefile(path, item)
        except OSError:
            same = False
        if same:
            raise ConfigError(
                f"{what} {path}: is the input file {item} of this run; writing the result "
                "there would destroy it; give another file name"
            )


class OutputWriteError(OSError):
    """Writing a result file failed (a full disk, a vanished folder); nothing was left at the
    destination. The message names the file and the reason in one line."""


def cache_root() -> Path:
    """hsrdyna's cache folder: ``HSRDYNA_CACHE_DIR`` if set, else the user's cache folder
    (``platformdirs.user_cache_dir("hsrdyna")``), as for the kernels' builds
    (:func:`hsrdyna.kernels.loader.cache_dir`)."""
    env = os.environ.get("HSRDYNA_CACHE_DIR")
    if env:
        return Path(env)
    import platformdirs

    return Path(platformdirs.user_cache_dir("hsrdyna", appauthor=False))


def atomic_write(path: str | os.PathLike, write: Callable[[Path], object]) -> Path:
    """Write a file atomically: ``write(tmp)`` fills a temporary file, which then replaces
    ``path`` (permissions as for a new file under the current umask).

    An exception while writing leaves ``path`` as it was and removes the temporary file.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TMP_SUFFIX, dir=path.parent)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise OutputWriteError(f"could not write {path}: {reason}; no file was left there") from exc
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, OutputWriteError):
            raise
        reason = exc.strerror or str(exc) or type(exc).__name__
        raise OutputWriteError(f"could not write {path}: {reason}; no file was left there") from exc
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def remove_stale_temporaries(folder: str | os.PathLike) -> list[Path]:
    """Remove the temporary files that killed writers left below ``folder``; returns them.

    Only names of the form ``.NAME.XXXX.tmp`` made by :func:`atomic_write` are touched. Call it
    when no writer is running in that folder (at the start of a study step).
    """
    removed = []
    root = Path(folder)
    if not root.is_dir():
        return removed
    for p in root.rglob(f".*{TMP_SUFFIX}"):
        if p.is_file() and p.name.count(".") >= 3:
            p.unlink(missing_ok=True)
            removed.append(p)
    return removed
