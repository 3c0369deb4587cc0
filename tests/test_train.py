"""Trains of several cars and the observation outputs (docs/model.md, "Trains").

Tolerances come from the measured studies of docs/verification.md ("Trains and observation
outputs"): every number quoted there was measured by the same computation as the test.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hsrdyna
from hsrdyna.errors import ConfigError
from hsrdyna.model.build import build_model
from hsrdyna.outputs.observation import GROUND_BAY, observation_row, split_observation
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _quiet_unresolved():
    import warnings

    from hsrdyna.model.limits import UnresolvedInputWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnresolvedInputWarning)
        yield


def _model(overrides, speed=200.0, wavelength=1.0, amplitude=0.5):
    return build_model(hsrdyna.load_config(overrides=overrides), speed, wavelength, amplitude)


def test_train_layout_numbers_wheels_from_the_front():
    m = _model({"train.cars": 3})
    tr = m.train
    assert tr.n_wheels == 12 and tr.n_cars == 3
    d = m.vehicle.wheel_offsets
    np.testing.assert_array_equal(tr.wheel_offsets[:4], d)
    np.testing.assert_allclose(tr.wheel_offsets[8:], d - 50.0)
    assert np.all(np.diff(tr.wheel_offsets) < 0)
    # the window covers the train with the single car's margins
    nodes = m.mesh.nodes
    assert nodes[-1] - d.max() >= 30.0 - d.max() - 1e-9
    assert (tr.wheel_offsets.min() - nodes[0]) >= 30.0 - d.max() - 1e-9


def test_train_output_covers_every_wheel_car_and_bogie():
    ds = hsrdyna.simulate(
        hsrdyna.load_config(overrides={"train.cars": 2, "output.observation_points": [30.0]}),
        speed_kmh=200.0,
        wavelength_m=1.0,
        amplitude_mm=0.5,
        progress=False,
    )
    assert ds.sizes["wheel"] == 8 and ds.sizes["car"] == 2 and ds.sizes["bogie"] == 4
    assert list(ds.wheel.values) == list(range(1, 9))
    assert ds.daf.dims == ("wheel",) and np.all(ds.daf.values > 1.0)
    assert ds.ground_force.dims == ("time", "point")
    assert ds.car_body_acceleration.dims == ("time", "car")
    assert ds.bogie_acceleration.dims == ("time", "bogie")
    assert (
        "zero" in ds.ground_force.attrs["comment"] or "0 before" in ds.ground_force.attrs["comment"]
    )


def test_identical_cars_on_smooth_stiff_track_respond_identically():
    """Round-off at first; over the run the start-up transient's rail waves reach the other
    cars (measured 3.7e-6 P0 with three cars, docs/verification.md)."""
    # a foundation so stiff that the rail bowl (1/beta = 0.07 m) does not reach the next car
    m = _model(
        {"train.cars": 3, "track.foundation.stiffness": 1e12, "solver.allow_unresolved": True},
        amplitude=0.0,
    )
    r = integrate(m)
    P0 = m.vehicle.static_wheel_load
    f = r.contact_force
    for c in (1, 2):
        d = np.abs(f[:, 4 * c : 4 * c + 4] - f[:, :4]).max(axis=1) / P0
        assert d[:5].max() < 1e-12
        assert d.max() < 1e-5


def test_identical_cars_on_the_default_track_interact_through_the_rail():
    """The same check on the default track fails: the cars' rail bowls overlap."""
    m = _model({"train.cars": 2}, amplitude=0.0)
    r = integrate(m)
    f = r.contact_force
    assert np.abs(f[:, 4:] - f[:, :4]).max() / m.vehicle.static_wheel_load > 1e-4


