"""Time-domain solver: equilibrium, moving load vs Frýba, Newmark energy and order, contact
loss and re-impact, and the fast split solver against the monolithic reference."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import eigh

import hsrdyna
from hsrdyna.errors import ConvergenceError, MeshError, NonFiniteError, SolverError
from hsrdyna.model.build import build_model
from hsrdyna.physics.contact import hertz_force
from hsrdyna.physics.track import banded_to_dense
from hsrdyna.physics.vehicle import WHEEL_DOFS
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.reference import integrate_reference
from hsrdyna.solver.state import State
from hsrdyna.steady.analytic import moving_load_deflection


@pytest.mark.parametrize("mode", ["window", "fixed"])
def test_static_equilibrium_carries_p0_on_every_wheel(cfg, mode):
    model = build_model(cfg.replace({"solver.mode": mode}), 200, 1.0, 0.5)
    st = static_equilibrium(model)
    P0 = model.vehicle.static_wheel_load
    assert P0 == pytest.approx(46.71e3, rel=1e-3)  # docs/model.md: 46.7 kN per wheel
    assert np.allclose(st.contact_force / P0, 1.0, rtol=0, atol=1e-9)
    # Hertz law and vehicle equilibrium hold at the solution
    assert np.allclose(hertz_force(st.penetration, model.hertz_constant), st.contact_force)
    hv = model.vehicle
    resid = hv.K @ st.vehicle - hv.gravity_load
    resid[WHEEL_DOFS] -= st.contact_force
    assert np.max(np.abs(resid)) < 1e-6 * P0


@pytest.mark.parametrize("speed_kmh", [100, 300, 400])
def test_moving_constant_load_matches_fryba(cfg, speed_kmh):
    # a = 0: after the start transient the rail around the train is the steady state of four
    # loads P0 moving on the infinite beam (docs/model.md §9). Measured error: 0.07-0.09 %.
    V = speed_kmh / 3.6
    t_snap = 12.0 / V
    c = cfg.replace(
        {
            "irregularity.rough_start": 0.0,
            "irregularity.rough_length": 2.0,
            "output.snapshot_times": [t_snap],
        }
    )
    ds = hsrdyna.simulate(c, speed_kmh=speed_kmh, wavelength_m=1.0, amplitude_mm=0.0)
    rail, fd = c.track.rail, c.track.foundation
    P0 = float(ds.static_wheel_load[0])
    x = ds.x_rel.values
    ref = sum(
        moving_load_deflection(
            x - d, P0, V, rail.bending_stiffness, rail.mass_per_length, fd.stiffness, fd.damping
        ).real
        for d in ds.wheel_offset.values
    )
    w = ds.rail_deflection_snapshot.values[0]
    near = np.abs(x) < 25.0
    err = np.abs(w - ref)[near].max() / np.abs(ref).max()
    assert err < 0.01
    assert err < 0.002  # measured margin


def _free_vibration_case(cfg, dt, duration=0.2):
    """Undamped, contact-free linear system: rail with a smooth bump, vehicle displaced and
    lifted off the rail, (almost) no gravity. The train runs at 100 m/s for exactly
    ``duration`` seconds (a whole number of steps for every dt used)."""
    c = cfg.replace(
        {
            "solver.mode": "fixed",
            "solver.time_step": dt,
            "track.foundation.damping": 0.0,
            "vehicle.primary_damping": 0.0,
            "vehicle.secondary_damping": 0.0,
            "scenario.gravity": 1e-9,
            "irregularity.rough_start": 100.0 * duration - 10.85 - 0.1,
            "irregularity.rough_length": 0.1,
            "scenario.run_out": 0.0,
            "irregularity.end_at_zero_crossing": False,
        }
    )
    model = build_model(c, 360.0, 1.0, 0.0)
    nodes = model.mesh.nodes
    u0 = np.zeros(model.mesh.n_dof)
    u0[0::2] = 1e-3 * np.exp(-((nodes - 5.0) ** 2) / 4.0)
    u0[1::2] = -1e-3 * (nodes - 5.0) / 2.0 * np.exp(-((nodes - 5.0) ** 2) / 4.0)
    # the whole vehicle 5 cm above the rail, its bodies displaced relative to each other by
    # millimetres: it vibrates freely and never touches the rail
    q0 = np.array([0.05, 2e-4, 0.05, 1e-3, 0.05, -1e-3, 0.05, 0.05, 0.05, 0.05])
    q0 += np.array([2e-3, 0, -1e-3, 0, 1e-3, 0, 1e-3, -2e-3, 0.0, 3e-3])
    Mr, Kr = banded_to_dense(model.track.M), banded_to_dense(model.track.K)
    hv = model.vehicle
    state = State(
        u=u0,
        v=np.zeros_like(u0),
        a=np.linalg.solve(Mr, -Kr @ u0),
        q=q0,
        qd=np.zeros(10),
        qdd=np.linalg.solve(hv.M, hv.gravity_load - hv.K @ q0),
        f=np.zeros(4),
    )
    return model, state, Mr, Kr


def _energy(model, Mr, Kr, s: State) -> float:
    hv = model.vehicle
    return (
        0.5 * s.v @ Mr @ s.v
        + 0.5 * s.u @ Kr @ s.u
        + 0.5 * s.qd @ hv.M @ s.qd
        + 0.5 * s.q @ hv.K @ s.q
        - hv.gravity_load @ s.q
    )


def test_newmark_average_acceleration_conserves_energy(cfg):
    model, state, Mr, Kr = _free_vibration_case(cfg, 2e-4)
    run = integrate(model, initial=state)
    assert np.all(run.contact_force == 0.0)
    e0, e1 = _energy(model, Mr, Kr, state), _energy(model, Mr, Kr, run.final)
    assert abs(e1 - e0) / e0 < 1e-10
    # and the check can fail: numerical damping (delta > 1/2) dissipates energy
    damped = build_model(
        model.config.replace({"solver.newmark_delta": 0.6, "solver.newmark_alpha": 0.3025}),
        360.0,
        1.0,
        0.0,
    )
    run_d = integrate(damped, initial=state)
    assert (e0 - _energy(damped, Mr, Kr, run_d.final)) / e0 > 1e-3


def _exact_modal(M, K, x0, F, T):
    lam, phi = eigh(K, M)
    eta0 = phi.T @ M @ x0
    p = phi.T @ F
    out = np.empty_like(eta0)
    rigid = lam < 1e-8 * lam.max()
    w = np.sqrt(np.where(rigid, 1.0, lam))
    out[~rigid] = eta0[~rigid] * np.cos(w[~rigid] * T) + p[~rigid] / lam[~rigid] * (
        1 - np.cos(w[~rigid] * T)
    )
    out[rigid] = eta0[rigid] + 0.5 * p[rigid] * T**2
    return phi @ out


def test_newmark_error_falls_at_second_order(cfg):
    # against the exact modal solution of the same FE system; 0.02 s keeps the phase error of
    # the rail's bump (up to ~260 Hz) small enough to be in the asymptotic range
    errs = []
    T = 0.02
    for dt in (1e-4, 5e-5, 2.5e-5, 1.25e-5):
        model, state, Mr, Kr = _free_vibration_case(cfg, dt, T)
        assert model.duration == pytest.approx(T, abs=1e-12)
        run = integrate(model, initial=state)
        u_ex = _exact_modal(Mr, Kr, state.u, np.zeros_like(state.u), T)
        hv = model.vehicle
        q_ex = _exact_modal(hv.M, hv.K, state.q, hv.gravity_load, T)
        errs.append(
            max(
                np.abs(run.final.u - u_ex).max() / np.abs(state.u).max(),
                np.abs(run.final.q - q_ex).max() / np.abs(state.q).max(),
            )
        )
    rates = [math.log2(errs[i] / errs[i + 1]) for i in range(len(errs) - 1)]
    assert all(1.85 < r < 2.15 for r in rates), (errs, rates)


def test_loss_of_contact_and_reimpact_base_case(cfg, base_case):
    ds = hsrdyna.simulate(cfg, **base_case)
    f = ds.contact_force.values
    delta = (
        ds.rail_displacement_at_wheel + ds.irregularity_at_wheel - ds.wheel_displacement
    ).values
    kh = float(ds.attrs["hertz_constant_N_per_m1_5"])
    assert np.all(f[delta <= 0] == 0.0)  # exactly zero while out of contact
    inside = delta > 1e-7
    assert np.allclose(f[inside], hertz_force(delta[inside], kh), rtol=1e-6)
    assert bool(ds.contact_loss.all())
    lost = f == 0.0
    reimpacts = np.sum(lost[:-1] & ~lost[1:], axis=0)
    assert np.all(reimpacts >= 10)  # contact is lost and regained cycle after cycle
    assert np.all(f[-1] > 0)  # back in contact after the rough zone
    assert np.all(ds.daf.values > 2.0)


def test_non_converging_newton_step_is_an_error_that_says_where(cfg, base_case):
    c = cfg.replace({"solver.max_iterations": 1, "solver.tolerance": 1e-12})
    with pytest.raises(ConvergenceError, match=r"did not converge at t = .* s \(step \d+"):
        hsrdyna.simulate(c, **base_case)


def test_absurd_irregularity_stops_with_a_non_finite_error_that_says_where(cfg):
    # before: an amplitude of 1e250 mm overflowed the Hertz law; the NaN residual passed the
    # Newton test (NaN > tol is False) and the run ended normally with 76 % NaN forces
    model = build_model(cfg.replace({"irregularity.rough_length": 2.0}), 200, 1.0, 0.5)
    irr = model.irregularity
    absurd = dataclasses.replace(model, irregularity=lambda x: 5e249 * irr(x))
    with pytest.raises(NonFiniteError, match=r"NaN or infinite at t = .* car centre at x = "):
        integrate(absurd)


def test_non_finite_state_stops_at_the_first_step(cfg):
    model = build_model(cfg.replace({"irregularity.rough_length": 2.0}), 200, 1.0, 0.5)
    st = static_equilibrium(model)
    v = np.zeros_like(st.rail)
    v[len(v) // 2] = np.nan
    bad = State(
        st.rail,
        v,
        np.zeros_like(v),
        st.vehicle,
        np.zeros(10),
        np.zeros(10),
        st.contact_force,
        model.mesh.origin,
    )
    with pytest.raises(NonFiniteError, match=r"at t = \S+ s \(step 1,"):
        integrate(model, initial=bad)


def test_non_finite_irregularity_is_refused_naming_the_wheel(cfg):
    model = build_model(cfg.replace({"irregularity.rough_length": 2.0}), 200, 1.0, 0.5)
    irr = model.irregularity
    holes = dataclasses.replace(model, irregularity=lambda x: np.where(x > 12.0, np.nan, irr(x)))
    with pytest.raises(NonFiniteError, match=r"irregularity under wheel 1 is nan"):
        integrate(holes)


def test_solver_errors_share_one_base():
    for err in (ConvergenceError, MeshError, NonFiniteError):
        assert issubclass(err, SolverError)


def test_fast_solver_equals_monolithic_reference(cfg):
    # the split solver (flexibility at the contact points) and the paper's monolithic
    # Newton-Raphson solve the same discrete equations: identical to round-off, through
    # loss of contact and re-impact
    c = cfg.replace(
        {
            "solver.mode": "fixed",
            "solver.time_step": 1e-4,
            "output.sample_interval": None,
            "irregularity.rough_start": 11.0,
            "irregularity.rough_length": 3.0,
        }
    )
    model = build_model(c, 200, 1.0, 1.0)
    n = 1200
    ref = integrate_reference(model, n_steps=n)
    fast = integrate(model)
    P0 = model.vehicle.static_wheel_load
    assert np.any(ref.contact_force[:, 0] == 0.0)  # the comparison spans loss of contact
    dev = np.abs(fast.contact_force[: n + 1] - ref.contact_force).max() / P0
    assert dev < 1e-6
    dw = np.abs(fast.wheel_displacement[: n + 1] - ref.wheel_displacement).max()
    assert dw < 1e-10


def test_default_dt_and_mesh_are_converged_for_the_base_case(cfg, base_case):
    # solver-core issue, item 6: DAF of wheels 1 and 4 at the defaults vs dt/4 and elements/2
    # within 1 % (measured 0.18 %; benchmarks/convergence_daf.py covers the grid corners)
    default = hsrdyna.simulate(cfg, **base_case)
    refined = hsrdyna.simulate(
        cfg.replace(
            {
                "solver.time_step": cfg.solver.time_step / 4,
                "track.mesh.fine_element_size": cfg.track.mesh.fine_element_size / 2,
            }
        ),
        **base_case,
    )
    rel = np.abs(default.daf.sel(wheel=[1, 4]) / refined.daf.sel(wheel=[1, 4]) - 1)
    assert float(rel.max()) < 0.01
    # the paper's coarser mesh is measurably further off: the study is not insensitive
    coarse = hsrdyna.simulate(
        cfg.replace({"track.mesh.fine_element_size": 0.5, "solver.time_step": 1e-4}), **base_case
    )
    rel_coarse = np.abs(coarse.daf.sel(wheel=[1, 4]) / refined.daf.sel(wheel=[1, 4]) - 1)
    assert float(rel_coarse.max()) > 2 * float(rel.max())
