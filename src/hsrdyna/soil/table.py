"""Green's-function tables computed once per soil and grid, cached on disk.

The cache directory is ``$HSRDYNA_CACHE_DIR/soil`` when the environment variable is set, else
``platformdirs.user_cache_dir("hsrdyna")/soil``. A table is one ``.npz`` file named by a SHA-256
hash of the soil values, the distance and frequency grids, the quadrature options and a format
version; it is written to a temporary file in the same directory and moved into place with
``os.replace`` (atomic: concurrent studies never read a half-written file).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hsrdyna.soil.green import GreenOptions, surface_green
from hsrdyna.soil.layers import Soil

__all__ = ["GreenTable", "green_table", "cache_dir", "table_key"]

_FORMAT = 1


@dataclass(frozen=True, eq=False)
class GreenTable:
    """``H(r, f)`` on a grid.

    Attributes
    ----------
    soil : Soil
    distance_m : numpy.ndarray, (nr,)
        Distances [m] (> 0).
    frequency_hz : numpy.ndarray, (nf,)
        Frequencies [Hz].
    green : numpy.ndarray of complex, (nr, nf)
        ``H`` [m/N], positive down for a downward load, ``exp(+i omega t)``.
    key : str
        The cache key (hex SHA-256).
    from_cache : bool
        True when the table was read from the disk cache.
    """

    soil: Soil
    distance_m: np.ndarray
    frequency_hz: np.ndarray
    green: np.ndarray
    key: str
    from_cache: bool = False


def cache_dir() -> Path:
    """The soil cache directory (created on demand)."""
    root = os.environ.get("HSRDYNA_CACHE_DIR")
    if root:
        base = Path(root)
    else:
        import platformdirs

        base = Path(platformdirs.user_cache_dir("hsrdyna"))
    return base / "soil"


def table_key(
    soil: Soil, distance_m: np.ndarray, frequency_hz: np.ndarray, options: GreenOptions
) -> str:
    """SHA-256 of the soil values, the grids (exact float64 bytes), the options and the format."""
    h = hashlib.sha256()
    meta = {
        "format": _FORMAT,
        "soil": soil.as_config(),
        "options": dataclasses.asdict(options),
    }
    h.update(json.dumps(meta, sort_keys=True).encode())
    h.update(np.ascontiguousarray(distance_m, dtype="<f8").tobytes())
    h.update(b"|")
    h.update(np.ascontiguousarray(frequency_hz, dtype="<f8").tobytes())
    return h.hexdigest()


def green_table(
    layers: Any,
    distance_m: Any,
    frequency_hz: Any,
    *,
    options: GreenOptions | None = None,
    use_cache: bool = True,
) -> GreenTable:
    """The Green's-function table of a soil on a grid, from the disk cache when present.

    Parameters
    ----------
    layers : list of dict or Soil
        The soil.
    distance_m, frequency_hz : array_like, 1-D
        The grid (see :func:`hsrdyna.soil.surface_green`).
    options : GreenOptions, optional
        Quadrature options (part of the key).
    use_cache : bool
        False: compute without reading or writing the cache.
    """
    soil = Soil.from_config(layers)
    opt = options or GreenOptions()
    r = np.atleast_1d(np.asarray(distance_m, dtype=float))
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    key = table_key(soil, r, f, opt)
    path = cache_dir() / f"green-{key}.npz"
    if use_cache and path.is_file():
        try:
            with np.load(path, allow_pickle=False) as z:
                if (
                    np.array_equal(z["distance_m"], r)
                    and np.array_equal(z["frequency_hz"], f)
                    and str(z["key"]) == key
                ):
                    return GreenTable(soil, r, f, z["green"], key, from_cache=True)
        except (OSError, KeyError, ValueError):
            pass  # unreadable: recompute and overwrite
    green = surface_green(soil, r, f, options=opt)
    if use_cache:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".green-", suffix=".npz.tmp", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as fh:
                np.savez(fh, distance_m=r, frequency_hz=f, green=green, key=np.array(key))
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
    return GreenTable(soil, r, f, green, key, from_cache=False)