def _superposition(car_length):
    pts = [40.0, 45.0]
    base = {"output.observation_points": pts, "train.car_length": car_length}
    m = _model({**base, "train.cars": 2}, speed=250.0, amplitude=0.1)
    r = integrate(m)
    m1 = _model({**base, "scenario.run_out": 5.0 + car_length}, speed=250.0, amplitude=0.1)
    r1 = integrate(m1)
    assert r.min_contact_force.min() > 0  # no contact loss
    ks = round(car_length / m.speed / (r.time[1] - r.time[0]))
    n = r.time.size
    g = split_observation(r.observation, 2, 2).ground_force
    g1 = split_observation(r1.observation, 2, 1).ground_force
    s = np.zeros_like(g)
    for c in range(2):
        s[c * ks :] += g1[: n - c * ks]
    return np.abs(g - s).max() / np.abs(g).max()


def test_cars_far_apart_superpose_as_shifted_single_car_ground_forces():
    # measured 1.9e-4 at 50 m (the single car's start-up transient and re-injection)
    assert _superposition(50.0) < 1e-3


def test_cars_25_m_apart_do_not_superpose_exactly():
    # measured 1.1e-2: neighbouring wheels of adjacent cars are 3.3 m apart
    assert _superposition(25.0) > 5e-3


@pytest.mark.parametrize("mode", ["fixed", "window"])
def test_static_ground_force_sums_to_the_train_load(mode):
    cfg = hsrdyna.load_config(overrides={"train.cars": 2, "solver.mode": mode})
    m = build_model(cfg, 200.0, 1.0, 0.0)
    st = static_equilibrium(m)
    nodes = m.mesh.nodes
    pts = np.arange(nodes[0] + GROUND_BAY / 2, nodes[-1] - GROUND_BAY / 2, GROUND_BAY)
    z = np.zeros_like(st.rail)
    row = observation_row(pts, nodes, st.rail, z, z, st.vehicle * 0, 2, cfg.track.foundation)
    total = row[2 * pts.size : 3 * pts.size].sum()
    load = st.contact_force.sum()
    assert abs(total - load) / load < 1e-6
    # the train's weight on the rail: bodies, bogies and wheelsets of both cars (half model)
    np.testing.assert_allclose(load, 8 * m.vehicle.static_wheel_load, rtol=1e-9)


def test_kernel_observation_equals_numpy_functional():
    pts = [40.0, 47.3]
    m = _model({"train.cars": 2, "output.observation_points": pts, "output.sample_interval": None})
    r = integrate(m)
    fin = r.final
    nodes = fin.origin + m.mesh.offsets
    row = observation_row(
        np.array(pts), nodes, fin.u, fin.v, fin.a, fin.qdd, 2, m.config.track.foundation
    )
    assert np.all(row[:6] != 0.0)
    np.testing.assert_allclose(r.observation[-1], row, rtol=1e-10, atol=1e-12 * np.abs(row).max())


def test_observation_is_zero_before_the_window_arrives():
    m = _model({"output.observation_points": [44.0]})
    r = integrate(m)
    h = split_observation(r.observation, 1, 1)
    front = m.mesh.offsets[-1] + m.speed * r.time  # window front (re-injected every 1 m)
    before = front < 44.0 - GROUND_BAY / 2 - 1.0
    assert before.any() and np.all(h.ground_force[before] == 0.0)
    assert np.abs(h.ground_force[~before]).max() > 1e3


def test_one_solve_corrector_agrees_with_the_columns_on_one_car():
    """Measured: 5.7e-14 over the first 50 steps (round-off of one step), 1.1e-9 over the
    whole base case of 21 906 steps with contact loss (round-off accumulated)."""
    m = _model({"output.sample_interval": None})
    a = integrate(m, corrector="columns")
    b = integrate(m, corrector="solve")
    d = np.abs(a.contact_force - b.contact_force).max(axis=1) / np.abs(a.contact_force).max()
    assert d[:50].max() < 1e-12
    assert d.max() < 1e-8
    assert np.abs(a.final.u - b.final.u).max() <= 1e-8 * np.abs(a.final.u).max()
    assert d[-1] != 0.0 or d.max() != 0.0  # two different formulations, not one path


