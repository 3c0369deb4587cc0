"""The ground force at observation points on discrete track: the subgrade force of the nearest
sleeper, ``-(k_f z_b + c_f dz_b/dt)`` (positive downward, into the ground)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import hsrdyna
from hsrdyna.kernels import abi
from hsrdyna.model.build import build_model
from hsrdyna.model.limits import UnresolvedInputWarning
from hsrdyna.outputs.observation import nearest_sleeper, split_observation
from hsrdyna.physics.supports import ground_support
from hsrdyna.physics.track import Mesh
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import pack_points, sleeper_ground_force
from hsrdyna.verification import discrete as D

DISCRETE = dict(D.DISCRETE_OVERRIDES)
#: a softer subgrade under car 1 at t = 0 (its front wheel just outside), so that the points'
#: k_f differ by section where the load is
SOFT = [
    {
        "start": -8.1,
        "end": 9.3,
        "sleepers": {"subgrade_stiffness": 3.0e7, "subgrade_damping": 6.0e4},
    }
]


@pytest.fixture(autouse=True)
def _quiet_unresolved():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnresolvedInputWarning)
        yield


def _model(over, amplitude=0.5):
    return build_model(hsrdyna.load_config(overrides={**DISCRETE, **over}), 200.0, 1.0, amplitude)


def _every_sleeper(over):
    """Every sleeper whose bay lies inside the mesh at t = 0 and inside the run."""
    m = _model(over, 0.0)
    cfg, nodes = m.config, m.mesh.nodes
    sl = cfg.track.sleepers
    s = sl.spacing
    j0 = np.ceil((nodes[0] + s / 2 - sl.first) / s - 1e-9)
    j1 = np.floor((nodes[-1] - s / 2 - sl.first) / s + 1e-9)
    pts = sl.first + np.arange(j0, j1 + 1) * s
    lo = m.train.wheel_offsets.min() - cfg.track.mesh.end_margin
    return [float(x) for x in pts[pts >= lo]]


@pytest.mark.parametrize("mode", ["window", "fixed"])
@pytest.mark.parametrize("sections", [[], SOFT])
def test_static_ground_force_at_every_sleeper_sums_to_the_train_load(mode, sections):
    over = {"train.cars": 2, "solver.mode": mode, "track.sections": sections}
    pts = _every_sleeper(over)
    m = _model({**over, "output.observation_points": pts}, 0.0)
    st = static_equilibrium(m)
    r = integrate(m, static=st)  # the t = 0 row is the static state
    h = split_observation(r.observation, len(pts), 2)
    total = h.ground_force[0].sum()
    load = st.contact_force.sum()
    # measured 4.7e-10 (window, 135 sleepers), 3.2e-10 (fixed, 271), with or without SOFT: the
    # deflection decays inside the mesh; a wrong k_f under a wheel would be off by far more
    assert abs(total - load) / load < 1e-6
    np.testing.assert_allclose(load, 8 * m.vehicle.static_wheel_load, rtol=1e-9)
    g = h.ground_force[0]
    assert g.max() > 0.1 * load / 8 and g.max() > -10 * g.min()  # downward under the wheels


def test_kernel_ground_force_is_the_nearest_sleepers_subgrade_force_in_a_fixed_run():
    over = {"solver.mode": "fixed", "output.sample_interval": None}
    m0 = _model(over)
    # under the wheels at the end, on or off a sleeper
    pts = [float(x) for x in m0.end_position + m0.vehicle.wheel_offsets + [0.05, 0.0, -0.1, 0.2]]
    m = _model({**over, "output.observation_points": pts})
    r = integrate(m)
    fin = r.final
    mesh = Mesh(m.mesh.offsets, fin.origin)
    want = []
    for x in pts:
        dof, kf, cf = ground_support(m.config.track, mesh, m.track_layout, x)
        want.append(-(kf * fin.u[dof] + cf * fin.v[dof]))
    want = np.array(want)
    got = split_observation(r.observation, len(pts), 1).ground_force[-1]
    assert np.all(np.abs(want) > 1e4)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_points_take_their_nearest_sleepers_section_values():
    m = _model({"track.sections": SOFT, "solver.mode": "fixed"})
    pts = np.array([-8.45, -8.3, 0.1, 8.8, 9.1, 9.5])  # sections are [start, end)
    packed = pack_points(m.config.track, pts)
    for p, x in enumerate(pts):
        _, kf, cf = ground_support(m.config.track, m.mesh, m.track_layout, float(x))
        assert (packed[abi.PT_KF, p], packed[abi.PT_CF, p]) == (kf, cf)
    np.testing.assert_array_equal(packed[abi.PT_KF] == 3.0e7, [0, 1, 1, 1, 0, 0])
    np.testing.assert_allclose(packed[abi.PT_SLEEPER], [-8.7, -8.1, 0.3, 8.7, 9.3, 9.3])


def test_kernel_ground_force_equals_numpy_functional_after_window_shifts():
    m0 = _model({"train.cars": 2})
    # near car 1's third wheel at the end (in the window at the last step)
    x = float(nearest_sleeper(m0.config.track, np.array([m0.end_position - 7.85]))[0]) + 0.1
    m = _model({"train.cars": 2, "output.observation_points": [x], "output.sample_interval": None})
    r = integrate(m)
    fin = r.final
    assert r.reinjections > 10
    packed = pack_points(m.config.track, np.array([x]))
    want = sleeper_ground_force(packed, fin.origin + m.mesh.offsets, m.track_layout, fin.u, fin.v)
    got = split_observation(r.observation, 1, 2).ground_force[-1]
    assert abs(want[0]) > 1e3
    np.testing.assert_allclose(got, want, rtol=1e-12)


def test_ground_force_is_zero_while_the_window_does_not_cover_the_point():
    pts = [44.1, 10.4]  # the window's front reaches the first, its rear passes the second
    m = _model({"output.observation_points": pts})
    r = integrate(m)
    g = split_observation(r.observation, 2, 1).ground_force
    s = m.config.track.sleepers.spacing
    shift = m.config.solver.reinjection_interval
    # the window's ends lie within one shift behind nodes + V t
    front = m.mesh.nodes[-1] + m.speed * r.time
    before = front < pts[0] + s / 2
    assert before.any() and np.all(g[before, 0] == 0.0)
    assert np.abs(g[~before, 0]).max() > 1e4
    rear = m.mesh.nodes[0] + m.speed * r.time - shift
    after = rear > pts[1] - s / 2 + 1e-9
    assert after.any() and np.all(g[after, 1] == 0.0)
    assert np.abs(g[~after, 1]).max() > 1e4


def test_window_ground_force_history_matches_the_fixed_mesh():
    x = 40.5
    hist = {}
    for mode in ("window", "fixed"):
        m = _model({"solver.mode": mode, "output.observation_points": [x]})
        r = integrate(m)
        hist[mode] = split_observation(r.observation, 1, 1).ground_force[:, 0]
    w, f = hist["window"], hist["fixed"]
    on = w != 0.0
    assert on.sum() > 100
    rms = np.sqrt(np.mean((w[on] - f[on]) ** 2)) / np.sqrt(np.mean(f[on] ** 2))
    assert rms < 1e-4, rms  # measured 3.9e-6 over 3539 samples (the brief asks for 1 %)


def test_simulate_on_discrete_track_labels_the_subgrade_force():
    cfg = hsrdyna.load_config(overrides={**DISCRETE, "output.observation_points": [40.5]})
    ds = hsrdyna.simulate(cfg, speed_kmh=200.0, wavelength_m=1.0, amplitude_mm=0.5, progress=False)
    g = ds["ground_force"]
    assert g.attrs["positive"] == "down"
    assert "k_f z_b + c_f dz_b/dt" in g.attrs["comment"] and "0.6 m bay" in g.attrs["comment"]
    assert float(g.max()) > 1e4
