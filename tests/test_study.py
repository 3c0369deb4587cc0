"""Unit tests of hsrdyna.study on fake case datasets (they need no solver)."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import xarray as xr

import hsrdyna
from hsrdyna import study
from hsrdyna.config.loader import config_from_dict
from hsrdyna.config.params import StudyParams
from hsrdyna.outputs.dataset import case_config_yaml
from hsrdyna.physics.vehicle import wheel_offsets
from hsrdyna.study import Case
from hsrdyna.units import M_PER_MM, kmh_to_m_per_s

FAKE_F_HZ = 60.0  # free-vibration frequency of the fake wheel force [Hz]


def fake_case(
    speed_kmh: float = 200.0,
    wavelength_m: float = 1.0,
    amplitude_mm: float = 0.5,
    dt: float = 2.0e-4,
) -> xr.Dataset:
    """A dataset with the layout of ``hsrdyna.simulate`` and made-up physics.

    The contact force is P0 plus a response at V/λ inside the rough zone, a decaying
    oscillation at ``FAKE_F_HZ`` after it, scaled so that the DAF grows with the amplitude and
    peaks where V/λ = FAKE_F_HZ.
    """
    cfg = hsrdyna.load_config()
    v = kmh_to_m_per_s(speed_kmh)
    offsets = wheel_offsets(cfg.vehicle)
    x0, lr = cfg.irregularity.rough_start, cfg.irregularity.rough_length
    t_end = (x0 + lr + cfg.scenario.run_out - offsets[-1]) / v
    t = np.arange(0.0, t_end + dt / 2, dt)
    p0 = 46_700.0
    f_exc = v / wavelength_m
    gain = 1.0 / (1.0 + ((f_exc - FAKE_F_HZ) / 20.0) ** 2)
    force = np.empty((t.size, 4))
    irr = np.empty_like(force)
    for i, d in enumerate(offsets):
        x = v * t + d
        inside = (x >= x0) & (x <= x0 + lr)
        phase = 2 * np.pi * (x - x0) / wavelength_m
        eta = np.where(inside, amplitude_mm * M_PER_MM * np.sin(phase), 0)
        irr[:, i] = eta
        after = np.clip(t - (x0 + lr - d) / v, 0.0, None)
        ring = np.where(
            x > x0 + lr, np.exp(-8.0 * after) * np.sin(2 * np.pi * FAKE_F_HZ * after), 0
        )
        force[:, i] = p0 * (
            1
            + 1.2 * gain * amplitude_mm * (eta / max(amplitude_mm, 1e-9) * 1e3)
            + 0.3 * amplitude_mm * ring
        )
    force = np.clip(force, 0.0, None)
    wheel_disp = -1e-3 + 0.2 * irr
    rail = -1e-3 + 0.1 * irr
    snap_t = np.array([0.55])
    x_rel = np.arange(-30.0, 30.0 + 1e-9, 0.1)
    snap_x = v * snap_t[:, None] + x_rel[None, :]
    snap = -1e-3 * np.exp(-np.abs(x_rel[None, :] - offsets[0]) * 1.2)
    wheels = np.arange(1, 5, dtype=np.int32)
    ds = xr.Dataset(
        {
            "contact_force": (("time", "wheel"), force, {"units": "N", "long_name": "force"}),
            "wheel_displacement": (("time", "wheel"), wheel_disp, {"units": "m"}),
            "rail_displacement_at_wheel": (("time", "wheel"), rail, {"units": "m"}),
            "irregularity_at_wheel": (("time", "wheel"), irr, {"units": "m"}),
            "static_wheel_load": (("wheel",), np.full(4, p0), {"units": "N"}),
            "daf": (("wheel",), force.max(axis=0) / p0, {"units": "1"}),
            "max_contact_force": (("wheel",), force.max(axis=0), {"units": "N"}),
            "min_contact_force": (("wheel",), force.min(axis=0), {"units": "N"}),
            "contact_loss": (("wheel",), force.min(axis=0) <= 0.0),
            "contact_loss_fraction": (("wheel",), (force <= 0).mean(axis=0), {"units": "1"}),
            "rail_deflection_snapshot": (("snapshot_time", "x_rel"), snap, {"units": "m"}),
        },
        coords={
            "time": ("time", t, {"units": "s"}),
            "wheel": ("wheel", wheels, {"units": "1"}),
            "wheel_offset": ("wheel", offsets, {"units": "m"}),
            "snapshot_time": ("snapshot_time", snap_t, {"units": "s"}),
            "x_rel": ("x_rel", x_rel, {"units": "m"}),
            "snapshot_x": (("snapshot_time", "x_rel"), snap_x, {"units": "m"}),
        },
        attrs={
            "speed_kmh": float(speed_kmh),
            "wavelength_m": float(wavelength_m),
            "amplitude_mm": float(amplitude_mm),
            "config": case_config_yaml(cfg),
            "hsrdyna_version": hsrdyna.__version__,
        },
    )
    return ds


def write_fake(ds: xr.Dataset, path: Path) -> Path:
    """Write a fake case as NetCDF 3 (scipy; needs no HDF5 library)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="scipy")
    return path


