"""Receivers in a case: sources recorded in the kernel, the refusals, the chain to the measures
(docs/ground_vibration.md)."""

from __future__ import annotations

import numpy as np
import pytest

import hsrdyna
from hsrdyna.config.loader import config_from_dict
from hsrdyna.errors import ConfigError
from hsrdyna.model.build import build_model, check_model
from hsrdyna.model.ground import source_positions
from hsrdyna.outputs.receivers import split_sources
from hsrdyna.solver.newmark import integrate

SHORT = {"irregularity": {"rough_length": 100.0}, "output": {"sample_interval": 1e-3}}
CASE = {"speed_kmh": 200.0, "wavelength_m": 2.0, "amplitude_mm": 0.5}


def _cfg(extra: dict | None = None, receivers=((68.0, 8.0),)):
    d = {
        **SHORT,
        "output": {**SHORT["output"], "observation_points": [34.5, 36.3]},
        "ground": {"receivers": [{"x": x, "y": y} for x, y in receivers]},
    }
    for k, v in (extra or {}).items():
        d.setdefault(k, {}).update(v)
    return config_from_dict(d)


def test_sources_are_the_bays_or_sleepers_of_the_zone():
    cfg = _cfg({"ground": {"source_zone": {"start": 10.0, "end": 130.0}}})
    x = source_positions(cfg, np.array([-1.0, 1.0]), 40.0)
    assert np.allclose(x, 0.3 + 0.6 * np.arange(17, 216))  # bays [x - 0.3, x + 0.3] inside
    cfg = _cfg(
        {
            "ground": {"source_zone": {"start": 10.0, "end": 130.0}},
            "track": {"support": "discrete", "mesh": {"fine_element_size": 0.2}},
            "solver": {"reinjection_interval": 1.2},
        }
    )
    x = source_positions(cfg, np.array([-1.0, 1.0]), 40.0)
    sl = cfg.track.sleepers
    assert np.allclose(np.diff(x), sl.spacing)
    assert x[0] - sl.spacing / 2 >= 10.0 - 1e-9 and x[-1] + sl.spacing / 2 <= 130.0 + 1e-9
    assert x[0] - 1.5 * sl.spacing < 10.0 and x[-1] + 1.5 * sl.spacing > 130.0
    # automatic zone: end_margin ahead of the leading wheel at t = 0 to behind the trailing
    # wheel at the end
    cfg = _cfg()
    case = check_model(cfg, **CASE, warn=False)
    m = cfg.track.mesh.end_margin
    d = case.train.wheel_offsets
    xs = np.asarray(case.source_x)
    assert xs[0] - 0.3 >= d.max() + m - 1e-9 and xs[0] - 0.9 < d.max() + m
    assert xs[-1] + 0.3 <= case.end_position + d.min() - m + 1e-9


def test_no_receivers_no_sources(cfg):
    case = check_model(cfg, 200.0, 1.0, 0.5, warn=False)
    assert case.source_x == ()


def test_receivers_leave_the_rest_of_the_case_bitwise_unchanged():
    """The sources are extra observation points: the user's points, the wheels and the cars
    are recorded exactly as without them, and each source records the ground force per rail
    that an observation point at the same place records."""
    plain = config_from_dict(
        {**SHORT, "output": {**SHORT["output"], "observation_points": [34.5, 36.3]}}
    )
    with_r = _cfg()
    m0, m1 = build_model(plain, **CASE), build_model(with_r, **CASE)
    assert m0.source_x == () and len(m1.source_x) > 10
    r0, r1 = integrate(m0), integrate(m1)
    r1s, force = split_sources(r1, 2, len(m1.source_x))
    assert np.array_equal(r0.contact_force, r1s.contact_force)
    assert np.array_equal(r0.observation, r1s.observation)
    # the point at 34.5 m = 0.3 + 0.6 * 57 is also a source
    j = int(np.argmin(np.abs(np.asarray(m1.source_x) - 34.5)))
    assert m1.source_x[j] == pytest.approx(34.5)
    g = r0.observation[:, 2 * 2 + 0]
    assert np.abs(force[:, j] - g).max() <= 1e-9 * np.abs(g).max() and np.abs(g).max() > 1e4
    # static part included: a source far from the train at the end carries ~0, one under it
    # at rest at t = 0 is not in the zone (automatic zone starts ahead of the train)
    assert np.all(np.isfinite(force))


