"""The study table's values of the case files a solver job wrote, kept beside them.

The table step (:func:`hsrdyna.study.table.make_table`) needs, of every case file, its DAF,
extreme contact forces, static loads, contact loss and wheels, its case attributes and its
``config`` text (the membership check). Opening 496 files for that takes most of the step
(about 2 ms a file). The solver job has all of it in memory when it writes each file, so it
also writes those values, for all the files it wrote, into one small file of its own
(:func:`write_rows`): ``.table_rows/<name>.npz`` in the study's ``cases`` folder, atomically.

A record stands for a case file only while that file is the one it was written with: it
carries the file's device, inode, size, modification and change times (nanoseconds) as the
job saw them right after the file's atomic rename. :func:`read_rows` returns the records whose
file still has all five; a rewritten, replaced, touched or deleted file no longer matches and
is read from the file itself, as before. Records are only a shortcut: the values are those
the file holds (the writer stores them unchanged), and a missing or damaged rows file costs
time, not correctness.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from hsrdyna.fileio import atomic_write

__all__ = ["ROWS_FOLDER", "TABLE_VARIABLES", "file_key", "read_rows", "record", "write_rows"]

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
    """What identifies a file's present content: device, inode, size, modification and
    change time [ns] (None: no such file)."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)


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


def write_rows(records: Sequence[Record]) -> list[Path]:
    """Write the records of the case files a job wrote, one rows file per ``cases`` folder,
    named by the files' paths (a rerun of the same job replaces it). Returns the rows files
    written; a folder that cannot be written is skipped (the table then reads those case
    files)."""
    groups: dict[Path, list[Record]] = {}
    for rec in records:
        groups.setdefault(cases_folder(rec[0]), []).append(rec)
    written = []
    for folder, items in groups.items():
        name = hashlib.sha256("\n".join(os.path.abspath(r[0]) for r in items).encode()).hexdigest()[
            :20
        ]
        path = folder / ROWS_FOLDER / f"{name}.npz"
        arrays = _pack(items)
        try:
            atomic_write(path, lambda tmp, arrays=arrays: _save(tmp, arrays))
        except OSError:
            continue
        written.append(path)
    return written


def _save(tmp: Path, arrays: dict[str, np.ndarray]) -> None:
    with open(tmp, "wb") as fh:
        np.savez(fh, **arrays)


def _pack(items: list[Record]) -> dict[str, np.ndarray]:
    texts: dict[str, int] = {}
    sizes = [r[2]["wheel"].size for r in items]
    return {
        "format": np.array(_FORMAT),
        "key": np.array([r[1] for r in items], dtype=np.int64),
        "offsets": np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64),
        **{
            name: np.concatenate([r[2][name].reshape(-1) for r in items])
            for name in TABLE_VARIABLES
        },
        "axes": np.array([[r[3].get(a, np.nan) for a in _AXES] for r in items], dtype=np.float64),
        "text_index": np.array([texts.setdefault(r[4], len(texts)) for r in items]),
        "texts": np.array(list(texts), dtype=str),
    }


def read_rows(paths: Iterable[str | Path]) -> dict[str, tuple[dict, dict, str]]:
    """The records of those case files whose record still stands for them: path (as given)
    -> (values of :data:`TABLE_VARIABLES`, case attributes, config text), the tuple
    :func:`hsrdyna.study.table._read_variables` returns. A file with no matching record is
    left out (read it)."""
    paths = [str(p) for p in paths]
    keys = {p: file_key(p) for p in paths}
    folders = {cases_folder(Path(p)) for p in paths}
    found: dict[tuple[int, ...], tuple[dict, dict, str]] = {}
    wanted = {k for k in keys.values() if k is not None}
    for folder in folders:
        for rows_file in sorted((folder / ROWS_FOLDER).glob("*.npz")):
            try:
                found.update(_unpack(rows_file, wanted))
            except Exception:  # noqa: BLE001 - a damaged rows file: read the case files
                continue
    return {p: found[k] for p, k in keys.items() if k is not None and k in found}


def _unpack(path: Path, wanted: set) -> dict[tuple[int, ...], tuple[dict, dict, str]]:
    out = {}
    with np.load(path, allow_pickle=False) as npz:
        if int(npz["format"]) != _FORMAT:
            return out
        keys = [tuple(int(v) for v in row) for row in npz["key"]]
        if not wanted.intersection(keys):
            return out
        offsets = npz["offsets"]
        columns = {name: npz[name] for name in TABLE_VARIABLES}
        axes = npz["axes"]
        texts = [str(t) for t in npz["texts"]]
        text_index = npz["text_index"]
        for i, key in enumerate(keys):
            if key not in wanted:
                continue
            lo, hi = int(offsets[i]), int(offsets[i + 1])
            values = {name: col[lo:hi].copy() for name, col in columns.items()}
            attrs = {a: axes[i, j] for j, a in enumerate(_AXES) if not np.isnan(axes[i, j])}
            out[key] = (values, attrs, texts[int(text_index[i])])
    return out