GRID = StudyParams(
    speeds_kmh=(100.0, 200.0, 300.0),
    wavelengths_m=(0.5, 1.0),
    amplitudes_mm=(0.5, 1.0),
    batch_size=3,
    repro_sample=3,
)


@pytest.fixture(scope="module")
def fake_results(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("results")
    for case in study.study_grid(GRID):
        write_fake(fake_case(**case.kwargs), case.path(root))
    return root


# --------------------------------------------------------------------------------------------
def test_case_paths_are_readable_and_round_trip():
    p = study.case_path(200, 1, 0.5, "results")
    assert p.as_posix() == "results/cases/speed_kmh~200/wavelength_m~1.0/amplitude_mm~0.5.nc"
    assert study.parse_case_path(p) == Case(200.0, 1.0, 0.5)
    odd = Case(212.5, 0.25, 1e-5)
    assert study.parse_case_path(odd.path()) == odd
    with pytest.raises(ValueError, match="not canonical"):
        study.parse_case_path("results/cases/speed_kmh~200.0/wavelength_m~1.0/amplitude_mm~0.5.nc")
    with pytest.raises(ValueError, match="not a case path"):
        study.parse_case_path("results/daf.csv")


def test_wildcard_constraints_match_formatted_values():
    import re

    for case in [Case(100, 0.5, 0.25), Case(212.5, 2.0, 1.0), Case(90, 1.5, 1e-5)]:
        for axis, text in case.wildcards.items():
            assert re.fullmatch(study.WILDCARD_CONSTRAINTS[axis], text), (axis, text)
    assert not re.fullmatch(study.WILDCARD_CONSTRAINTS["speed_kmh"], "200/x")


def test_grid_is_sorted_product_without_duplicates():
    grid = study.study_grid(dataclasses.replace(GRID, speeds_kmh=(300, 100, 200, 100)))
    assert len(grid) == 12
    assert grid == sorted(grid)
    assert grid[0] == Case(100.0, 0.5, 0.5)
    cfg = hsrdyna.load_config()
    assert len(study.study_grid(cfg.study)) == 31 * 4 * 4


def test_batches_do_not_depend_on_the_speeds():
    chunks = study.pair_chunks(GRID)
    assert [len(c) for c in chunks] == [3, 1]
    assert chunks == study.pair_chunks(
        dataclasses.replace(GRID, speeds_kmh=(100, 150, 200, 300, 400))
    )
    cases = [c for v in GRID.speeds_kmh for ch in chunks for c in study.chunk_cases(v, ch)]
    assert sorted(cases) == study.study_grid(GRID)
    assert study.pair_chunks(hsrdyna.load_config().study) == [
        [(lam, a) for lam in (0.5, 1.0, 1.5, 2.0) for a in (0.25, 0.5, 0.75, 1.0)]
    ]


def test_physics_config_excludes_the_study():
    cfg = hsrdyna.load_config()
    phys = study.physics_config(cfg)
    # without receivers a case does not read the soil or the ground, nor an Euler-Bernoulli
    # rail the Timoshenko keys: they are not part of what it depends on
    assert set(phys) == set(study.PHYSICS_SECTIONS) - {"soil", "ground"}
    assert set(phys["track"]["rail"]) == {
        "youngs_modulus",
        "second_moment_of_area",
        "mass_per_length",
    }
    assert "study" not in phys
    assert study.config_from_physics(phys).to_dict() == {**cfg.to_dict(), "study": phys_study()}


def test_physics_config_has_the_soil_and_ground_only_with_receivers():
    cfg = hsrdyna.load_config(
        overrides={"ground.receivers": [{"x": 150.0, "y": 16.0}], "soil.track_width": 2.5}
    )
    phys = study.physics_config(cfg)
    assert set(phys) == set(study.PHYSICS_SECTIONS)
    assert phys["soil"]["track_width"] == 2.5
    assert study.config_from_physics(phys) == study.config_from_physics(study.physics_config(cfg))
    # a soil value changes what a case without receivers depends on: not at all
    plain = hsrdyna.load_config(overrides={"soil.track_width": 2.5})
    assert study.physics_config(plain) == study.physics_config(hsrdyna.load_config())


def phys_study() -> dict:
    return hsrdyna.load_config().to_dict()["study"]


def test_daf_table_columns_and_values(fake_results):
    paths = [c.path(fake_results) for c in study.study_grid(GRID)]
    df = study.daf_table(paths)
    assert list(df.columns) == list(study.DAF_COLUMNS)
    assert len(df) == 12 * 4
    assert df["wheel"].dtype == np.int64 and df["contact_loss"].dtype == bool
    ds = study.open_case(study.case_path(200, 1.0, 0.5, fake_results))
    row = df[(df.speed_kmh == 200) & (df.wavelength_m == 1.0) & (df.amplitude_mm == 0.5)]
    np.testing.assert_array_equal(row["daf"].to_numpy(), ds["daf"].values)
    np.testing.assert_array_equal(row["static_wheel_load_N"].to_numpy(), ds["static_wheel_load"])


def test_daf_table_files_keep_units(fake_results, tmp_path):
    df = study.daf_table([c.path(fake_results) for c in study.study_grid(GRID)])
    study.write_daf_table(df, tmp_path / "daf.parquet", tmp_path / "daf.csv")
    schema = pq.read_schema(tmp_path / "daf.parquet")
    assert schema.field("max_contact_force_N").metadata[b"units"] == b"N"
    assert schema.field("speed_kmh").metadata[b"units"] == b"km/h"
    back = study.read_daf_table(tmp_path / "daf.parquet")
    pd.testing.assert_frame_equal(back, df)
    csv = study.read_daf_table(tmp_path / "daf.csv")
    pd.testing.assert_frame_equal(csv, df, check_exact=False, rtol=1e-9)
    assert not list(tmp_path.glob(".*tmp"))


def test_summary_headline_and_resonance(fake_results):
    df = study.daf_table([c.path(fake_results) for c in study.study_grid(GRID)])
    base = study.open_case(study.base_case(GRID).path(fake_results))
    f = study.wheel_track_frequency(base)
    assert f == pytest.approx(FAKE_F_HZ, rel=0.05)
    text = study.summary_markdown(df, base)
    assert "Effect of the amplitude at 200 km/h" in text
    assert "+43 %" in text
    assert "Resonant speeds" in text
    lo = df.query("speed_kmh == 200 and wavelength_m == 1.0 and amplitude_mm == 0.5 and wheel == 1")
    hi = df.query("speed_kmh == 200 and wavelength_m == 1.0 and amplitude_mm == 1.0 and wheel == 1")
    inc = 100 * (hi.daf.iloc[0] / lo.daf.iloc[0] - 1)
    assert f"{inc:+.1f} %" in text
    res = study.resonant_speeds(df)
    assert list(res.wavelength_m) == [0.5, 1.0]
    # V/λ = 60 Hz: 108 km/h for λ = 0.5 m, 216 km/h for λ = 1 m
    assert list(res.resonant_speed_kmh) == [100.0, 200.0]
    assert bool(res.at_range_edge.iloc[0]) and not bool(res.at_range_edge.iloc[1])


def test_base_case_is_nearest_grid_point():
    assert study.base_case(GRID) == Case(200.0, 1.0, 0.5)
    assert study.base_case(dataclasses.replace(GRID, speeds_kmh=(120, 250))) == Case(
        250.0, 1.0, 0.5
    )


def test_repro_sample_is_deterministic_and_spread():
    grid = study.study_grid(GRID)
    sample = study.repro_cases(GRID)
    assert sample == study.repro_cases(GRID)
    assert len(sample) == 3 and sample[0] == grid[0] and sample[-1] == grid[-1]
    assert study.repro_cases(GRID, 100) == grid


def test_repro_check_passes_identical_and_names_difference(fake_results, tmp_path):
    case = Case(200.0, 1.0, 0.5)
    ref = case.path(fake_results)
    same = write_fake(study.open_case(ref), tmp_path / "same" / "c.nc")
    assert len(study.repro_check([(ref, same)])) == 1
    ds = study.open_case(ref)
    ds.attrs["run_host"] = "elsewhere"  # global attributes are not compared
    other = write_fake(ds, tmp_path / "attrs" / "c.nc")
    study.repro_check([(ref, other)])
    ds = study.open_case(ref)
    cf = ds["contact_force"].values.copy()
    cf[10, 0] = np.nextafter(cf[10, 0], np.inf)  # one ulp
    ds["contact_force"] = (ds["contact_force"].dims, cf, ds["contact_force"].attrs)
    bad = write_fake(ds, tmp_path / "bad" / "c.nc")
    with pytest.raises(study.ReproError, match=r"contact_force: 1 of \d+ values differ") as exc:
        study.repro_check([(ref, bad)])
    assert str(ref) in str(exc.value)


def test_compare_datasets_reports_missing_and_layout():
    a = fake_case(dt=1e-3)
    b = a.drop_vars("daf")
    assert study.compare_datasets(a, b) == ["daf: missing from the recomputed file"]
    c = a.assign(daf=a["daf"].astype(np.float32))
    assert "daf: layout differs" in study.compare_datasets(a, c)[0]


def test_cli_lists_grid(tmp_path, capsys):
    from hsrdyna.cli import main

    cfg = tmp_path / "c.yaml"
    cfg.write_text("study: {speeds_kmh: [100, 200], wavelengths_m: [1.0], amplitudes_mm: [0.5]}\n")
    assert main(["study-grid", "--config", str(cfg), "--results", str(tmp_path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 2 and out[0].endswith("missing")
    assert "speed_kmh~100/wavelength_m~1.0/amplitude_mm~0.5.nc" in out[0]


def test_cli_table_reports_missing_cases(tmp_path, capsys):
    from hsrdyna.cli import main

    assert main(["study-table", "--results", str(tmp_path)]) == 2
    assert "496 case files missing" in capsys.readouterr().err


def test_rough_zone_step_and_summary_note(fake_results):
    assert study.rough_zone_step_mm(25.0, 1.5, 0.5) == pytest.approx(0.5 * np.sqrt(3) / 2)
    assert study.rough_zone_step_mm(25.0, 1.0, 0.5) < 1e-12
    df = study.daf_table([c.path(fake_results) for c in study.study_grid(GRID)])
    base = study.open_case(study.base_case(GRID).path(fake_results))
    assert "Note: the rough zone" not in study.summary_markdown(df, base)
    literal = base.attrs["config"].replace("rough_length: 25.0", "rough_length: 25.25")
    # a zone trimmed to a zero of the sine (the default) has no step to note
    base.attrs["config"] = literal
    assert "Note: the rough zone" not in study.summary_markdown(df, base)
    # the zone length taken literally: 25.25 m = 25.25 wavelengths of 1 m ends on a step
    base.attrs["config"] = literal.replace(
        "end_at_zero_crossing: true", "end_at_zero_crossing: false"
    )
    assert "λ = 1 m: 0.500 mm" in study.summary_markdown(df, base)


@pytest.mark.parametrize("zero_crossing", [True, False])
@pytest.mark.parametrize(("speed", "lam"), [(100.0, 1.5), (250.0, 0.7), (400.0, 3.0)])
def test_case_steps_equal_the_models_run_length(zero_crossing, speed, lam):
    from hsrdyna.model.build import build_model

    cfg = hsrdyna.load_config(
        overrides={
            "irregularity.end_at_zero_crossing": zero_crossing,
            "irregularity.rough_length": 4.3,
            "track.mesh.window_length": 60.0,
        }
    )
    case = Case(speed, lam, 0.5)
    model = build_model(cfg, **case.kwargs)
    assert study.case_steps(cfg, case) == model.n_steps


def test_case_steps_are_cheap_for_the_default_grid():
    import time

    cfg = hsrdyna.load_config()
    start = time.perf_counter()
    steps = [study.case_steps(cfg, c) for c in study.study_grid(cfg.study)]
    assert time.perf_counter() - start < 2.0  # measured: 0.07 s for 496 cases
    assert len(steps) == 496 and min(steps) > 0


def test_table_step_records_version_config_and_grid(fake_results, tmp_path):
    import yaml

    cfg = hsrdyna.load_config()
    paths = [c.path(fake_results) for c in study.study_grid(GRID)]
    df = study.make_table(paths, tmp_path / "t.parquet", tmp_path / "t.csv", cfg)
    assert len(df) == len(paths) * 4
    meta = study.read_table_metadata(tmp_path / "t.parquet")
    assert meta["hsrdyna_version"] == hsrdyna.__version__
    physics = yaml.safe_load(meta["config"])
    assert set(physics) == set(study.PHYSICS_SECTIONS) - {"soil", "ground"}
    assert study.config_from_physics(physics) == study.config_from_physics(
        study.physics_config(cfg)
    )
    assert json_grid(meta) == {
        "speeds_kmh": [100.0, 200.0, 300.0],
        "wavelengths_m": [0.5, 1.0],
        "amplitudes_mm": [0.5, 1.0],
    }
    assert not list(tmp_path.glob(".*.tmp"))


def json_grid(meta):
    import json

    return json.loads(meta["study_grid"])


def test_config_from_physics_refuses_missing_or_extra_sections():
    phys = study.physics_config(hsrdyna.load_config())
    with pytest.raises(hsrdyna.ConfigError, match="missing: vehicle"):
        study.config_from_physics({k: v for k, v in phys.items() if k != "vehicle"})
    with pytest.raises(hsrdyna.ConfigError, match="extra: study"):
        study.config_from_physics({**phys, "study": {}})


def test_summary_step_writes_what_it_returns(fake_results, tmp_path):
    paths = [c.path(fake_results) for c in study.study_grid(GRID)]
    study.make_table(paths, tmp_path / "t.parquet", tmp_path / "t.csv")
    base = study.base_case(GRID).path(fake_results)
    text = study.write_summary(tmp_path / "t.parquet", base, tmp_path / "s" / "summary.md")
    assert (tmp_path / "s" / "summary.md").read_text(encoding="utf-8") == text
    assert "Resonant speeds" in text


def test_repro_report_written_only_when_identical(fake_results, tmp_path):
    ref = study.case_path(200, 1.0, 0.5, fake_results)
    report = tmp_path / "r" / "repro_check.txt"
    study.write_repro_report([(ref, ref)], report)
    assert report.read_text().startswith("reproducibility check: all variables bitwise identical")
    report.unlink()
    other = study.case_path(300, 1.0, 0.5, fake_results)
    with pytest.raises(study.ReproError):
        study.write_repro_report([(ref, other)], report)
    assert not report.exists()


def test_layout_names_every_study_file():
    layout = study.StudyLayout("out")
    case = Case(200.0, 1.0, 0.5)
    assert layout.case(case) == case.path("out")
    assert layout.table_parquet.as_posix() == "out/daf.parquet"
    assert layout.summary.as_posix() == "out/summary.md"
    assert [p.name for p in layout.figure(5)] == [
        "fig5_daf_wavelength.png",
        "fig5_daf_wavelength.pdf",
    ]
    assert layout.repro_case(case) == case.path("out/repro")
    assert study.StudyLayout().results.as_posix() == study.RESULTS == "results"


# --------------------------------------------------------------------------------------------
# Studies over any config key (study.axes), per-study folders, membership of case files
def _axes_config(**axes):
    return hsrdyna.load_config(
        overrides={
            "study.speeds_kmh": [200, 300],
            "study.wavelengths_m": [1.0],
            "study.amplitudes_mm": [0.5],
            "study.axes": axes,
        }
    )


def test_axis_values_name_every_case_path_and_round_trip():
    cfg = _axes_config(
        **{"vehicle.wheelset_mass": [2500, 1500.0, 1500], "solver.max_iterations": [40]}
    )
    grid = study.study_grid(cfg)
    assert len(grid) == 2 * 2  # duplicates count once
    path = grid[0].path("results").as_posix()
    assert path == (
        "results/cases/solver.max_iterations~40/vehicle.wheelset_mass~1500.0/speed_kmh~200/"
        "wavelength_m~1.0/amplitude_mm~0.5.nc"
    )
    for case in grid:
        assert study.parse_case_path(case.path("x")) == case
    assert grid[0].config(cfg).vehicle.wheelset_mass == 1500.0
    with pytest.raises(ValueError, match="not canonical"):
        study.parse_case_path(path.replace("~1500.0", "~1500.00"))


def test_default_study_paths_unchanged_without_axes():
    cfg = hsrdyna.load_config()
    grid = study.study_grid(cfg)
    assert grid == study.study_grid(cfg.study) and len(grid) == 496
    assert all(c.settings == () for c in grid)
    assert grid[0].path().as_posix() == (
        "results/cases/speed_kmh~100/wavelength_m~0.5/amplitude_mm~0.25.nc"
    )


@pytest.mark.parametrize(
    ("axes", "message"),
    [
        ({"vehicle.wheelset_mass": [-5.0]}, "study.axes.vehicle.wheelset_mass' = -5.0"),
        ({"vehicle.no_such_key": [1.0]}, "unknown config key 'vehicle.no_such_key'"),
        ({"solver.mode": ["sideways"]}, "study.axes.solver.mode' = 'sideways'"),
        ({"track.mesh.window_length": [10.0]}, "study.axes.track.mesh.window_length' = 10.0"),
    ],
)
def test_bad_axis_value_is_refused_naming_the_key(axes, message):
    with pytest.raises(hsrdyna.ConfigError, match=re.escape(message)):
        study.study_grid(_axes_config(**axes))


def test_check_cases_refuses_a_case_the_model_refuses_naming_case_and_key():
    cfg = hsrdyna.load_config(
        overrides={"irregularity.rough_length": 2.0, "study.wavelengths_m": [1.0, 100.0]}
    )
    with pytest.raises(hsrdyna.ConfigError, match=r"λ = 100.0 m.*irregularity.rough_length"):
        study.check_cases(cfg, study.study_grid(cfg))
    # an axis value that passes the schema but not the model is refused too
    cfg = _axes_config(**{"irregularity.rough_length": [25.0, 0.2]})
    with pytest.raises(hsrdyna.ConfigError, match="irregularity.rough_length = 0.2"):
        study.check_cases(cfg, study.study_grid(cfg))


def test_check_cases_is_quick_for_the_default_grid():
    import time

    cfg = hsrdyna.load_config()
    start = time.perf_counter()
    steps = study.check_cases(cfg, study.study_grid(cfg))
    assert time.perf_counter() - start < 2.0  # measured: 0.05 s for 496 cases
    assert len(steps) == 496


def test_batches_share_speed_and_non_excitation_axes():
    cfg = _axes_config(
        **{"vehicle.wheelset_mass": [1500, 2003], "irregularity.rough_length": [2.0, 4.0]}
    )
    grid = study.study_grid(cfg)
    # 2 masses x 2 speeds kernel groups, each with the 2 rough lengths: a group is never
    # split across jobs while it fits, and whole groups are packed into one job
    for size in (2, 3, 4, 16):
        where = {}
        for k, batch in enumerate(study.batches(grid, size)):
            assert len(batch) <= size
            for c in batch:
                where.setdefault(study.batch_key(c), set()).add(k)
        assert all(len(jobs) == 1 for jobs in where.values()) and len(where) == 4
    assert [len(b) for b in study.batches(grid, 16)] == [8]
    assert [len(b) for b in study.batches(grid, 4)] == [4, 4]
    assert [len(b) for b in study.batches(grid, 3)] == [2, 2, 2, 2]
    assert [len(b) for b in study.batches(grid, 1)] == [1] * 8
    # only missing cases are batched: a done neighbour never reruns
    assert study.batches(grid[1:2], 16) == [[grid[1]]]


def test_axis_columns_carry_the_unit_of_the_key():
    assert study.axis_column("vehicle.wheelset_mass") == ("vehicle.wheelset_mass_kg", "kg")
    assert study.axis_column("track.foundation.damping") == (
        "track.foundation.damping_N_s_per_m2",
        "N s/m^2",
    )
    assert study.axis_column("solver.max_iterations") == ("solver.max_iterations", "")


def test_layout_of_a_named_study_is_its_own_folder():
    cfg = hsrdyna.load_config(overrides={"study.name": "stiff"})
    layout = study.StudyLayout.of(cfg.study)
    assert layout.results.as_posix() == "results/stiff"
    assert layout.logs.as_posix() == "logs/stiff"
    assert layout.cases.as_posix() == "results/stiff/cases"
    default = study.StudyLayout.of(hsrdyna.load_config().study)
    assert default == study.StudyLayout()
    for bad in ("cases", "figures", "a/b", "../up", ""):
        with pytest.raises(hsrdyna.ConfigError, match="study.name"):
            config_from_dict({"study": {"name": bad}})


def _physics_case(tmp_path, cfg, case):
    """A fake case file recording the physics of ``case`` under ``cfg``."""
    ds = fake_case(**case.kwargs)
    ds.attrs["config"] = case_config_yaml(case.config(cfg))
    return write_fake(ds, case.path(tmp_path))


def test_table_refuses_a_case_of_other_physics_naming_the_file(tmp_path):
    cfg = _axes_config(**{"vehicle.wheelset_mass": [1500, 2003]})
    paths = [_physics_case(tmp_path, cfg, c) for c in study.study_grid(cfg)]
    df = study.make_table(paths, tmp_path / "t.parquet", tmp_path / "t.csv", cfg)
    assert list(df.columns[:2]) == ["vehicle.wheelset_mass_kg", "speed_kmh"]
    assert sorted(df["vehicle.wheelset_mass_kg"].unique()) == [1500.0, 2003.0]
    assert (
        study.read_daf_table(tmp_path / "t.parquet").attrs["units"]["vehicle.wheelset_mass_kg"]
        == "kg"
    )
    before = (tmp_path / "t.parquet").read_bytes()
    # one case recomputed with another foundation: refused by name, the old table stays
    other = cfg.replace({"track.foundation.stiffness": 7.0e7})
    _physics_case(tmp_path, other, study.study_grid(cfg)[1])
    with pytest.raises(study.CaseFileError, match=re.escape(str(paths[1]))) as err:
        study.make_table(paths, tmp_path / "t.parquet", tmp_path / "t.csv", cfg)
    assert "track.foundation.stiffness: file 70000000.0, study 60000000.0" in str(err.value)
    assert (tmp_path / "t.parquet").read_bytes() == before


def test_damaged_case_file_is_named_with_the_recovery(tmp_path):
    cfg = _axes_config()
    paths = [_physics_case(tmp_path, cfg, c) for c in study.study_grid(cfg)]
    paths[0].write_bytes(paths[0].read_bytes()[:300])
    (paths[0].parent / f".{paths[0].name}.abc123.tmp").write_bytes(b"")
    with pytest.raises(study.CaseFileError, match="delete it and run again") as err:
        study.make_table(paths, tmp_path / "t.parquet", tmp_path / "t.csv", cfg)
    assert str(paths[0]) in str(err.value)
    assert not (tmp_path / "t.parquet").exists()
    done, missing = [], []
    with pytest.raises(study.CaseFileError, match=re.escape(str(paths[0]))):
        done, missing = study.existing_case_files(cfg, study.study_grid(cfg), paths)
    # after the recipe (delete it) the file counts as missing, and the table step clears the
    # temporaries killed writes left behind
    paths[0].unlink()
    done, missing = study.existing_case_files(cfg, study.study_grid(cfg), paths)
    assert missing == study.study_grid(cfg)[:1] and len(done) == 1
    study.make_table(paths[1:], tmp_path / "t.parquet", tmp_path / "t.csv", cfg)
    assert not list(tmp_path.rglob("*.tmp"))


def test_case_coordinates_make_open_mfdataset_work(tmp_path):
    cfg = _axes_config(**{"vehicle.wheelset_mass": [1500, 2003]})
    paths = [_physics_case(tmp_path, cfg, c) for c in study.study_grid(cfg)]
    with xr.open_mfdataset(
        paths,
        combine="nested",
        concat_dim="case",
        join="outer",
        preprocess=study.case_coordinates,
        decode_times=False,
    ) as ds:
        assert ds["daf"].dims == ("case", "wheel")
        assert ds["vehicle.wheelset_mass_kg"].attrs["units"] == "kg"
        assert list(ds["speed_kmh"].values) == [200.0, 300.0, 200.0, 300.0]
        assert list(ds["vehicle.wheelset_mass_kg"].values) == [1500.0, 1500.0, 2003.0, 2003.0]


def test_workflow_config_files_merge_as_snakemake_with_the_package_reader(tmp_path):
    from hsrdyna.config.yamlio import read_yaml

    base = tmp_path / "base.yaml"
    base.write_text(
        "track:\n  foundation: {stiffness: 6.0e+7, damping: 6.0e+4}\nstudy:\n"
        "  speeds_kmh: [100, 200]\n"
    )
    over = tmp_path / "over.yaml"
    over.write_text("track:\n  foundation:\n    stiffness: 8e7\nstudy:\n  speeds_kmh: [300]\n")
    data = study.workflow_config_data([over, base], [over], {"study": {"batch_size": 2}})
    assert data["track"]["foundation"] == {"stiffness": 8e7, "damping": 6e4}  # 8e7 a number
    assert data["study"] == {"speeds_kmh": [300], "batch_size": 2}  # lists replaced
    assert study.workflow_config_data([over, base], [over], None, True)["study"] == {
        "speeds_kmh": [300]
    }
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(hsrdyna.ConfigError, match="not UTF-8"):
        study.read_config_files([binary])
    dup = tmp_path / "dup.yaml"
    dup.write_text("vehicle: {wheelset_mass: 1}\nvehicle: {wheelset_mass: 2}\n")
    try:
        read_yaml(dup.read_text())
    except Exception:  # noqa: BLE001 - the package reader refuses it: the workflow must too
        with pytest.raises(hsrdyna.ConfigError, match="dup.yaml"):
            study.read_config_files([dup])
    else:
        assert study.read_config_files([dup]) == read_yaml(dup.read_text())


def test_cli_solve_never_overwrites_another_studys_case(tmp_path):
    from hsrdyna.cli import main

    cfg = _axes_config()
    paths = [_physics_case(tmp_path, cfg, c) for c in study.study_grid(cfg)]
    before = [p.read_bytes() for p in paths]
    other = tmp_path / "other.yaml"
    other.write_text(
        "vehicle: {wheelset_mass: 1800.0}\n"
        "study: {speeds_kmh: [200, 300], wavelengths_m: [1.0], amplitudes_mm: [0.5]}\n"
    )
    for extra in ([], ["--missing"]):
        args = ["study-solve", "--config", str(other), "--results", str(tmp_path), *extra]
        assert main(args) == 2
    assert [p.read_bytes() for p in paths] == before


def test_cli_figures_refuse_a_study_with_axes_and_its_summary_is_over_the_axes(tmp_path, capsys):
    import pandas as pd

    from hsrdyna.cli import main

    cfg = tmp_path / "axes.yaml"
    cfg.write_text("study: {axes: {vehicle.wheelset_mass: [1500, 2500]}}\n")
    assert main(["figures", "--config", str(cfg), "--results", str(tmp_path)]) == 2
    assert "study.axes" in capsys.readouterr().err
    args = ["study-summary", "--config", str(cfg), "--results", str(tmp_path)]
    assert main(args) == 2  # no table yet: the one-line error
    assert "no results to read" in capsys.readouterr().err
    cols = ["vehicle.wheelset_mass_kg", "speed_kmh", "wavelength_m", "amplitude_mm", "wheel"]
    cols += ["daf", "max_contact_force_N", "min_contact_force_N", "static_wheel_load_N"]
    rows = [[m, 300.0, 1.0, 0.5, 1, 1.0 + m / 1e4, 9e4, 7e4, 8e4, False] for m in (1500, 2500)]
    study.write_daf_table(
        pd.DataFrame(rows, columns=[*cols, "contact_loss"]), tmp_path / "daf.parquet"
    )
    assert main(args) == 0
    text = (tmp_path / "summary.md").read_text()
    assert "| 2500 | 1 | 0.5 | 1.250 | 300 | 1 | 70.0 | 0 of 1 |" in text
    assert "critical speed" in text.lower()


def test_axis_summary_gives_the_largest_daf_of_each_combination(tmp_path):
    """The summary of a study over other axes: per combination of the axes other than the
    speed, the largest DAF over speeds and wheels, where, and the speeds with contact loss."""
    import pandas as pd

    rows = []
    for mass in (1500.0, 2500.0):
        for speed in (200.0, 300.0):
            for wheel in (1, 2):
                daf = 1.0 + mass / 1e4 + speed / 1e3 + wheel / 100
                rows.append(
                    [
                        mass,
                        speed,
                        wheel,
                        daf,
                        9e4,
                        3e4 if mass > 2e3 else 0.0,
                        8e4,
                        mass < 2e3 and speed > 250,
                    ]
                )
    cols = [
        "vehicle.wheelset_mass_kg",
        "speed_kmh",
        "wheel",
        "daf",
        "max_contact_force_N",
        "min_contact_force_N",
        "static_wheel_load_N",
        "contact_loss",
    ]
    df = pd.DataFrame(rows, columns=cols)
    text = study.axis_summary_markdown(df, "t")
    assert "Grid: 2 speeds (200 to 300 km/h) x 2 values of vehicle.wheelset_mass_kg" in text
    assert "| 1500 | 1.470 | 300 | 2 | 0.0 | 1 of 2 |" in text
    assert "| 2500 | 1.570 | 300 | 2 | 30.0 | 0 of 2 |" in text
    assert (
        "Largest DAF of the study: 1.570 (wheel 2, 300 km/h, vehicle.wheelset_mass_kg = 2500)"
        in text
    )
    study.write_daf_table(df, tmp_path / "t.parquet")
    written = study.write_axis_summary(tmp_path / "t.parquet", tmp_path / "s.md")
    assert (tmp_path / "s.md").read_text() == written
    with pytest.raises(ValueError, match="speed_kmh and wheel"):
        study.axis_summary_markdown(df.iloc[0:0])
