"""Verification of the solver from tables of its runs: time domain against frequency domain
(:func:`td_fd_check`), the DAF convergence and window tables (:func:`comparison_check`,
:func:`bound_check`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from hsrdyna import steady
from hsrdyna.config.loader import Config
from hsrdyna.verification.settings import VerificationSettings
from hsrdyna.verification.tables import COMPARISON_COLUMNS

__all__ = [
    "TdFdCheck",
    "ComparisonCheck",
    "BoundCheck",
    "td_fd_check",
    "comparison_check",
    "bound_check",
]


# --------------------------------------------------------------------------------------------
# time domain vs frequency domain
@dataclass(frozen=True, eq=False)
class TdFdCheck:
    """Time domain vs frequency domain at a small amplitude, every discretisation setting.

    Attributes
    ----------
    table : DataFrame
        Rows of :func:`hsrdyna.verification.time_domain.td_fd_setting` (columns
        :data:`~hsrdyna.verification.time_domain.TD_FD_COLUMNS`), one block per setting.
    default_element_size, default_time_step : float
        The configured fine element size [m] and time step [s]: that setting decides.
    amplitude_mm : float
        [mm].
    overrides : mapping
        Dotted-key overrides of the time-domain runs, besides mesh and time step.
    tolerance : float
        On the amplitude [1].
    curve : DataFrame
        Frequency-domain amplitude over a fine speed grid: ``speed_kmh``, ``wavelength_m``,
        ``wheel``, ``F_fd_N`` [N].
    passed : bool
        Every row of the default setting within the tolerance.
    """

    table: pd.DataFrame
    default_element_size: float
    default_time_step: float
    amplitude_mm: float
    overrides: Mapping[str, Any]
    tolerance: float
    curve: pd.DataFrame
    passed: bool

    def _is_default(self, df: pd.DataFrame) -> np.ndarray:
        return np.isclose(df.fine_element_size, self.default_element_size) & np.isclose(
            df.time_step, self.default_time_step
        )

    @property
    def default(self) -> pd.DataFrame:
        """The rows of the configured mesh and time step."""
        return self.table[self._is_default(self.table)]

    def sensitivity(self) -> pd.DataFrame:
        """One row per setting, in table order: ``fine_element_size, time_step, default,
        max_rel_diff, worst_speed_kmh, worst_wavelength_m, worst_wheel, max_abs_phase_deg,
        max_abs_phase_short_deg`` (at the shortest wavelength), ``n_within, n``."""
        lam_short = self.table.wavelength_m.min()
        rows = []
        for (h, dt), d in self.table.groupby(["fine_element_size", "time_step"], sort=False):
            worst = d.loc[d.rel_diff.idxmax()]
            rows.append(
                {
                    "fine_element_size": h,
                    "time_step": dt,
                    "default": bool(self._is_default(d).all()),
                    "max_rel_diff": float(d.rel_diff.max()),
                    "worst_speed_kmh": float(worst.speed_kmh),
                    "worst_wavelength_m": float(worst.wavelength_m),
                    "worst_wheel": int(worst.wheel),
                    "max_abs_phase_deg": float(d.phase_diff_deg.abs().max()),
                    "max_abs_phase_short_deg": float(
                        d[d.wavelength_m == lam_short].phase_diff_deg.abs().max()
                    ),
                    "n_within": int(d["pass"].sum()),
                    "n": len(d),
                }
            )
        return pd.DataFrame(rows)


def td_fd_check(
    table: pd.DataFrame, cfg: Config, settings: VerificationSettings | None = None
) -> TdFdCheck:
    """The verdict of the time-domain vs frequency-domain runs, and the curve to draw.

    Parameters
    ----------
    table : DataFrame
        The blocks of :func:`hsrdyna.verification.time_domain.td_fd_setting`, one per
        setting; one of them at the configured mesh and time step.
    cfg : Config
        The configuration they ran with (before the check's overrides).
    settings : VerificationSettings, optional
        Overrides, amplitude and speed step of the curve (default: the defaults).

    Raises
    ------
    ValueError
        If the table has no rows at the configured mesh and time step.
    """
    settings = settings or VerificationSettings()
    table = table.reset_index(drop=True)
    h0, dt0 = cfg.track.mesh.fine_element_size, cfg.solver.time_step
    default = table[np.isclose(table.fine_element_size, h0) & np.isclose(table.time_step, dt0)]
    if default.empty:
        raise ValueError(
            "the time-domain table has no rows at the configured fine element size "
            f"{h0:g} m and time step {dt0:g} s"
        )
    run_cfg = cfg.replace(dict(settings.td_fd_overrides))
    speeds = np.arange(
        table.speed_kmh.min(), table.speed_kmh.max() + 1e-9, settings.fd_curve_speed_step_kmh
    )
    wavelengths = sorted(table.wavelength_m.unique())
    amp = float(table.amplitude_mm.iloc[0])
    grid = steady.steady_state_grid(run_cfg, speeds, wavelengths, [amp])
    curve = (
        grid.force_amplitude.isel(amplitude_mm=0)
        .to_dataframe()
        .reset_index()[["speed_kmh", "wavelength_m", "wheel", "force_amplitude"]]
        .rename(columns={"force_amplitude": "F_fd_N"})
    )
    return TdFdCheck(
        table=table,
        default_element_size=h0,
        default_time_step=dt0,
        amplitude_mm=amp,
        overrides=dict(settings.td_fd_overrides),
        tolerance=float(table.tolerance.iloc[0]),
        curve=curve,
        passed=bool(default["pass"].all()),
    )


# --------------------------------------------------------------------------------------------
# tables of the solver studies
@dataclass(frozen=True, eq=False)
class ComparisonCheck:
    """A comparison table (:data:`~hsrdyna.verification.tables.COMPARISON_COLUMNS`) checked.

    Attributes
    ----------
    table : DataFrame
        As read.
    missing_columns : tuple of str
        Contract columns the table lacks (then nothing is checked and ``passed`` is False).
    extra_columns : tuple of str
        Further columns, in table order.
    bounds : tuple of (str, str)
        (column, tolerance column) pairs checked per row: ``rel_diff``/``tolerance`` first,
        then every ``<p>_...`` column bounded by a ``<p>_tolerance`` column.
    row_passed : tuple of bool
        Per row, all bounds hold.
    passed : bool
    """

    table: pd.DataFrame
    missing_columns: tuple[str, ...]
    extra_columns: tuple[str, ...]
    bounds: tuple[tuple[str, str], ...]
    row_passed: tuple[bool, ...]
    passed: bool


def comparison_check(table: pd.DataFrame) -> ComparisonCheck:
    """Check every row of a comparison table: ``|rel_diff| <= tolerance`` and
    ``|<p>_x| <= <p>_tolerance`` for each further ``<p>_tolerance`` column."""
    cols = list(table.columns)
    missing = tuple(c for c in COMPARISON_COLUMNS if c not in cols)
    extra = tuple(c for c in cols if c not in COMPARISON_COLUMNS)
    if missing:
        return ComparisonCheck(table, missing, extra, (), (), False)
    bounds = [("rel_diff", "tolerance")]
    for tol in [c for c in extra if c.endswith("_tolerance")]:
        prefix = tol[: -len("tolerance")]
        bounds += [(c, tol) for c in extra if c.startswith(prefix) and c != tol]
    ok = np.ones(len(table), dtype=bool)
    for col, tol in bounds:
        ok &= (table[col].abs() <= table[tol]).to_numpy()
    rows = tuple(bool(v) for v in ok)
    return ComparisonCheck(table, (), extra, tuple(bounds), rows, all(rows))


@dataclass(frozen=True, eq=False)
class BoundCheck:
    """A table whose column ``value`` is bounded per row by the column ``tolerance``.

    Attributes
    ----------
    table : DataFrame
    value, tolerance : str
        Column names.
    row_passed : tuple of bool or None
        Per row ``|value| <= tolerance``; None if either column is absent.
    decides : bool
        Whether the bound decides the section's result (else information only).
    """

    table: pd.DataFrame
    value: str
    tolerance: str
    row_passed: tuple[bool, ...] | None
    decides: bool

    @property
    def passed(self) -> bool | None:
        """All rows within the bound (None if not checked)."""
        return None if self.row_passed is None else all(self.row_passed)


def bound_check(
    table: pd.DataFrame, value: str, tolerance: str, decides: bool = True
) -> BoundCheck:
    """Per row ``|table[value]| <= table[tolerance]`` (see :class:`BoundCheck`)."""
    rows = None
    if value in table.columns and tolerance in table.columns:
        rows = tuple(bool(v) for v in (table[value].abs() <= table[tolerance]))
    return BoundCheck(table, value, tolerance, rows, decides)
