"""A measured (or generated) rail profile from a CSV file, and the writer of that file.

The file has a header line ``x_m,eta_m`` and one row per point: the track position x [m]
(strictly increasing) and the profile eta [m] (positive upward). Between points the profile is
linearly interpolated; outside the file's range it is zero. The SHA-256 checksum of the file's
bytes is kept on the profile, so that a case file can say which file made it.

Interpolation error of a profile sampled at spacing ``h`` and read back:
``|eta - eta_linear| <= h^2 / 8 * max|eta''|``.
"""

from __future__ import annotations

import csv
import hashlib
import io
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hsrdyna.errors import ConfigError
from hsrdyna.fileio import atomic_write
from hsrdyna.physics.irregularity.base import Irregularity

__all__ = ["COLUMNS", "MeasuredProfile", "read_profile_csv", "sample", "write_profile_csv"]

COLUMNS = ("x_m", "eta_m")
"""The CSV header: track position x [m], profile eta [m]."""
KEY = "irregularity.profile.file"


@dataclass(frozen=True, eq=False)
class MeasuredProfile:
    """Linearly interpolated profile eta(x) [m] of points (x [m], eta [m]); zero outside.

    Attributes
    ----------
    x : (n,) array
        Strictly increasing track positions [m] (n >= 2).
    eta : (n,) array
        Profile [m] at ``x``.
    file : str or None
        The file it was read from.
    sha256 : str or None
        Hex SHA-256 checksum of the file's bytes.
    """

    x: np.ndarray
    eta: np.ndarray
    file: str | None = None
    sha256: str | None = field(default=None)

    def __post_init__(self) -> None:
        x = np.asarray(self.x, dtype=float)
        eta = np.asarray(self.eta, dtype=float)
        if x.ndim != 1 or x.shape != eta.shape or x.size < 2:
            raise ConfigError(
                f"profile: x_m and eta_m must be 1-D of the same length >= 2 "
                f"(got shapes {x.shape} and {eta.shape})"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(eta))):
            raise ConfigError("profile: x_m and eta_m must be finite numbers (no NaN or inf)")
        if not np.all(np.diff(x) > 0):
            i = int(np.argmin(np.diff(x) > 0))
            raise ConfigError(
                f"profile: x_m must be strictly increasing (x_m[{i + 1}] = {x[i + 1]!r} m "
                f"follows {x[i]!r} m)"
            )
        x.setflags(write=False)
        eta.setflags(write=False)
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "eta", eta)

    @property
    def extent(self) -> tuple[float, float]:
        """[x_first, x_last] [m]; eta is zero outside."""
        return (float(self.x[0]), float(self.x[-1]))

    @property
    def max_spacing(self) -> float:
        """Largest spacing of the points [m]."""
        return float(np.max(np.diff(self.x)))

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """eta(x) [m] at track positions x [m] (any shape), linear between points."""
        x = np.asarray(x, dtype=float)
        return np.interp(x, self.x, self.eta, left=0.0, right=0.0)


#: Largest profile file read [B]: 256 MiB are some 6 million lines, parsed in seconds.
MAX_PROFILE_FILE_BYTES = 256 * 2**20


def read_profile_csv(path: str | os.PathLike) -> MeasuredProfile:
    """Read a profile CSV (header ``x_m,eta_m``; x [m] strictly increasing; eta [m]).

    Raises
    ------
    hsrdyna.errors.ConfigError
        A missing or unreadable file, wrong columns, a value that is not a finite number, or
        x that does not increase; the message names the file, the line and the column.
    """
    p = Path(path)
    where = f"{KEY} = {str(p)!r}"
    try:
        size = p.stat().st_size
        if size > MAX_PROFILE_FILE_BYTES:
            raise ConfigError(
                f"{where}: the file has {size / 2**20:,.0f} MiB, more than "
                f"{MAX_PROFILE_FILE_BYTES / 2**20:g} MiB (about 6 million lines); resample it "
                "more coarsely or cut it to the stretch the run crosses"
            )
        data = p.read_bytes()
    except FileNotFoundError:
        raise ConfigError(f"{where}: the file does not exist") from None
    except OSError as exc:
        raise ConfigError(f"{where}: cannot be read ({exc.strerror or exc})") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ConfigError(f"{where}: is not a UTF-8 text (CSV) file") from None
    rows = csv.reader(io.StringIO(text))
    try:
        header = next(rows)
    except StopIteration:
        raise ConfigError(f"{where}: is empty; expected the header x_m,eta_m") from None
    header = [h.strip() for h in header]
    if tuple(header) != COLUMNS:
        raise ConfigError(
            f"{where}: line 1 has the columns {','.join(header)!r}; expected exactly x_m,eta_m "
            "(track position [m], profile [m])"
        )
    xs: list[float] = []
    etas: list[float] = []
    for row in rows:
        line = rows.line_num
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != 2:
            raise ConfigError(f"{where}: line {line} has {len(row)} fields; expected 2 (x_m,eta_m)")
        values = []
        for name, cell in zip(COLUMNS, row, strict=True):
            try:
                v = float(cell)
            except ValueError:
                raise ConfigError(
                    f"{where}: line {line}, column {name}: {cell.strip()!r} is not a number"
                ) from None
            if not math.isfinite(v):
                raise ConfigError(
                    f"{where}: line {line}, column {name}: {cell.strip()!r} is not a finite "
                    "number (NaN and inf are refused)"
                )
            values.append(v)
        if xs and not values[0] > xs[-1]:
            raise ConfigError(
                f"{where}: line {line}, column x_m: {values[0]!r} m does not increase "
                f"(the line before has {xs[-1]!r} m); x_m must be strictly increasing"
            )
        xs.append(values[0])
        etas.append(values[1])
    if len(xs) < 2:
        raise ConfigError(f"{where}: has {len(xs)} data line(s); at least 2 are needed")
    return MeasuredProfile(
        x=np.array(xs),
        eta=np.array(etas),
        file=str(p),
        sha256=hashlib.sha256(data).hexdigest(),
    )


def sample(profile: Irregularity, start: float, end: float, spacing: float) -> np.ndarray:
    """Track positions [m] from ``start`` to ``end`` (both included) at about ``spacing`` [m].

    The spacing is adjusted down so that a whole number of intervals fits; evaluate
    ``profile(x)`` on the result to write it.
    """
    if not (math.isfinite(start) and math.isfinite(end) and end > start):
        raise ConfigError(f"sample: need finite start < end (got {start!r}, {end!r}) [m]")
    if not (math.isfinite(spacing) and spacing > 0):
        raise ConfigError(f"sample: spacing = {spacing!r} m: must be a finite number > 0")
    n = max(1, math.ceil((end - start) / spacing - 1e-9))
    return np.linspace(start, end, n + 1)


def write_profile_csv(path: str | os.PathLike, x: np.ndarray, eta: np.ndarray) -> Path:
    """Write a profile CSV (``x_m,eta_m``; 17 significant digits, so it reads back exactly).

    Parameters
    ----------
    path : str or PathLike
        Destination (written atomically).
    x : (n,) array
        Strictly increasing track positions [m].
    eta : (n,) array
        Profile [m] at ``x``.
    """
    prof = MeasuredProfile(x=np.asarray(x, dtype=float), eta=np.asarray(eta, dtype=float))

    def write(tmp: Path) -> None:
        with open(tmp, "w", newline="") as fh:
            fh.write(",".join(COLUMNS) + "\n")
            for xi, ei in zip(prof.x, prof.eta, strict=True):
                fh.write(f"{float(xi)!r},{float(ei)!r}\n")

    return atomic_write(path, write)
