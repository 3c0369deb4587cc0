"""DAF statistics over seeds and Eisenmann's dynamic factor (hsrdyna.outputs.daf)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hsrdyna.outputs.daf import daf_statistics, eisenmann_factor

SEED = "irregularity.random.seed"


def _table(n_seeds: int = 20) -> pd.DataFrame:
    rng = np.random.default_rng(1)
    rows = []
    for v in (200.0, 300.0):
        for spectrum in ("german", "fra"):
            for w in (1, 4):
                for s in range(n_seeds):
                    rows.append(
                        {
                            "speed_kmh": v,
                            "spectrum": spectrum,
                            "wheel": w,
                            SEED: s,
                            "daf": 1 + v / 1000 + 0.1 * rng.standard_normal(),
                        }
                    )
    return pd.DataFrame(rows)


def test_daf_statistics_gives_one_row_per_combination_and_wheel():
    table = _table()
    out = daf_statistics(table, over=SEED, by=["speed_kmh", "spectrum"])
    assert len(out) == 2 * 2 * 2
    assert list(out.columns[:3]) == ["speed_kmh", "spectrum", "wheel"]
    assert (out.n == 20).all()
    g = table[(table.speed_kmh == 300) & (table.spectrum == "fra") & (table.wheel == 4)].daf
    row = out[(out.speed_kmh == 300) & (out.spectrum == "fra") & (out.wheel == 4)].iloc[0]
    assert row.daf_mean == pytest.approx(g.mean())
    assert row.daf_std == pytest.approx(g.std(ddof=1))
    assert row.daf_q95 == pytest.approx(np.quantile(g, 0.95))
    assert row.daf_q99_7 == pytest.approx(np.quantile(g, 0.997))
    assert row.daf_min <= row.daf_q95 <= row.daf_q99_7 <= row.daf_max


def test_quantiles_of_twenty_seeds_interpolate_the_largest_values():
    table = pd.DataFrame({"wheel": 1, SEED: range(20), "daf": np.arange(1.0, 21.0)})
    row = daf_statistics(table, over=SEED, by=[]).iloc[0]
    # linear method: rank 1 + p (n - 1)
    assert row.daf_q95 == pytest.approx(19.05)
    assert row.daf_q99_7 == pytest.approx(19.943)


def test_daf_statistics_refuses_a_seed_counted_twice_or_a_missing_column():
    table = _table(3)
    with pytest.raises(ValueError, match="appears twice"):
        daf_statistics(pd.concat([table, table.iloc[:1]]), over=SEED, by=["speed_kmh", "spectrum"])
    with pytest.raises(ValueError, match="lacks the column"):
        daf_statistics(table, over=SEED, by=["amplitude_mm"])
    with pytest.raises(ValueError, match="both"):
        daf_statistics(table, over=SEED, by=[SEED])


def test_eisenmann_factor_matches_the_formula_up_to_200_kmh():
    # 1 + t phi (1 + (V - 60)/140), t = 3 (99.7 %)
    assert eisenmann_factor(60, "good") == pytest.approx(1 + 3 * 0.2)
    assert eisenmann_factor(200, "very_good") == pytest.approx(1 + 3 * 0.1 * 2)
    assert eisenmann_factor(130, 0.3) == pytest.approx(1 + 3 * 0.3 * 1.5)
    assert eisenmann_factor(30, "poor") == pytest.approx(1 + 3 * 0.3)  # V < 60: speed term 1
    v = np.array([100.0, 160.0])
    assert np.allclose(eisenmann_factor(v, "good", t=2), 1 + 2 * 0.2 * (1 + (v - 60) / 140))


def test_eisenmann_factor_is_capped_above_200_kmh_unless_asked_not_to():
    assert eisenmann_factor(300, "good") == eisenmann_factor(200, "good")
    assert eisenmann_factor(340, "good", cap=False) == pytest.approx(1 + 3 * 0.2 * 3)


def test_eisenmann_factor_refuses_unknown_quality_and_bad_speed():
    with pytest.raises(ValueError, match="track_quality"):
        eisenmann_factor(100, "excellent")
    with pytest.raises(ValueError, match="speed_kmh"):
        eisenmann_factor(-1, "good")
