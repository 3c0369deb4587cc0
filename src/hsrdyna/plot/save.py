"""The one figure saver of the package: every figure file (the study's, the verification
report's, the command line's) is written here."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from hsrdyna.fileio import atomic_write

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["save_figure"]

#: metadata left out so that the same data give the same files (no dates, no versions)
_METADATA = {"pdf": {"CreationDate": None, "Producer": None}, "png": {"Software": None}}


def save_figure(fig: Figure, paths: Sequence[str | Path], dpi: int = 150) -> list[Path]:
    """Write ``fig`` to each path (format from the suffix, e.g. ``.png``, ``.pdf``).

    Raster formats at ``dpi`` (default 150). No creation dates or software versions in the
    metadata, so the same data give the same files. Each file is written atomically
    (:func:`hsrdyna.fileio.atomic_write`). Returns the paths written.
    """
    written = []
    for path in map(Path, paths):
        fmt = path.suffix.lstrip(".").lower()

        def write(tmp: Path, fmt: str = fmt) -> None:
            fig.savefig(tmp, format=fmt, dpi=dpi, metadata=_METADATA.get(fmt))

        written.append(atomic_write(path, write))
    return written
