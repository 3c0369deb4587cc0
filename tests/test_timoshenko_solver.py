"""The Timoshenko rail in the time-domain solver (``track.rail.beam: timoshenko``): the
assembled track against the closed-form pinned-pinned frequency, the Euler-Bernoulli limit of
a time-domain run, the IIE re-injection, the moving window against a long fixed mesh, the
batched kernel against the one-at-a-time kernel, the mesh refusal, the convergence of a
wheel-flat impact under dt/2 and h/2, and the rail's deflection under moving constant loads
against a wavenumber-domain solution built here (figures: docs/timoshenko.md)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl

import hsrdyna
from hsrdyna.errors import ConfigError
from hsrdyna.kernels.abi import CARRY_RAIL
from hsrdyna.kernels.step import reinject_beam
from hsrdyna.model.build import build_model
from hsrdyna.physics import timoshenko as T
from hsrdyna.physics.supports import assemble_track, discrete_fixed_mesh
from hsrdyna.physics.track import banded_to_dense, timoshenko_rail
from hsrdyna.solver.batch import integrate_batch
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.reference import reinject_reference

#: rigid supports (stiff pads, sleepers and ballast: their own modes lie above 100 kHz)
RIGID = {
    "track.support": "discrete",
    "track.mesh.fine_element_size": 0.1,
    "solver.reinjection_interval": 1.2,
    "track.sleepers.pad_stiffness": 1e13,
    "track.sleepers.pad_damping": 0.0,
    "track.sleepers.sleeper_mass": 1.0,
    "track.sleepers.ballast_stiffness": 1e13,
    "track.sleepers.ballast_damping": 0.0,
    "track.sleepers.ballast_mass": 1.0,
    "track.sleepers.subgrade_stiffness": 1e13,
    "track.sleepers.subgrade_damping": 0.0,
}
SHORT = {
    "irregularity.rough_start": 11.0,
    "irregularity.rough_length": 3.0,
    "track.mesh.fine_element_size": 0.1,
}
TIMO = {"track.rail.beam": "timoshenko"}


def _lowest_frequency(cfg) -> float:
    # 20 bays between sleepers at 0.3 + 0.6 j, both mesh ends on a sleeper
    mesh = discrete_fixed_mesh(0.3, 12.3, cfg.track.mesh.fine_element_size, cfg.track.sleepers)
    tr, _ = assemble_track(mesh, cfg.track)
    K, M = banded_to_dense(tr.K), banded_to_dense(tr.M)
    w2 = sl.eigh(K, M, eigvals_only=True, subset_by_index=[0, 0])[0]
    return float(np.sqrt(w2) / (2 * np.pi))


@pytest.mark.parametrize("beam", ["timoshenko", "euler_bernoulli"])
def test_pinned_pinned_frequency_of_the_discrete_track_mesh(beam):
    # issue 22: within 0.5 % with the mesh a Timoshenko discrete track takes (0.1 m, the
    # largest the config accepts); measured +0.44 % (1073.61 Hz against 1068.89 Hz), and
    # Euler-Bernoulli +0.004 % (1422.82 against 1422.75 Hz)
    cfg = hsrdyna.load_config(overrides={**RIGID, "track.rail.beam": beam})
    rail = timoshenko_rail(cfg.replace(TIMO).track.rail)
    if beam == "timoshenko":
        exact = T.pinned_pinned_frequency(0.6, rail)
    else:
        exact = T.euler_bernoulli_pinned_pinned_frequency(0.6, rail)
    f = _lowest_frequency(cfg)
    assert abs(f / exact - 1) < 0.005
    if beam == "timoshenko":
        assert f / exact - 1 > 0.004  # the consistent mass's known over-estimate, not 0
        assert abs(f / T.euler_bernoulli_pinned_pinned_frequency(0.6, rail) - 1) > 0.2


@pytest.mark.parametrize("support", ["continuous", "discrete"])
def test_a_mesh_too_coarse_for_the_timoshenko_contact_is_refused(support):
    over = {**TIMO, "track.support": support, "solver.reinjection_interval": 1.2}
    over["track.mesh.fine_element_size"] = 0.3 if support == "discrete" else 0.25
    with pytest.raises(ConfigError) as err:
        hsrdyna.load_config(overrides=over)
    msg = str(err.value)
    assert "track.mesh.fine_element_size" in msg and "timoshenko" in msg
    assert "fine_element_size = 0.1 " in msg
    over["track.mesh.fine_element_size"] = 0.1
    assert hsrdyna.load_config(overrides=over).track.rail.beam == "timoshenko"


def test_reinjection_keeps_an_unloaded_timoshenko_field_exactly():
    # the IIE shape functions hold every unloaded static Timoshenko field (theta quadratic,
    # w' - theta constant): re-injected onto shifted nodes it comes back exact; the kernel
    # equals the numpy reference
    cfg = hsrdyna.load_config(overrides={**SHORT, **TIMO})
    t = timoshenko_rail(cfg.track.rail)
    offsets = np.arange(0.0, 6.0 + 1e-9, 0.1)
    alpha, beta, delta = 1e-4, -3e-4, 2e-4
    gamma = -2 * delta * t.bending_stiffness / t.shear_stiffness

    def field(x):
        th = alpha + beta * x + delta * x**2
        w = 1e-3 + (alpha + gamma) * x + beta * x**2 / 2 + delta * x**3 / 3
        out = np.empty(2 * x.size)
        out[0::2], out[1::2] = w, th
        return out

    old, new = 0.0, 0.437
    fields = np.stack([field(old + offsets), 2 * field(old + offsets)])
    n = fields.shape[1]
    got = fields.copy()
    carry = np.full(n, CARRY_RAIL, dtype=np.int64)
    rail_dof = 2 * np.arange(offsets.size, dtype=np.int64)
    reinject_beam(
        offsets,
        rail_dof,
        carry,
        old,
        new,
        got,
        np.empty_like(got),
        t.bending_stiffness,
        t.shear_stiffness,
    )
    inside = np.repeat(new + offsets <= offsets[-1] + 1e-9, 2)
    want = np.stack([field(new + offsets), 2 * field(new + offsets)])
    assert np.abs(got[:, inside] - want[:, inside]).max() < 1e-15
    assert np.all(got[:, ~inside] == 0.0)
    ref = reinject_reference(offsets, old, new, fields, cfg.track.rail)
    assert np.abs(ref - got).max() < 1e-16
    # Hermite re-injection would not keep it: the rotation is not dw/dx
    herm = reinject_reference(offsets, old, new, fields)
    assert np.abs(herm[:, inside] - want[:, inside]).max() > 1e-7


def test_the_euler_bernoulli_limit_of_a_time_domain_run(cfg):
    # G -> oo, rho I -> 0 (A = 7.687e15 m^2): the Timoshenko path gives the Euler-Bernoulli
    # run. What remains (measured 2.5e-4 in DAF, 3.5e-4 of the peak force at h = 0.1 m,
    # 1.0e-4 at h = 0.05 m) is the clamped element's bending compliance h^3 p^3 / (3 EI)
    # that Hermite's contact leaves out and the IIE contact keeps; it falls with h.
    eb = cfg.replace(SHORT)
    lim = cfg.replace({**SHORT, **TIMO, "track.rail.area": 7.687e15})
    a = integrate(build_model(eb, 250, 0.5, 0.5))
    b = integrate(build_model(lim, 250, 0.5, 0.5))
    peak = a.contact_force.max()
    assert np.abs(b.contact_force - a.contact_force).max() < 6e-4 * peak
    assert np.all(np.abs(b.max_contact_force / a.max_contact_force - 1) < 4e-4)
    r = np.abs(a.rail_displacement_at_wheel).max()
    assert np.abs(b.rail_displacement_at_wheel - a.rail_displacement_at_wheel).max() < 1e-4 * r
    # and the real Timoshenko rail is not the Euler-Bernoulli one (-11 % to -12 % here)
    c = integrate(build_model(cfg.replace({**SHORT, **TIMO}), 250, 0.5, 0.5))
    assert np.all(c.max_contact_force / a.max_contact_force - 1 < -0.08)


@pytest.mark.parametrize("support", ["continuous", "discrete"])
def test_window_equals_long_fixed_mesh_on_the_timoshenko_rail(cfg, support):
    over = {**SHORT, **TIMO, "track.support": support, "solver.reinjection_interval": 1.2}
    over["output.snapshot_times"] = [0.3]
    c = cfg.replace(over)
    case = {"speed_kmh": 250.0, "wavelength_m": 0.3, "amplitude_mm": 0.2}
    win = hsrdyna.simulate(c, **case, progress=False)
    fix = hsrdyna.simulate(c.replace({"solver.mode": "fixed"}), **case, progress=False)
    assert win.attrs["reinjections"] > 5 and fix.attrs["reinjections"] == 0
    assert np.all(np.abs(win.daf / fix.daf - 1) < 0.005)
    P0 = float(win.static_wheel_load[0])
    rms = np.sqrt(((win.contact_force - fix.contact_force) ** 2).mean("time")) / P0
    assert np.all(rms < 0.01)
    ws, fs = win.rail_deflection_snapshot[0], fix.rail_deflection_snapshot[0]
    assert float(np.abs(ws - fs).max()) < 0.01 * float(np.abs(fs).max())


def test_batch_equals_one_at_a_time_on_the_timoshenko_rail(cfg):
    from test_batch import assert_bitwise

    for support in ("continuous", "discrete"):
        over = {**SHORT, **TIMO, "track.support": support, "solver.reinjection_interval": 1.2}
        over["output.observation_points"] = [12.5]
        over["output.snapshot_times"] = [0.1]
        c = cfg.replace(over)
        models = [build_model(c, 250, wl, 0.5) for wl in (0.3, 0.9)]
        batch = integrate_batch(models)
        for b, m in zip(batch, models, strict=True):
            assert_bitwise(b, integrate(m))


@pytest.mark.slow
def test_wheel_flat_impact_converges_under_dt_and_h_halved(cfg):
    # 50 mm flat on wheel 4 at 100 km/h, continuous track (docs/timoshenko.md): peak force
    # 3.3681 P0 at (h, dt) = (0.1 m, 2e-5 s); h/2: -0.13 %; dt/2: -0.002 %; both: -0.16 %;
    # Euler-Bernoulli 4.0423 P0 (+20 %)
    def daf4(h, dt, beam="timoshenko"):
        over = {
            "irregularity.kind": "none",
            "irregularity.wheel_flats": [{"wheel": 4, "length": 0.05, "first_contact": -9.0}],
            "track.mesh.fine_element_size": h,
            "solver.time_step": dt,
            "track.rail.beam": beam,
        }
        m = build_model(cfg.replace(over), 100.0)
        return integrate(m).max_contact_force[3] / m.vehicle.static_wheel_load

    d0 = daf4(0.1, 2e-5)
    dh = daf4(0.05, 2e-5)
    dt = daf4(0.1, 1e-5)
    assert 3.0 < d0 < 3.8
    assert abs(dh / d0 - 1) < 0.005
    assert abs(dt / d0 - 1) < 0.001
    assert daf4(0.1, 2e-5, "euler_bernoulli") / d0 > 1.1


@pytest.mark.parametrize("x", [0.0, 0.05])
def test_receptance_of_the_timoshenko_track_against_the_closed_form(x):
    # continuous track, h = 0.1 m, at a node and mid-element (the in-element compliance
    # added): measured within 0.05 % at 100 Hz and 0.45 % at 500 Hz (docs/timoshenko.md)
    from hsrdyna.physics.receptance import track_receptance

    cfg = hsrdyna.load_config(overrides={**TIMO, "track.mesh.fine_element_size": 0.1})
    f = np.array([100.0, 500.0])
    fe = track_receptance(cfg, f, {"p": x})["p"]
    t = timoshenko_rail(cfg.track.rail)
    fnd = cfg.track.foundation
    exact = np.array(
        [complex(T.point_load_receptance(0.0, fi, t, fnd.stiffness, fnd.damping)) for fi in f]
    )
    err = np.abs(fe / exact - 1)
    assert err[0] < 0.001 and err[1] < 0.006
    eb = track_receptance(cfg.replace({"track.rail.beam": "euler_bernoulli"}), f, {"p": x})["p"]
    assert np.all(np.abs(eb) < 0.97 * np.abs(exact))  # the EB rail is stiffer (4.9 %, 4.9 %)


def test_steady_state_timoshenko_rail_against_a_fourier_integral():
    # the residues of the moving harmonic load on the Timoshenko rail against a numerical
    # Fourier integral of 1 / (D_T(k, Omega - V k) + k_f + i c_f (Omega - V k)) (1e-7), and
    # its Euler-Bernoulli limit (kGA 1e4 times larger: 5e-7)
    from hsrdyna.physics.timoshenko import TimoshenkoRail, timoshenko_dynamic_stiffness
    from hsrdyna.steady.analytic import (
        moving_load_deflection,
        timoshenko_moving_load_deflection,
    )

    cfg = hsrdyna.load_config(overrides={**TIMO, "track.mesh.fine_element_size": 0.1})
    t = timoshenko_rail(cfg.track.rail)
    kf, cf = cfg.track.foundation.stiffness, cfg.track.foundation.damping
    xi = np.array([-3.0, -0.5, 0.0, 0.4, 2.5])
    V, Om = 83.0, 2 * np.pi * 300
    K = 20000.0
    kap = np.linspace(-K, K, 1_000_001)
    wc = Om - V * kap
    g = 1 / (timoshenko_dynamic_stiffness(kap, wc, t) + kf + 1j * cf * wc)
    W = np.array([-np.trapezoid(np.exp(1j * kap * x) * g, kap) / (2 * np.pi) for x in xi])
    W[2] -= 2 / (t.shear_stiffness * K) / (2 * np.pi)  # the tail ~ 1 / (kGA k^2) at xi = 0
    got = timoshenko_moving_load_deflection(xi, 1.0, V, t, kf, cf, Om)
    assert np.abs(got - W).max() < 1e-6 * np.abs(W).max()
    stiff = TimoshenkoRail(
        t.youngs_modulus, t.second_moment_of_area, t.mass_per_length, area=7.687e7
    )
    eb = moving_load_deflection(xi, 1.0, V, t.bending_stiffness, t.mass_per_length, kf, cf, Om)
    lim = timoshenko_moving_load_deflection(xi, 1.0, V, stiff, kf, cf, Om)
    assert np.abs(lim - eb).max() < 1e-5 * np.abs(eb).max()
    assert np.abs(got - eb).max() > 0.02 * np.abs(eb).max()


def test_train_on_the_timoshenko_rail_batch_equals_one_at_a_time(cfg):
    from test_batch import assert_bitwise

    c = cfg.replace({**SHORT, **TIMO, "train.cars": 2, "irregularity.rough_start": 45.0})
    models = [build_model(c, 300, wl, 0.3) for wl in (0.4, 0.8)]
    for b, m in zip(integrate_batch(models), models, strict=True):
        assert_bitwise(b, integrate(m))


def test_critical_speed_track_takes_the_timoshenko_rail():
    from hsrdyna.physics.timoshenko import timoshenko_dynamic_stiffness
    from hsrdyna.soil.moving_load import TrackOnSoil

    k, w = np.array([0.5, 3.0, 10.0]), np.array([50.0, 600.0, 3000.0])
    timo = hsrdyna.load_config(overrides={**TIMO, "track.mesh.fine_element_size": 0.1})
    t = TrackOnSoil.from_config(timo)
    want = timoshenko_dynamic_stiffness(k, w, timoshenko_rail(timo.track.rail))
    assert np.allclose(t.rail(k, w), want, rtol=1e-14)
    eb = TrackOnSoil.from_config(hsrdyna.load_config())
    assert eb.rail_stiffness is None
    assert not np.allclose(eb.rail(k, w), want, rtol=1e-3)


def test_critical_speed_limit_of_the_timoshenko_rail():
    # the least phase speed of the flexural branch: 2829.4 km/h against Euler-Bernoulli's
    # (4 k EI / m^2)^(1/4) = 2903.1 km/h, which its G -> oo limit gives back (1e-9)
    from hsrdyna.model.limits import critical_speed_kmh

    over = {**TIMO, "track.mesh.fine_element_size": 0.1}
    eb = critical_speed_kmh(hsrdyna.load_config())
    timo = critical_speed_kmh(hsrdyna.load_config(overrides=over))
    lim = critical_speed_kmh(hsrdyna.load_config(overrides={**over, "track.rail.area": 7.687e9}))
    assert abs(lim / eb - 1) < 1e-9
    assert 0.96 < timo / eb < 0.985


@pytest.mark.parametrize("support", ["continuous", "discrete"])
def test_assembled_track_tends_to_the_euler_bernoulli_one(support):
    # the solver's assembly (assemble_track: rail + pads, sleepers, ballast) with G -> oo,
    # rho I -> 0 equals the Euler-Bernoulli track DOF for DOF (1e-9), and the real rail's not
    over = {**TIMO, "track.support": support, "track.mesh.fine_element_size": 0.1}
    over["solver.reinjection_interval"] = 1.2
    timo = hsrdyna.load_config(overrides=over)
    lim = timo.replace({"track.rail.area": 7.687e15})
    eb = timo.replace({"track.rail.beam": "euler_bernoulli"})
    mesh = discrete_fixed_mesh(0.0, 6.0, 0.1, timo.track.sleepers)
    a, _ = assemble_track(mesh, eb.track)
    b, _ = assemble_track(mesh, lim.track)
    c, _ = assemble_track(mesh, timo.track)
    for name in ("M", "C", "K"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape
        assert np.abs(x - y).max() <= 1e-9 * np.abs(x).max(), name
    assert np.abs(c.K - a.K).max() > 0.01 * np.abs(a.K).max()
    assert np.abs(c.M - a.M).max() > 1e-4 * np.abs(a.M).max()


def test_time_domain_against_the_wavenumber_domain_steady_state():
    # an independent Timoshenko solution: the linear steady state (residues of the moving
    # harmonic load, steady.analytic) against the time-domain run at a small amplitude
    # (0.01 mm, linear contact), the force amplitude fitted at the excitation frequency over
    # the second half of a 30 m rough zone. Measured: leading wheels -0.05 %, trailing
    # -0.69 % (Euler-Bernoulli on the same mesh: +0.01 % and -0.89 %)
    from hsrdyna.steady.coupled import linear_steady_state

    over = {**TIMO, "track.mesh.fine_element_size": 0.1, "irregularity.rough_length": 30.0}
    cfg = hsrdyna.load_config(overrides={**over, "solver.time_step": 2e-5})
    v, lam, a = 200.0, 0.3, 0.01
    steady = linear_steady_state(cfg, v, lam, a)
    m = build_model(cfg, v, lam, a)
    r = integrate(m)
    x = v / 3.6 * r.time
    z0 = cfg.irregularity.rough_start
    z1 = z0 + cfg.irregularity.rough_length
    om = 2 * np.pi * v / 3.6 / lam
    amp = []
    for j, d in enumerate(m.vehicle.wheel_offsets):
        sel = (x + d > 0.5 * (z0 + z1)) & (x + d < z1 - 1.0)
        t = r.time[sel]
        basis = np.stack([np.sin(om * t), np.cos(om * t), np.ones_like(t)], axis=1)
        c = np.linalg.lstsq(basis, r.contact_force[sel, j], rcond=None)[0]
        amp.append(np.hypot(c[0], c[1]))
    err = np.array(amp) / steady.force_amplitude - 1
    assert np.all(np.abs(err[[0, 2]]) < 0.002)
    assert np.all(np.abs(err[[1, 3]]) < 0.012)


def _moving_load_deflection(xi, v, rail, k_f, c_f, timoshenko=True, kmax=2000.0, n=200_001):
    """An independent solution, built here from the beam equations: the steady deflections
    [m per N, down positive] at the distances ``xi`` (array; ahead of the load > 0) of a
    unit downward load moving at ``v`` [m/s] on an infinite Timoshenko (else Euler-Bernoulli)
    beam on a Kelvin foundation. With ``w, theta ~ exp(i k (x - v t))`` the two beam
    equations give the load per deflection ``S(k) = kGA k^2 (EI k^2 - rhoI w^2) /
    (EI k^2 + kGA - rhoI w^2) - m w^2 + k_f - i c_f w``, ``w = v k``; then
    ``W(xi) = (1/pi) int_0^inf Re(exp(i k xi) / S(k)) dk`` (S(-k) = conj S(k)) by the
    trapezoidal rule on [0, kmax], plus the shear tail ``1/(pi kGA kmax)`` at ``xi = 0``."""
    ei = rail.youngs_modulus * rail.second_moment_of_area
    kga = rail.shear_coefficient * rail.shear_modulus * rail.area
    m = rail.mass_per_length
    rho_i = m * rail.second_moment_of_area / rail.area
    k = np.linspace(0.0, kmax, n)
    w = v * k
    if timoshenko:
        d = kga * k**2 * (ei * k**2 - rho_i * w**2) / (ei * k**2 + kga - rho_i * w**2)
    else:
        d = ei * k**4
    h = 1.0 / (d - m * w**2 + k_f - 1j * c_f * w)
    trap = np.full(n, k[1] - k[0])
    trap[[0, -1]] *= 0.5
    xi = np.asarray(xi, dtype=float)
    kx = np.multiply.outer(xi, k)
    out = (np.cos(kx) @ (h.real * trap) - np.sin(kx) @ (h.imag * trap)) / np.pi
    if timoshenko:
        out = out + np.where(xi == 0.0, 1.0 / (np.pi * kga * kmax), 0.0)
    return out


@pytest.mark.parametrize(("k_f", "speed", "tol"), [(6e7, 300.0, 5e-4), (6e6, 500.0, 1e-4)])
def test_moving_constant_load_deflection_against_the_beam_equations(k_f, speed, tol):
    # smooth rail: the time-domain rail deflection under the four wheels (second half of the
    # run) against the superposed steady deflections of the four wheel loads from the
    # wavenumber-domain solution above. Measured (0.1 m mesh, dt = 5e-5 s): +2.4e-4 of the
    # deflection on every wheel (k_f = 6e7 N/m^2, 300 km/h) and +3.7e-5 to +3.9e-5 (k_f =
    # 6e6 N/m^2, over-damped, 500 km/h). The same solution for an Euler-Bernoulli rail is
    # 6.3 % / 1.3-2.6 % off, the static one (v = 0) 0.26-0.33 % / 6.6-31 %.
    c_f = 6e4
    over = {
        **TIMO,
        "track.mesh.fine_element_size": 0.1,
        "solver.reinjection_interval": 1.2,
        "irregularity.kind": "none",
        "track.foundation.stiffness": k_f,
        "track.foundation.damping": c_f,
    }
    cfg = hsrdyna.load_config(overrides=over)
    m = build_model(cfg, speed)
    r = integrate(m)
    v = speed / 3.6
    late = v * r.time > 0.5 * v * r.time[-1]
    force = r.contact_force[late].mean(axis=0)
    w_run = -r.rail_displacement_at_wheel[late].mean(axis=0)
    offsets = np.asarray(m.vehicle.wheel_offsets)
    gap = np.unique(np.round(np.subtract.outer(offsets, offsets), 9))

    def superposed(v_, timoshenko):
        unit = _moving_load_deflection(gap, v_, cfg.track.rail, k_f, c_f, timoshenko)
        table = dict(zip(gap, unit, strict=True))
        return np.array(
            [
                sum(force[k] * table[round(offsets[j] - offsets[k], 9)] for k in range(4))
                for j in range(4)
            ]
        )

    err = w_run / superposed(v, True) - 1
    assert np.all(np.abs(err) < tol), err
    # the check can fail: the Euler-Bernoulli and the static solutions lie far outside it
    assert np.all(np.abs(w_run / superposed(v, False) - 1) > 10 * tol)
    assert np.all(np.abs(w_run / superposed(0.0, True) - 1) > 4 * tol)


def test_upper_diagonal_predictor_is_bitwise_the_full_one():
    # band_predictor7_sym (the Timoshenko predictor load) reads only the upper diagonals of
    # the symmetric M and C as band_diagonals stores them: the same sums, bitwise
    from hsrdyna.kernels.banded import band_predictor7, band_predictor7_sym
    from hsrdyna.solver.packing import band_diagonals

    rng = np.random.default_rng(7)
    for n in (4, 5, 9, 200):
        md, cd = (band_diagonals(rng.standard_normal((4, n))) for _ in range(2))
        p, c = np.zeros(n + 6), np.zeros(n + 6)
        p[3:-3], c[3:-3] = rng.standard_normal(n), rng.standard_normal(n)
        y, y_sym = np.empty(n), np.empty(n)
        band_predictor7(md, cd, p, c, y)
        band_predictor7_sym(md, cd, p, c, y_sym)
        assert np.array_equal(y, y_sym)
        dense = _banded_full(md) @ p[3:-3] + _banded_full(cd) @ c[3:-3]
        assert np.allclose(y, dense, rtol=1e-12, atol=1e-12)


def _banded_full(d: np.ndarray) -> np.ndarray:
    """The dense matrix of the 2 bw + 1 diagonals ``D[bw + k, i] = A[i, i + k]``."""
    bw, n = (d.shape[0] - 1) // 2, d.shape[1]
    a = np.zeros((n, n))
    for k in range(-bw, bw + 1):
        for i in range(max(0, -k), min(n, n - k)):
            a[i, i + k] = d[bw + k, i]
    return a
