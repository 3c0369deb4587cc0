"""The study table's values of the case files a solver job wrote, kept beside them.

The table step (:func:`hsrdyna.study.table.make_table`) needs, of every case file, its DAF,
extreme contact forces, static loads, contact loss and wheels, its case attributes and its
``config`` text (the membership check). Opening 496 files for that takes most of the step
(about 2 ms a file). The solver job has all of it in memory when it writes each file, so it
also writes those values, for all the files it wrote, into one small file of its own
(:func:`write_rows`), after the last case file: ``.table_rows/<name>.npz`` in the study's
``cases`` folder (:func:`rows_file`), atomically. In the workflow it is the solver job's last
declared output, so that Snakemake, which touches every output of a finished job in their
order, leaves it newer than the job's case files.

A record stands for a case file only while that file is the one it was written with: the
same device, inode and size as right after the file's atomic rename, and not modified since
the rows file was written (the case file's modification time not after the rows file's).
A rewritten, replaced, touched or copied file fails that and is read from the file itself, as
before. Records are only a shortcut: the values are those the file holds (the writer stores
them unchanged), and a missing or damaged rows file costs time, not correctness.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from hsrdyna.fileio import atomic_write

__all__ = [
    "ROWS_FOLDER",
    "TABLE_VARIABLES",
    "file_key",
    "read_rows",
    "record",
    "rows_file",
    "write_rows",
]

#: folder of the rows files, in the study's ``cases`` folder
ROWS_FOLDER = ".table_rows"
#: the case file variables the table reads (per wheel), and the wheel coordinate
TABLE_VARIABLES = (
    "daf",
    "max_contact_force",
    "min_contact_force",
    "static_wheel_load",
    "contact_loss",
    "wheel",
)
#: the case attributes the table checks against the file's path
_AXES = ("speed_kmh", "wavelength_m", "amplitude_mm")
_FORMAT = 1

#: one case file's record: its path, :func:`file_key` right after it was written, values of
#: TABLE_VARIABLES, case attributes, config text
Record = tuple[Path, tuple[int, ...], dict[str, np.ndarray], dict[str, float], str]


def file_key(path: str | Path) -> tuple[int, ...] | None:
    """Which file a path names: device, inode and size (None: no such file)."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_dev, st.st_ino, st.st_size)


def rows_file(paths: Sequence[str | Path]) -> Path:
    """The rows file of a job that writes the case files ``paths``: in the ``cases`` folder
    of the first, named by all of them (a rerun of the same job replaces it)."""
    name = hashlib.sha256("\n".join(os.path.abspath(p) for p in paths).encode()).hexdigest()
    return cases_folder(Path(paths[0])) / ROWS_FOLDER / f"{name[:20]}.npz"


def cases_folder(path: Path) -> Path:
    """The ``cases`` folder above a case file (its parent if there is none)."""
    for parent in path.parents:
        if parent.name == "cases":
            return parent
    return path.parent


def record(
    path: str | Path, values: dict[str, np.ndarray], attrs: dict, config_text: str
) -> Record | None:
    """The record of a case file just written (None: it cannot be stat'ed)."""
    key = file_key(path)
    if key is None:
        return None
    return (
        Path(path),
        key,
        {name: np.asarray(values[name]) for name in TABLE_VARIABLES},
        {a: float(attrs[a]) for a in _AXES if attrs.get(a) is not None},
        config_text,
    )


def write_rows(records: Sequence[Record], path: str | Path) -> Path | None:
    """Write the records of the case files a job wrote to the rows file ``path``
    (:func:`rows_file`), atomically, after the last case file; no records: an empty rows
    file. Returns the file, or None when it cannot be written (the table then reads those
    case files)."""
    arrays = _pack(list(records))
    try:
        return atomic_write(path, lambda tmp: _save(tmp, arrays))
    except OSError:
        return None


def _save(tmp: Path, arrays: dict[str, np.ndarray]) -> None:
    with open(tmp, "wb") as fh:
        np.savez(fh, **arrays)


def _pack(items: list[Record]) -> dict[str, np.ndarray]:
    texts: dict[str, int] = {}
    sizes = [r[2]["wheel"].size for r in items]
    return {
        "format": np.array(_FORMAT),
        "path": np.array([os.path.abspath(r[0]) for r in items], dtype=str),
        "key": np.array([r[1] for r in items], dtype=np.int64).reshape(-1, 3),
        "offsets": np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64),
        **{
            name: np.concatenate([r[2][name].reshape(-1) for r in items]) if items else np.zeros(0)
            for name in TABLE_VARIABLES
        },
        "axes": np.array([[r[3].get(a, np.nan) for a in _AXES] for r in items], dtype=np.float64),
        "text_index": np.array([texts.setdefault(r[4], len(texts)) for r in items]),
        "texts": np.array(list(texts), dtype=str),
    }


def read_rows(paths: Iterable[str | Path]) -> dict[str, tuple[dict, dict, str]]:
    """The records of those case files whose record still stands for them: path (as given)
    -> (values of :data:`TABLE_VARIABLES`, case attributes, config text), the tuple
    :func:`hsrdyna.study.table._read_variables` returns. A file with no such record is left
    out (read it). Of two records that stand for a file, the newer rows file's."""
    files: dict[str, tuple[str, tuple[int, ...], int]] = {}  # absolute path -> given, key, mtime
    for p in paths:
        try:
            st = os.stat(p)
        except OSError:
            continue
        files[os.path.abspath(p)] = (str(p), (st.st_dev, st.st_ino, st.st_size), st.st_mtime_ns)
    found: dict[str, tuple[int, tuple]] = {}
    for folder in {cases_folder(Path(p)) for p, _, _ in files.values()}:
        for rows in (folder / ROWS_FOLDER).glob("*.npz"):
            try:
                written = os.stat(rows).st_mtime_ns
                for path, value in _unpack(rows, files, written).items():
                    if path not in found or found[path][0] < written:
                        found[path] = (written, value)
            except Exception:  # noqa: BLE001 - a damaged rows file: read the case files
                continue
    return {files[path][0]: value for path, (_, value) in found.items()}


def _unpack(rows: Path, files: dict, written: int) -> dict[str, tuple[dict, dict, str]]:
    """The records of one rows file that stand for their file (``files``: absolute path ->
    (path as given, key, modification time [ns]); ``written``: the rows file's)."""
    out = {}
    with np.load(rows, allow_pickle=False) as npz:
        if int(npz["format"]) != _FORMAT:
            return out
        stand = []
        for i, (path, key) in enumerate(zip(npz["path"], npz["key"], strict=True)):
            now = files.get(str(path))
            if now is not None and now[1] == tuple(int(v) for v in key) and now[2] <= written:
                stand.append((i, str(path)))
        if not stand:
            return out
        offsets = npz["offsets"]
        columns = {name: npz[name] for name in TABLE_VARIABLES}
        axes = npz["axes"]
        texts = [str(t) for t in npz["texts"]]
        text_index = npz["text_index"]
        for i, path in stand:
            lo, hi = int(offsets[i]), int(offsets[i + 1])
            values = {name: col[lo:hi].copy() for name, col in columns.items()}
            attrs = {a: axes[i, j] for j, a in enumerate(_AXES) if not np.isnan(axes[i, j])}
            out[path] = (values, attrs, texts[int(text_index[i])])
    return out
