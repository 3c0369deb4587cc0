"""Unit tests of hsrdyna.plot.paper on fake data (they need no solver)."""

from __future__ import annotations

import numpy as np
import pytest

from hsrdyna import study
from hsrdyna.plot import paper as figures
from test_study import GRID, fake_case, write_fake


@pytest.fixture(scope="module")
def table():
    import pandas as pd

    rows = []
    for case in study.study_grid(GRID):
        ds = fake_case(**case.kwargs, dt=1e-3)
        for w in range(1, 5):
            rows.append(
                {
                    **case.kwargs,
                    "wheel": w,
                    "daf": float(ds["daf"].sel(wheel=w)),
                    "max_contact_force_N": float(ds["max_contact_force"].sel(wheel=w)),
                    "min_contact_force_N": float(ds["min_contact_force"].sel(wheel=w)),
                    "static_wheel_load_N": float(ds["static_wheel_load"].sel(wheel=w)),
                    "contact_loss": bool(ds["contact_loss"].sel(wheel=w)),
                }
            )
    return pd.DataFrame(rows)


def test_amplitude_spectrum_recovers_a_sinusoid():
    t = np.arange(0, 1.0, 1e-3)
    f, a = figures.amplitude_spectrum(t, 3.0 + 0.7 * np.sin(2 * np.pi * 50 * t))
    assert f[np.argmax(a)] == pytest.approx(50.0)
    assert a.max() == pytest.approx(0.7, rel=1e-6)
    with pytest.raises(ValueError, match="uniformly"):
        figures.amplitude_spectrum(np.array([0, 1, 3.0]), np.zeros(3))


def _labels(fig):
    return [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes]


def test_figure3_and_4_axes_have_units():
    ds = fake_case(dt=1e-3)
    fig3 = figures.figure3(ds)
    assert _labels(fig3) == [
        ("time t [s]", "rail displacement [mm]"),
        ("frequency [Hz]", "amplitude [mm]"),
    ]
    fig4 = figures.figure4(ds)
    assert _labels(fig4) == [
        ("time t [s]", "contact force [kN]"),
        ("track position x [m]", "rail deflection [mm]"),
    ]
    assert "t = 0.55 s" in fig4.axes[1].get_title()
    for fig in (fig3, fig4):
        assert fig.get_suptitle() == "V = 200 km/h, λ = 1 m, a = 0.5 mm"


@pytest.mark.parametrize(
    ("func", "legend_start", "legend_title"),
    [(figures.figure5, "λ = ", "a = 0.5 mm"), (figures.figure6, "a = ", "λ = 1 m")],
)
def test_daf_figures_front_and_rear_with_legends(table, func, legend_start, legend_title):
    fig = func(table)
    assert [ax.get_title() for ax in fig.axes] == ["front wheel (1)", "rear wheel (4)"]
    for ax in fig.axes:
        assert ax.get_xlabel() == "speed V [km/h]"
        legend = ax.get_legend()
        assert legend.get_title().get_text() == legend_title
        texts = [t.get_text() for t in legend.get_texts()]
        assert len(texts) == 2 and all(t.startswith(legend_start) for t in texts)
    assert fig.axes[0].get_ylabel().startswith("DAF")


def test_study_figures_write_png_and_pdf_reproducibly(table, tmp_path):
    base = write_fake(fake_case(dt=1e-3), tmp_path / "base.nc")
    table_path = tmp_path / "daf.parquet"
    study.write_daf_table(table, table_path)
    written = figures.study_figures(table_path, base, tmp_path / "a")
    names = sorted(p.name for p in written)
    assert names == sorted(
        f"{s}.{e}" for s in figures.FIGURE_NAMES.values() for e in ("png", "pdf")
    )
    # the same data give the same bytes (no timestamps in the PNG/PDF metadata)
    stem = tmp_path / "b" / figures.FIGURE_NAMES[5]
    again = figures.save_figure(figures.figure5(table), [f"{stem}.png", f"{stem}.pdf"])
    for q in again:
        assert q.read_bytes() == (tmp_path / "a" / q.name).read_bytes(), q.name


def test_draw_figure_refuses_an_unknown_number(tmp_path):
    with pytest.raises(ValueError, match="no figure 7"):
        figures.draw_figure(7, tmp_path / "x.nc", [tmp_path / "x.png"])
    assert list(tmp_path.iterdir()) == []


def test_figure_options_follow_the_config():
    import hsrdyna

    cfg = hsrdyna.load_config(overrides={"study.amplitudes_mm": [0.4, 2.0]})
    assert figures.figure_options(5, cfg) == {"amplitude_mm": 0.4}
    assert figures.figure_options(6, cfg) == {"wavelength_m": 1.0}
    assert figures.figure_options(3, cfg) == {}
