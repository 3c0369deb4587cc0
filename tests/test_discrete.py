"""Discrete supports (rail pad - sleeper - ballast - subgrade) and track sections."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from hsrdyna.cli import main
from hsrdyna.config.loader import load_config
from hsrdyna.errors import ConfigError
from hsrdyna.kernels import abi
from hsrdyna.model.build import build_model
from hsrdyna.physics.receptance import pinned_pinned_frequency, track_receptance
from hsrdyna.physics.supports import assemble_track, discrete_window_mesh, ground_support
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import carry_map, track_segments
from hsrdyna.steady.coupled import linear_steady_state, steady_state_grid
from hsrdyna.verification import discrete as D

DISCRETE = dict(D.DISCRETE_OVERRIDES)


def _cfg(**over):
    return load_config(None, {**DISCRETE, **over})


# --- configuration and bad input -------------------------------------------------------------
def test_default_track_is_continuous_with_no_sections():
    t = load_config(None).track
    assert t.support == "continuous" and t.sections == ()
    assert t.sleepers.spacing == 0.6 and t.sleepers.pad_stiffness == 6.5e7


def test_fine_element_not_dividing_spacing_is_refused_naming_allowed_sizes():
    with pytest.raises(
        ConfigError, match="fine_element_size.*allowed fine element sizes: 0.6, 0.3, 0.2, 0.15"
    ):
        load_config(None, {**DISCRETE, "track.mesh.fine_element_size": 0.25})


def test_reinjection_interval_not_whole_bays_is_refused():
    with pytest.raises(ConfigError, match="solver.reinjection_interval.*whole sleeper bays"):
        load_config(None, {**DISCRETE, "solver.reinjection_interval": 0.9})


@pytest.mark.parametrize(
    "sections, match",
    [
        ([{"start": 10.0, "end": 5.0}], r"track.sections\[0\].*must end after it starts"),
        ([{"start": 0.0, "end": 5.0}, {"start": 4.0, "end": 6.0}], r"sections\[1\].*overlaps"),
        (
            [{"start": 0.0, "end": 5.0, "foundation": {"stiffness": 1e8}}],
            r"sections\[0\].foundation.*discrete",
        ),
        (
            [{"start": 0.0, "end": 5.0, "sleepers": {"pad_stiffness": -1.0}}],
            r"sections\[0\].sleepers.pad_stiffness",
        ),
    ],
)
def test_bad_sections_are_refused(sections, match):
    with pytest.raises(ConfigError, match=match):
        load_config(None, {**DISCRETE, "track.sections": sections})


def test_section_outside_the_run_is_refused_before_any_allocation():
    cfg = _cfg(**{"track.sections": [{"start": -80.0, "end": -60.0}]})
    with pytest.raises(ConfigError, match=r"track.sections\[0\].*outside the run"):
        build_model(cfg, 200.0, 1.0, 0.5)


@pytest.mark.parametrize("value", [-1.0, float("nan")])
def test_negative_or_nan_support_value_is_refused(value):
    with pytest.raises(ConfigError, match="track.sleepers.ballast_stiffness"):
        load_config(None, {**DISCRETE, "track.sleepers.ballast_stiffness": value})


def test_zero_sleeper_mass_with_ballast_is_refused():
    with pytest.raises(ConfigError, match="track.sleepers.sleeper_mass.*massless sleeper"):
        load_config(None, {**DISCRETE, "track.sleepers.sleeper_mass": 0.0})


def test_steady_state_solver_refuses_discrete_track_naming_the_key():
    cfg = _cfg()
    with pytest.raises(ConfigError, match="track.support"):
        linear_steady_state(cfg, 200.0, 1.0, 0.5)
    with pytest.raises(ConfigError, match="track.support"):
        steady_state_grid(cfg, [200.0], [1.0], [0.5])


def test_cli_run_discrete_with_default_mesh_exits_2_and_writes_no_file(tmp_path, capsys):
    out = tmp_path / "case.nc"
    code = main(
        [
            "run",
            "--set",
            "track.support=discrete",
            "--set",  # set explicitly, the default mesh is still checked (issue 23)
            "track.mesh.fine_element_size=0.25",
            "--set",
            "solver.reinjection_interval=1.0",
            "--speed-kmh",
            "200",
            "--wavelength-m",
            "1",
            "--amplitude-mm",
            "0.5",
            "--output",
            str(out),
        ]
    )
    assert code == 2
    err = capsys.readouterr().err
    assert "track.mesh.fine_element_size" in err and "reinjection_interval" in err
    assert list(tmp_path.iterdir()) == []


def test_cli_steady_discrete_exits_2(capsys):
    args = ["steady", "--speed-kmh", "200", "--wavelength-m", "1", "--amplitude-mm", "0.5"]
    sets = [x for k, v in DISCRETE.items() for x in ("--set", f"{k}={v}")]
    assert main([*args, *sets]) == 2
    assert "track.support" in capsys.readouterr().err


# --- layout, window map, assembly --------------------------------------------------------------
def test_layout_interleaves_supports_and_has_bandwidth_5():
    cfg = _cfg()
    m = build_model(cfg, 200.0, 1.0, 0.5)
    lay = m.layout
    assert m.track.K.shape[0] - 1 == 5
    xs = m.mesh.nodes[lay.sleeper_node]
    r = (xs - 0.3) / 0.6
    assert np.allclose(r, np.round(r), atol=1e-9)  # nodes on the sleepers x_j = 0.3 + 0.6 j
    assert np.allclose(np.diff(xs), 0.6)  # a sleeper at every 0.6 m of the window
    assert np.all(lay.sleeper_dof == lay.rail_dof[lay.sleeper_node] + 2)
    assert lay.n_dof == 2 * m.mesh.n_nodes + 2 * lay.sleeper_node.size
    shear = _cfg(**{"track.sleepers.ballast_shear_stiffness": 1e7})
    tr, _ = assemble_track(m.mesh, shear.track)
    assert tr.K.shape[0] - 1 == 6  # neighbouring ballast DOFs 6 apart (2 elements per bay)


def test_carry_map_moves_sleeper_states_with_their_sleeper():
    cfg = _cfg()
    m = build_model(cfg, 200.0, 1.0, 0.5)
    lay, off = m.layout, m.mesh.offsets
    carry = carry_map(lay, off, 1.2)
    for j, p in enumerate(lay.sleeper_node):
        c = carry[lay.sleeper_dof[j]]
        if c == abi.CARRY_REST:
            assert off[p] + 1.2 > off[-1] - 1e-9  # only sleepers entering at the front
        else:
            q = lay.sleeper_node[np.flatnonzero(lay.sleeper_dof == c)[0]]
            assert off[q] == pytest.approx(off[p] + 1.2)
            assert carry[lay.sleeper_dof[j] + 1] == c + 1
    assert np.all(carry[lay.rail_dofs] == abi.CARRY_RAIL)
    assert (carry == abi.CARRY_REST).sum() == 2 * 2  # two sleepers enter per 1.2 m shift


def test_static_equilibrium_support_forces_carry_the_wheel_loads():
    m = build_model(_cfg(), 200.0, 1.0, 0.0)
    st = static_equilibrium(m)
    tr = m.config.track.sleepers
    zb = st.rail[m.layout.ballast_dof]
    assert np.isclose(-(tr.subgrade_stiffness * zb).sum(), st.contact_force.sum(), rtol=1e-9)
    assert np.allclose(st.contact_force, m.vehicle.static_wheel_load, rtol=1e-3)


def test_ground_support_finds_the_nearest_sleeper():
    m = build_model(_cfg(), 200.0, 1.0, 0.0)
    dof, kf, cf = ground_support(m.config.track, m.mesh, m.layout, 0.4)
    j = np.flatnonzero(m.layout.ballast_dof == dof)[0]
    assert m.mesh.nodes[m.layout.sleeper_node[j]] == pytest.approx(0.3)
    assert (kf, cf) == (7.75e7, 3.115e4)


# --- verification --------------------------------------------------------------------------
def test_pinned_pinned_frequency_within_1_percent_on_the_default_mesh():
    t = D.pinned_pinned_check(_cfg())
    assert t.passed.all(), t
    assert abs(t.rel_diff.iloc[0]) < 0.005  # measured 0.39 % with two elements per bay


def test_static_deflection_tends_to_winkler_with_k_series_over_s_fixed():
    t = D.continuous_limit_check(_cfg())
    assert t.passed.all(), t
    assert t.rel_diff.abs().iloc[:2].max() < 0.005  # measured 0.21-0.39 % at s = 0.6 m
    assert t.rel_diff.abs().iloc[-2:].max() < 1e-4  # s = 0.06 m


def test_static_load_at_a_stiffness_step_matches_long_mesh_and_each_side():
    t = D.section_step_check(_cfg())
    assert t.passed.all(), t


def test_smooth_rail_force_peaks_at_v_over_s_and_its_amplitude_converges():
    t = D.sleeper_passing_check(_cfg(), speed_kmh=200.0)
    assert t.passed.all(), t
    assert np.allclose(t.peak_hz, t.v_over_s_hz, rtol=0.01)


def test_window_matches_long_fixed_mesh_on_discrete_track_one_corner():
    from hsrdyna.verification.settings import VerificationCase

    t = D.window_vs_fixed_discrete_case(load_config(None), VerificationCase(400.0, 2.0, 1.0))
    assert (t.rel_diff.abs() <= t.tolerance).all(), t
    assert (t.rms_force_diff_rel_P0 <= t.rms_tolerance).all(), t


def test_window_through_track_sections_matches_the_fixed_mesh():
    # 24.3 m and 30.3 m are sleeper positions: a sleeper on a boundary belongs to one section
    # at every position of the window
    sec = [
        {"start": 24.3, "end": 30.3, "sleepers": {"pad_stiffness": 1.5e8}},
        {
            "start": 30.3,
            "end": 120.0,
            "sleepers": {"pad_stiffness": 2.6e8, "ballast_stiffness": 5.5e8},
        },
    ]
    cfg = _cfg(**{"track.sections": sec, "irregularity.rough_length": 5.0})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mw = build_model(cfg, 250.0, 1.0, 0.0)
        mf = build_model(cfg.replace({"solver.mode": "fixed"}), 250.0, 1.0, 0.0)
    assert len(track_segments(mw, mw.mesh.origin)) > 10  # re-assembled as the window moves
    rw, rf = integrate(mw), integrate(mf)
    p0 = mw.vehicle.static_wheel_load
    rms = np.sqrt(((rw.contact_force - rf.contact_force) ** 2).mean(axis=0)) / p0
    assert rms.max() < 0.01, rms
    assert np.abs(rw.contact_force - rf.contact_force).max() < 0.005 * p0  # measured 0.15 %
    assert np.allclose(rw.max_contact_force, rf.max_contact_force, rtol=5e-3)
    # the stiff stretch changes the force: the sections are in the run
    ru = integrate(build_model(_cfg(**{"irregularity.rough_length": 5.0}), 250.0, 1.0, 0.0))
    k = ru.contact_force.shape[0]  # the sections lengthen the run to past their end
    assert rw.contact_force.shape[0] > k
    assert np.abs(rw.contact_force[:k] - ru.contact_force).max() > 0.01 * p0


def test_receptance_mid_span_peaks_at_the_pinned_pinned_frequency():
    cfg = _cfg()
    f = np.linspace(1000.0, 1800.0, 161)
    r = track_receptance(cfg, f, {"sleeper": 0.3, "mid": 0.6})
    rail = cfg.track.rail
    fpp = pinned_pinned_frequency(0.6, rail.bending_stiffness, rail.mass_per_length)
    peak = f[np.argmax(np.abs(r["mid"]))]
    assert abs(peak / fpp - 1) < 0.02
    assert np.abs(r["mid"]).max() > 3 * np.abs(r["sleeper"])[np.argmax(np.abs(r["mid"]))]


def test_discrete_window_mesh_has_a_node_at_every_sleeper():
    cfg = _cfg()
    mesh = discrete_window_mesh(
        cfg.track.mesh, cfg.track.sleepers, np.array([-8.75, -6.25, 6.25, 8.75]), 1.2
    )
    xs = np.arange(-29.7, 29.7, 0.6)
    assert np.all(np.min(np.abs(mesh.nodes[:, None] - xs[None]), axis=0) < 1e-9)


def test_cli_runs_the_discrete_example_and_writes_the_case_file(tmp_path):
    import xarray as xr

    out = tmp_path / "case.nc"
    args = [
        "run",
        "--config",
        "config/examples/discrete_track.yaml",
        "--speed-kmh",
        "300",
        "--wavelength-m",
        "1",
        "--amplitude-mm",
        "0.5",
        "--output",
        str(out),
    ]
    assert main(args) == 0
    with xr.open_dataset(out) as ds:
        assert ds.daf.size == 4 and bool((ds.daf > 1).all())


def test_continuous_track_sections_follow_the_window_and_match_the_fixed_mesh():
    # a soft spot of 6 m (k / 3) on continuous track: elements by their midpoint
    sec = [{"start": 25.0, "end": 31.0, "foundation": {"stiffness": 2.0e7}}]
    cfg = load_config(None, {"track.sections": sec, "irregularity.rough_length": 5.0})
    mw = build_model(cfg, 300.0, 1.0, 0.0)
    mf = build_model(cfg.replace({"solver.mode": "fixed"}), 300.0, 1.0, 0.0)
    assert mw.track.K.shape[0] == 4 and len(track_segments(mw, mw.mesh.origin)) > 5
    rw, rf = integrate(mw), integrate(mf)
    p0 = mw.vehicle.static_wheel_load
    assert np.abs(rw.contact_force - rf.contact_force).max() < 0.005 * p0
    assert rw.max_contact_force.max() > 1.01 * p0  # the soft spot excites the wheels


def test_fast_integrator_matches_the_monolithic_reference_on_discrete_track():
    from hsrdyna.solver.reference import integrate_reference

    cfg = _cfg(**{"solver.mode": "fixed"})
    m = build_model(cfg, 300.0, 1.0, 0.5)
    ref = integrate_reference(m, n_steps=400)
    fast = integrate(m)
    p0 = m.vehicle.static_wheel_load
    s = fast.stride  # the fast integrator records every stride-th step
    k = 400 // s
    diff = np.abs(fast.contact_force[: k + 1] - ref.contact_force[::s][: k + 1])
    assert diff.max() < 1e-7 * p0  # measured 4.5e-10 P0 (continuous track: 5.3e-10 P0)


def test_a_hanging_sleeper_softens_the_rail_above_it():
    from hsrdyna.physics.supports import discrete_fixed_mesh

    cfg = _cfg()
    hang = _cfg(
        **{"track.sections": [{"start": 0.2, "end": 0.4, "sleepers": {"pad_stiffness": 1.0e3}}]}
    )
    mesh = discrete_fixed_mesh(-20.0, 20.0, 0.3, cfg.track.sleepers)
    x = np.array([0.3, 3.3])
    plain, hanging = D.static_deflection(cfg, mesh, 0.3, x), D.static_deflection(hang, mesh, 0.3, x)
    assert hanging[0] < 1.2 * plain[0]  # deflections are negative: 20 % more at least
    # only the sleeper at 0.3 m is in the section: one rail seat's pad changed
    tr, lay = assemble_track(mesh, hang.track)
    tr0, _ = assemble_track(mesh, cfg.track)
    diag = lay.rail_dof[lay.sleeper_node]  # the rail deflection DOF above each sleeper
    changed = np.flatnonzero(tr.K[-1, diag] != tr0.K[-1, diag])
    assert changed.size == 1 and mesh.nodes[lay.sleeper_node[changed[0]]] == pytest.approx(0.3)