@pytest.mark.parametrize(
    "overrides, key",
    [
        ({"train.cars": 0}, "train.cars"),
        ({"train.cars": 2.5}, "train.cars"),
        ({"train.cars": True}, "train.cars"),
        ({"train.cars": 2, "train.car_length": 20.0}, "train.car_length"),
        ({"train.cars": 2, "train.window_length": 70.0}, "train.window_length"),
        ({"train.cars": 2, "train.vehicles": [{}]}, "train.vehicles"),
        ({"output.observation_points": [5000.0]}, "output.observation_points.0"),
        ({"output.observation_points": [-40.0]}, "output.observation_points.0"),
        ({"output.observation_points": [30.0, 30.0]}, "output.observation_points.1"),
    ],
)
def test_bad_train_input_is_refused_naming_the_key(overrides, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        hsrdyna.simulate(
            hsrdyna.load_config(overrides=overrides),
            speed_kmh=200.0,
            wavelength_m=1.0,
            amplitude_mm=0.5,
            progress=False,
        )


@pytest.mark.parametrize(
    "setting, key",
    [
        ("train.cars=0", "train.cars"),
        ("train.cars=1.5", "train.cars"),
        ("train.car_length=10", "train.car_length"),
        ("output.observation_points=[30, 30]", "output.observation_points.1"),
    ],
)
def test_cli_refuses_bad_train_input_without_a_file(tmp_path, setting, key):
    out = tmp_path / "case.nc"
    extra = ["--set", "train.cars=2"] if "car_length" in setting else []
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "hsrdyna.cli",
            "run",
            *extra,
            "--set",
            setting,
            "--speed-kmh",
            "200",
            "--wavelength-m",
            "1",
            "--amplitude-mm",
            "0.5",
            "--output",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 2, proc.stderr
    assert key in proc.stderr
    assert not out.exists() and not list(tmp_path.iterdir())


@pytest.mark.parametrize("name", ["paper", "ice3_intermediate", "manchester_benchmark"])
def test_vehicle_data_set_loads_and_runs(name):
    path = ROOT / "config" / "vehicles" / f"{name}.yaml"
    text = path.read_text()
    assert "Source" in text or "source" in text
    cfg = hsrdyna.load_config(path, overrides={"irregularity.rough_length": 5.0})
    ds = hsrdyna.simulate(cfg, speed_kmh=250.0, wavelength_m=2.0, amplitude_mm=0.2, progress=False)
    assert np.all(np.isfinite(ds.daf.values)) and np.all(ds.daf.values > 1.0)


def test_paper_vehicle_file_is_the_default():
    cfg = hsrdyna.load_config(ROOT / "config" / "vehicles" / "paper.yaml")
    assert cfg == hsrdyna.load_config()


def test_cars_may_differ_per_car_entries():
    cfg = hsrdyna.load_config(
        overrides={"train.cars": 3, "train.vehicles": [{"car_body_mass": 40000.0}, {}, {}]}
    )
    m = build_model(cfg, 200.0, 1.0, 0.5)
    P0 = m.train.static_wheel_load
    assert P0[0] > P0[4] and P0[4] == P0[8] == m.vehicle.static_wheel_load
    st = static_equilibrium(m)
    np.testing.assert_allclose(st.contact_force.sum(), P0.sum(), rtol=1e-9)


@pytest.mark.parametrize(
    "speed, wavelength, amplitude",
    [(v, lam, a) for v in (100.0, 400.0) for lam in (0.5, 2.0) for a in (0.25, 1.0)],
)
def test_two_car_window_matches_the_long_fixed_mesh(speed, wavelength, amplitude):
    """Measured: at most 0.028 % (400 km/h, 0.5 m, 1 mm) over the default grid's corners."""
    daf = {}
    for mode in ("window", "fixed"):
        m = _model({"train.cars": 2, "solver.mode": mode}, speed, wavelength, amplitude)
        daf[mode] = integrate(m).max_contact_force / m.train.static_wheel_load
    assert np.abs(daf["window"] / daf["fixed"] - 1).max() < 0.005
