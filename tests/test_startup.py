"""What a process of the study pays before its work: imports and the config schema (issue 24).

Every job of a study (and the Snakemake start) loads a config; these tests keep that cheap
without changing what is checked: the soil is still validated, the schema still parsed as
YAML 1.2 (the parse kept on disk between processes).
"""

from __future__ import annotations

import pickle
import subprocess
import sys
from pathlib import Path

import pytest

from hsrdyna.config import yamlio
from hsrdyna.config.loader import SCHEMA_PATH
from hsrdyna.config.yamlio import read_yaml, read_yaml_file_cached
from hsrdyna.errors import ConfigError


def test_loading_a_config_imports_no_root_finder(tmp_path):
    """config_from_dict checks the soil (hsrdyna.soil.layers) without importing the wave
    speeds' scipy.optimize (0.4 s a job); the soil's names still import on first use."""
    code = (
        "import sys\n"
        "from hsrdyna.config.loader import config_from_dict, default_config_dict\n"
        "cfg = config_from_dict(default_config_dict())\n"
        "print('scipy.optimize' in sys.modules, 'hsrdyna.soil.layers' in sys.modules)\n"
        "import hsrdyna.soil\n"
        "print(hsrdyna.soil.lowest_wave_speed.__module__, hsrdyna.soil.Soil.__module__)\n"
        "print(sorted(set(hsrdyna.soil.__all__) - set(dir(hsrdyna.soil))))\n"
    )
    env = {"HSRDYNA_CACHE_DIR": str(tmp_path), "PATH": "/usr/bin:/bin"}
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1] / "src")
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    ).stdout.split("\n")
    assert out[0] == "False True"
    assert out[1] == "hsrdyna.soil.dispersion hsrdyna.soil.layers"
    assert out[2] == "[]"


def test_a_bad_soil_is_still_refused():
    from hsrdyna.config.loader import config_from_dict, default_config_dict

    data = default_config_dict()
    data["soil"]["layers"] = [
        {
            "thickness": None,
            "shear_wave_speed": 200.0,
            "compression_wave_speed": 250.0,  # Poisson's ratio < 0
            "density": 1800.0,
            "damping_ratio": 0.02,
        }
    ]
    with pytest.raises(ConfigError, match=r"soil\.layers\[0\]\.compression_wave_speed"):
        config_from_dict(data)


def test_unknown_soil_name_is_an_attribute_error():
    import hsrdyna.soil

    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        hsrdyna.soil.nope  # noqa: B018


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    monkeypatch.setenv("HSRDYNA_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache" / "yaml"


def test_schema_parse_kept_on_disk_and_equal(cache):
    first = read_yaml_file_cached(SCHEMA_PATH)
    (kept,) = cache.glob("schema-*.pickle")
    assert _typed(first) == _typed(read_yaml(SCHEMA_PATH))  # the same data, types included
    assert _typed(pickle.loads(kept.read_bytes())) == _typed(first)
    second = read_yaml_file_cached(SCHEMA_PATH)
    assert second == first and second is not first
    second["properties"].clear()  # a fresh copy each time: the caller may change it
    assert read_yaml_file_cached(SCHEMA_PATH) == first


def test_the_kept_parse_is_read_not_the_file(cache, tmp_path, monkeypatch):
    path = tmp_path / "s.yaml"
    path.write_text("a: 010\nb: 1.5e3\n")  # YAML 1.2: 10 and a float
    assert read_yaml_file_cached(path) == {"a": 10, "b": 1500.0}

    def no_parse(*args, **kwargs):
        raise AssertionError("parsed again")

    monkeypatch.setattr(yamlio, "read_yaml", no_parse)
    assert read_yaml_file_cached(path) == {"a": 10, "b": 1500.0}
    path.write_text("a: 011\n")  # another file: another key, parsed again
    with pytest.raises(AssertionError, match="parsed again"):
        read_yaml_file_cached(path)


def test_a_damaged_or_unwritable_cache_is_ignored(cache, tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("a: 1\n")
    read_yaml_file_cached(path)
    (kept,) = cache.glob("s-*.pickle")
    kept.write_bytes(b"not a pickle")
    assert read_yaml_file_cached(path) == {"a": 1}
    assert pickle.loads(kept.read_bytes()) == {"a": 1}  # written again
    kept.unlink()
    cache.chmod(0o500)
    try:
        assert read_yaml_file_cached(path) == {"a": 1}
    finally:
        cache.chmod(0o700)


def test_errors_of_the_file_are_read_yamls(cache, tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        read_yaml_file_cached(tmp_path / "missing.yaml")
    bad = tmp_path / "dup.yaml"
    bad.write_text("a: 1\na: 2\n")
    with pytest.raises(ConfigError, match="dup.yaml"):
        read_yaml_file_cached(bad)
    assert not list(cache.glob("dup-*"))


def _typed(value):
    """``value`` with every leaf's type beside it (1 == 1.0 == True otherwise)."""
    if isinstance(value, dict):
        return {k: _typed(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_typed(v) for v in value]
    return (type(value).__name__, value)


def test_values_at_is_sel():
    """hsrdyna.study.analysis.values_at selects what xarray's .sel selects, exact and nearest
    (ties and labels outside the coordinate included), on any axis."""
    import numpy as np
    import xarray as xr

    from hsrdyna.study.analysis import values_at

    rng = np.random.default_rng(1)
    da = xr.DataArray(
        rng.normal(size=(5, 4)),
        dims=("t", "wheel"),
        coords={"t": [0.0, 0.1, 0.2, 0.3, 0.4], "wheel": [1, 2, 3, 4]},
    )
    for wheel in (1, 3, 4):
        assert np.array_equal(values_at(da, "wheel", wheel), da.sel(wheel=wheel).values)
    for t in (-1.0, 0.0, 0.05, 0.149, 0.15, 0.25, 0.31, 9.0):
        assert np.array_equal(
            values_at(da, "t", t, nearest=True), da.sel(t=t, method="nearest").values
        ), t
    assert np.array_equal(values_at(da.T, "t", 0.2), da.T.sel(t=0.2).values)
    with pytest.raises(KeyError):
        values_at(da, "wheel", 5)


def test_figure_and_summary_jobs_do_not_import_dask_array(tmp_path):
    """Figures 3 and 4 and the summary read the base case without xarray's indexing (whose
    first result imports dask.array when dask is installed: 0.4 s a job)."""
    pytest.importorskip("dask")
    import hsrdyna
    from hsrdyna.model.build import build_model
    from hsrdyna.outputs.dataset import write_case
    from hsrdyna.solver.batch import integrate_batch

    cfg = hsrdyna.load_config(Path(__file__).parent / "data" / "tiny.yaml")
    model = build_model(cfg, speed_kmh=300.0, wavelength_m=1.0, amplitude_mm=0.5)
    (run,) = integrate_batch([model])
    case = tmp_path / "case.nc"
    write_case(model, run, case)
    code = (
        "import sys\n"
        "from hsrdyna.plot.paper import contact_force_figure, rail_displacement_figure\n"
        "from hsrdyna.study.analysis import wheel_track_frequency\n"
        "from hsrdyna.study.cases import open_case\n"
        f"ds = open_case({str(case)!r})\n"
        "rail_displacement_figure(ds); contact_force_figure(ds, 0.2); wheel_track_frequency(ds)\n"
        "print('dask.array' in sys.modules)\n"
    )
    env = {"PATH": "/usr/bin:/bin", "MPLBACKEND": "Agg", "HSRDYNA_CACHE_DIR": str(tmp_path)}
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1] / "src")
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    assert out.stdout.strip() == "False"