def test_speed_ratio_refused_before_the_solve_naming_both():
    c_min = hsrdyna.soil.lowest_wave_speed(None)
    v_kmh = 0.4 * c_min * 3.6 * 1.01
    cfg = _cfg({"ground": {"receivers": [{"x": 68.0, "y": 8.0}]}})
    with pytest.raises(ConfigError) as e:
        check_model(cfg, v_kmh, 2.0, 0.5, warn=False)
    text = str(e.value)
    assert "ground.max_speed_ratio = 0.4" in text and "c_min" in text and "soil.layers" in text
    assert "solver.allow_unresolved" in text
    ok = _cfg({"solver": {"allow_unresolved": True}})
    case = check_model(ok, v_kmh, 2.0, 0.5, warn=False)
    assert any("ground.max_speed_ratio" in w for w in case.warnings)
    # just below the limit: accepted
    check_model(cfg, 0.4 * c_min * 3.6 * 0.99, 2.0, 0.5, warn=False)


@pytest.mark.parametrize(
    "receivers, key",
    [
        (((68.0, 0.5),), "y < 1 m"),
        (((5.0, 8.0),), "outside the valid zone"),
        (((68.0, 60.0),), "outside the valid zone"),
    ],
)
def test_receiver_outside_the_valid_zone_refused(receivers, key):
    with pytest.raises(ConfigError) as e:
        check_model(_cfg(receivers=receivers), **CASE, warn=False)
    assert "ground.receivers[0]" in str(e.value) and key in str(e.value)


def test_huge_source_count_refused_before_allocation():
    cfg = _cfg(
        {"ground": {"source_zone": {"start": -1e6, "end": 1e6}}, "output": {"max_memory_mb": 200}}
    )
    with pytest.raises(ConfigError) as e:
        check_model(cfg, **CASE, warn=False)
    assert "ground.source_zone" in str(e.value) and "output.max_memory_mb" in str(e.value)


def test_sources_carry_the_whole_static_train_load():
    """Static part included, both rails: at low speed on a smooth track, the source loads
    2 F_j summed over the zone equal the weight on all wheels of both rails (2 Σ P0) while the
    car is well inside the zone (the track's deflection has died out at the zone's ends)."""
    cfg = _cfg()
    model = build_model(cfg, 20.0, 2.0, 0.0)
    run, force = split_sources(integrate(model), 2, len(model.source_x))
    p0 = 2 * 4 * model.vehicle.static_wheel_load  # both rails, 4 wheels
    d = model.vehicle.wheel_offsets
    xs = np.asarray(model.source_x)
    x_car = model.speed * run.time
    inside = (x_car + d.min() - 15 > xs[0]) & (x_car + d.max() + 15 < xs[-1])
    assert inside.sum() > 10
    total = 2 * force[inside].sum(axis=1)
    assert np.allclose(total, p0, rtol=2e-3), (total.min() / p0, total.max() / p0)


