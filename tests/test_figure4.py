"""Figure 4b draws the rail only where the computational window covers it (no NaN gap)."""

from __future__ import annotations

import numpy as np
import pytest

from hsrdyna.plot import paper as figures
from test_study import fake_case


def test_figure4_rail_panel_ends_at_the_window_front():
    ds = fake_case(dt=1e-3)
    snap = ds["rail_deflection_snapshot"].values.copy()
    snap[0, -6:] = np.nan  # the window lags the car: its front misses the last 0.6 m
    ds["rail_deflection_snapshot"].values[:] = snap
    x_all = ds["snapshot_x"].values[0]
    fig = figures.figure4(ds)
    ax = fig.axes[1]
    x_line, w_line = ax.get_lines()[0].get_data()
    assert np.all(np.isfinite(w_line))
    assert x_line[0] == x_all[0] and x_line[-1] == pytest.approx(x_all[-7])
    assert ax.get_xlim() == pytest.approx((x_all[0], x_all[-7]))
    assert "t = 0.55 s" in ax.get_title() and "computational window" in ax.get_title()
    assert f"{x_all[-7]:.2f} m" in ax.get_title()


def test_figure4_refuses_a_snapshot_with_a_gap_inside_the_window():
    ds = fake_case(dt=1e-3)
    ds["rail_deflection_snapshot"].values[0, 100] = np.nan
    with pytest.raises(ValueError, match="gap"):
        figures.figure4(ds)
