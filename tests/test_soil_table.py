"""soil.table: the disk cache of Green's-function tables."""

from __future__ import annotations

import numpy as np

from hsrdyna.soil import green_table, surface_green
from hsrdyna.soil.table import cache_dir

SOIL = [
    {
        "thickness": 2.0,
        "shear_wave_speed": 150.0,
        "compression_wave_speed": 320.0,
        "density": 1800.0,
        "damping_ratio": 0.02,
    },
    {
        "thickness": None,
        "shear_wave_speed": 300.0,
        "compression_wave_speed": 600.0,
        "density": 2000.0,
        "damping_ratio": 0.02,
    },
]
R = np.array([1.0, 4.0, 16.0])
F = np.array([0.0, 5.0, 50.0])


def test_cache_round_trip(tmp_path, monkeypatch):
    monkeypatch.setenv("HSRDYNA_CACHE_DIR", str(tmp_path))
    assert cache_dir() == tmp_path / "soil"
    first = green_table(SOIL, R, F)
    assert not first.from_cache
    files = list((tmp_path / "soil").iterdir())
    assert [p.name for p in files] == [f"green-{first.key}.npz"]  # no temporary file left
    second = green_table(SOIL, R, F)
    assert second.from_cache and second.key == first.key
    np.testing.assert_array_equal(second.green, first.green)
    np.testing.assert_array_equal(second.distance_m, R)
    np.testing.assert_array_equal(first.green, surface_green(SOIL, R, F))


def test_key_changes_with_soil_and_grid(tmp_path, monkeypatch):
    monkeypatch.setenv("HSRDYNA_CACHE_DIR", str(tmp_path))
    base = green_table(SOIL, R, F)
    changed = [dict(SOIL[0], damping_ratio=0.021), SOIL[1]]
    other = green_table(changed, R, F)
    assert other.key != base.key and not other.from_cache
    assert green_table(SOIL, R, F + [0.0, 0.0, 1e-9]).key != base.key
    assert green_table(SOIL, R[:2], F).key != base.key
    assert len(list((tmp_path / "soil").glob("green-*.npz"))) == 4


def test_corrupt_file_is_recomputed(tmp_path, monkeypatch):
    monkeypatch.setenv("HSRDYNA_CACHE_DIR", str(tmp_path))
    base = green_table(SOIL, R, F)
    path = tmp_path / "soil" / f"green-{base.key}.npz"
    path.write_bytes(b"not an npz file")
    again = green_table(SOIL, R, F)
    assert not again.from_cache
    np.testing.assert_array_equal(again.green, base.green)
    assert green_table(SOIL, R, F).from_cache


def test_no_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("HSRDYNA_CACHE_DIR", str(tmp_path))
    t = green_table(SOIL, R, F, use_cache=False)
    assert not t.from_cache
    assert not (tmp_path / "soil").exists()
