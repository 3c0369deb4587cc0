"""The verification tables: their file names and the columns every comparison table carries.

A *comparison table* compares the DAF of a default run with that of a reference run, one row
per case and wheel, with the columns :data:`COMPARISON_COLUMNS`; a row passes when
``|rel_diff| <= tolerance``. Further columns are allowed, and a column ``<p>_tolerance`` bounds
the other columns named ``<p>_...`` (e.g. ``rms_tolerance`` bounds ``rms_force_diff_rel_P0``).
These tables live under ``<docs>/data/``; the benchmark scripts, the workflow and the report
all take the column names and file names from here.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hsrdyna.fileio import atomic_write

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "COMPARISON_COLUMNS",
    "FIGURE_FILES",
    "REPORT_NAME",
    "CONVERGENCE_DAF",
    "CONVERGENCE_LADDER",
    "WINDOW_VS_FIXED",
    "WINDOW_PARAMETERS",
    "TD_VS_FD",
    "TRACKS_CONVERGENCE",
    "TRACKS_DIPPED_JOINT",
    "TRACKS_WHEEL_FLAT",
    "DATA_FILES",
    "comparison_row",
    "concat_tables",
    "read_table",
    "write_table",
]

#: the columns of every comparison table, in this order
COMPARISON_COLUMNS: tuple[str, ...] = (
    "speed_kmh",
    "wavelength_m",
    "amplitude_mm",
    "wheel",
    "daf_default",
    "daf_refined",
    "rel_diff",
    "tolerance",
)

#: DAF at the default dt and mesh vs a refined run (comparison table)
#: file name of the report in the documentation folder
REPORT_NAME = "verification.md"
#: section -> file name of its figure under ``<docs>/figures/``
FIGURE_FILES: dict[str, str] = {
    "winkler": "verification_winkler_fe.png",
    "moving_load": "verification_moving_load.png",
    "td_fd": "verification_td_vs_fd.png",
    "tracks_p2": "verification_dipped_joint_p2.png",
    "tracks_flat": "verification_wheel_flat_speed.png",
}
CONVERGENCE_DAF = "convergence_daf.csv"
#: DAF of wheels 1 and 4 for each (dt, fine element size) of the refinement ladder
CONVERGENCE_LADDER = "convergence_ladder.csv"
#: DAF with the moving window vs one long fixed mesh (comparison table + RMS force columns)
WINDOW_VS_FIXED = "window_vs_fixed.csv"
#: largest DAF change when one window parameter is varied
WINDOW_PARAMETERS = "window_parameters.csv"
#: time-domain vs frequency-domain force amplitudes, every discretisation setting
TD_VS_FD = "td_vs_fd.csv"
#: real-track kinds: DAF at the default dt and mesh vs dt/4 and h/2 (comparison table + case)
TRACKS_CONVERGENCE = "tracks_convergence.csv"
#: dipped joint: peak contact force vs the P2 formula, per speed
TRACKS_DIPPED_JOINT = "tracks_dipped_joint.csv"
#: wheel flat: peak contact force vs speed
TRACKS_WHEEL_FLAT = "tracks_wheel_flat.csv"
#: every table under ``<docs>/data/``
DATA_FILES: tuple[str, ...] = (
    CONVERGENCE_DAF,
    CONVERGENCE_LADDER,
    WINDOW_VS_FIXED,
    WINDOW_PARAMETERS,
    TD_VS_FD,
    TRACKS_CONVERGENCE,
    TRACKS_DIPPED_JOINT,
    TRACKS_WHEEL_FLAT,
)


def comparison_row(
    case: Mapping[str, float],
    wheel: int,
    daf_default: float,
    daf_refined: float,
    tolerance: float,
    **extra: Any,
) -> dict[str, Any]:
    """One row of a comparison table.

    Parameters
    ----------
    case : mapping
        ``speed_kmh`` [km/h], ``wavelength_m`` [m], ``amplitude_mm`` [mm].
    wheel : int
        Wheel number (1 = leading).
    daf_default, daf_refined : float
        DAF [1] of the default and of the reference run.
    tolerance : float
        Bound on ``rel_diff = |daf_default / daf_refined - 1|`` [1].
    **extra
        Further columns, after the contract's.
    """
    values = [
        case["speed_kmh"],
        case["wavelength_m"],
        case["amplitude_mm"],
        wheel,
        daf_default,
        daf_refined,
        abs(daf_default / daf_refined - 1),
        tolerance,
    ]
    return {**dict(zip(COMPARISON_COLUMNS, values, strict=True)), **extra}


def write_table(df: pd.DataFrame, path: str | Path) -> Path:
    """Write a table as CSV (no index), atomically."""
    return atomic_write(path, lambda tmp: df.to_csv(tmp, index=False))


def read_table(path: str | Path) -> pd.DataFrame:
    """Read a table written by :func:`write_table`."""
    import pandas as pd

    return pd.read_csv(path)


def concat_tables(paths: Iterable[str | Path], columns: Sequence[str] | None = None):
    """The tables at ``paths`` one below the other, in that order (a fresh index)."""
    import pandas as pd

    frames = [read_table(p) for p in paths]
    df = pd.concat(frames, ignore_index=True)
    return df if columns is None else df[list(columns)]