def test_slow_train_gives_the_quasi_static_moving_boussinesq_field():
    """The whole chain (the kernel's recorded forces -> sources x 2 -> the soil table -> the
    receiver velocity, integrated to a displacement) against Boussinesq's static field of the
    wheel loads moving at 18 km/h (V / c_min = 0.02), with the hysteretic soil's low-frequency
    factor 1 / (1 + 2 i beta): measured 2.7e-3 at 8 m and 3.2e-3 at 16 m while the car is within
    20 m of the receiver (3.4e-2 and 2.9e-2 without the factor)."""
    import warnings

    from hsrdyna.outputs.receivers import receiver_dataset

    cfg = config_from_dict(
        {
            "irregularity": {"kind": "none", "rough_start": 20.0, "rough_length": 100.0},
            "output": {"sample_interval": 4e-3, "snapshot_times": []},
            "solver": {"time_step": 2e-4, "allow_unresolved": True},
            "ground": {"receivers": [{"x": 70.0, "y": 8.0}, {"x": 70.0, "y": 16.0}]},
        }
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = build_model(cfg, 18.0)
    run, force = split_sources(integrate(model), 0, len(model.source_x))
    ds = receiver_dataset(model, run.time, force)
    t = ds.receiver_time.values
    dt, n, v = t[1] - t[0], t.size, model.speed
    layer = cfg.soil.layers[0]
    mu = layer.density * layer.shear_wave_speed**2
    cs2, cp2 = layer.shear_wave_speed**2, layer.compression_wave_speed**2
    nu = (cp2 - 2 * cs2) / (2 * (cp2 - cs2))
    d, p0 = model.vehicle.wheel_offsets, model.vehicle.static_wheel_load
    sx = np.asarray(model.source_x)
    f = np.fft.rfftfreq(n, dt)
    fac = np.where(f > 0, 1 / (1 + 2j * layer.damping_ratio), 1.0)
    xw = v * t[:, None] + d[None, :]
    inside = (xw >= sx[0] - 0.3) & (xw <= sx[-1] + 0.3)  # the wheels over the source zone
    near = np.abs(v * t - 70.0) < 20.0
    for i, y in enumerate(ds.receiver_y.values):
        r = np.hypot(xw - 70.0, y)
        u_static = (inside * 2 * p0 * (1 - nu) / (2 * np.pi * mu * r)).sum(axis=1)
        u_ref = np.fft.irfft(np.fft.rfft(u_static) * fac, n)
        u = -np.cumsum(ds.receiver_velocity.values[:, i]) * dt  # positive down
        err = np.abs(u[near] - u_ref[near]).max() / np.abs(u_ref[near]).max()
        assert err < 1e-2, (y, err)


def test_coarse_sample_interval_refused_with_receivers():
    with pytest.raises(ConfigError) as e:
        check_model(_cfg({"output": {"sample_interval": 5e-3}}), **CASE, warn=False)
    assert "output.sample_interval" in str(e.value) and "100 Hz" in str(e.value)


def test_case_file_table_and_figures(tmp_path):
    """The receivers in the NetCDF file, the study's receivers table and both figures."""
    import xarray as xr

    from hsrdyna.cli.run import case_summary, format_table
    from hsrdyna.outputs.dataset import write_netcdf
    from hsrdyna.plot.receivers import receiver_study_figure, receivers_figure
    from hsrdyna.study.receivers import receiver_table

    ds = hsrdyna.simulate(_cfg(receivers=((68.0, 8.0), (68.0, 16.0))), **CASE, progress=False)
    assert "one-way" in ds.attrs["ground_coupling"]
    assert ds.receiver_velocity.dims == ("receiver_time", "receiver")
    assert np.all(np.diff(ds.receiver_vdb.values) < 0)  # farther is quieter
    assert "receivers (criterion 72 VdB" in format_table(ds)
    assert len(case_summary(ds)["ground"]["receivers"]) == 2
    path = write_netcdf(ds, tmp_path / "case.nc")
    with xr.open_dataset(path) as back:
        assert np.array_equal(back.receiver_vdb.values, ds.receiver_vdb.values)
    tab = receiver_table([path])
    assert list(tab.receiver_y) == [8.0, 16.0]
    assert np.allclose(tab.receiver_vdb_margin, tab.receiver_vdb - 72.0)
    receivers_figure(ds)
    receiver_study_figure(tab)


def test_batched_kernel_records_the_sources_bitwise_as_one_at_a_time():
    from hsrdyna.solver.batch import batch_groups, integrate_many

    cfg = _cfg()
    models = [build_model(cfg, 200.0, 2.0, a) for a in (0.3, 0.5)]
    assert batch_groups(models) == [[0, 1]]
    runs = integrate_many(models)
    for m, run in zip(models, runs, strict=True):
        assert np.array_equal(run.observation, integrate(m).observation)
