"""Tests of the frequency-domain steady state (hsrdyna.steady) against independent references."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import hsrdyna
from hsrdyna import cli, steady
from hsrdyna.physics.vehicle import half_vehicle

CFG = hsrdyna.load_config()
EI = CFG.track.rail.bending_stiffness
M = CFG.track.rail.mass_per_length
K = CFG.track.foundation.stiffness
C = CFG.track.foundation.damping
P = 1.0e5
VCR = steady.critical_speed(EI, M, K)
BETA = (K / (4 * EI)) ** 0.25
XI = np.linspace(-8.0, 8.0, 33)


def _jump_solution(xi, load, speed, omega, c):
    """Moving-frame solution by explicit matching at the load (independent of the residues):
    decaying exponentials on each side with W, W', W'' continuous and EI [W'''] = -P."""
    s = steady.characteristic_roots(speed, EI, M, K, c, omega)
    left, right = s[s.real < 0], s[s.real > 0]
    A = np.zeros((4, 4), dtype=complex)
    for n in range(4):
        A[n, :2] = left**n
        A[n, 2:] = -(right**n)
    rhs = np.array([0, 0, 0, -load / EI], dtype=complex)
    coef = np.linalg.solve(A, rhs)
    xi = np.asarray(xi)[:, None]
    ahead = (coef[:2] * np.exp(left * np.where(xi >= 0, xi, 0))).sum(axis=1)
    behind = (coef[2:] * np.exp(right * np.where(xi < 0, xi, 0))).sum(axis=1)
    return np.where(xi[:, 0] >= 0, ahead, behind)


# ---------------------------------------------------------------------------- beam solutions
def test_winkler_is_in_equilibrium():
    # the foundation reaction integrates to the load, peak -P beta / 2k: checks the formula
    # itself (trapezoid on 0.5 mm over ±40/beta: error < 1e-9 of P)
    x = np.linspace(-40 / BETA, 40 / BETA, 200001)
    w = steady.winkler_deflection(x, P, EI, K)
    assert np.trapezoid(K * w, x) == pytest.approx(-P, rel=1e-9)
    assert w[x.size // 2] == pytest.approx(-P * BETA / (2 * K), rel=1e-14)


@pytest.mark.parametrize("c", [0.0, C])
def test_residue_reduces_to_winkler_at_rest(c):
    # V = 0, Omega = 0: damping drops out; both are closed forms, so only rounding differs
    # (~1e-15); 1e-10 leaves room for np.roots.
    W = steady.moving_load_deflection(XI, P, 0.0, EI, M, K, c, 0.0)
    ref = steady.winkler_deflection(XI, P, EI, K)
    assert np.abs(W - ref).max() / np.abs(ref).max() < 1e-10


@pytest.mark.parametrize("alpha", [0.1, 0.5, 0.9, 0.99])
def test_residue_equals_fryba_closed_form(alpha):
    # undamped constant moving load: Fryba's closed form (real, symmetric); rounding only
    W = steady.moving_load_deflection(XI, P, alpha * VCR, EI, M, K, 0.0, 0.0)
    ref = steady.fryba_undamped_deflection(XI, P, alpha * VCR, EI, M, K)
    assert np.abs(W - ref).max() / np.abs(ref).max() < 1e-10


@pytest.mark.parametrize(
    ("speed", "omega", "c"),
    [(50.0, 0.0, C), (111.0, 2 * np.pi * 222, C), (0.5 * VCR, 300.0, 10 * C), (VCR, 0.0, C)],
)
def test_residue_matches_explicit_matching(speed, omega, c):
    # same ODE, coefficients from a 4x4 matching solve instead of residues: rounding only
    W = steady.moving_load_deflection(XI, P, speed, EI, M, K, c, omega)
    ref = _jump_solution(XI, P, speed, omega, c)
    assert np.abs(W - ref).max() / np.abs(ref).max() < 1e-10


def test_receptance_at_zero_frequency_is_moving_constant_load():
    # Omega = 0 receptance == moving constant load (damped: explicit matching; undamped:
    # Fryba), and the receptance is continuous as Omega -> 0 (first order in Omega:
    # 1e-6 rad/s changes W by ~1e-9 of its size, so 1e-7 can only fail on a real jump)
    V = 300 / 3.6
    W0 = steady.moving_load_deflection(XI, P, V, EI, M, K, C, 0.0)
    assert np.abs(W0 - _jump_solution(XI, P, V, 0.0, C)).max() / np.abs(W0).max() < 1e-10
    W0u = steady.moving_load_deflection(XI, P, V, EI, M, K, 0.0, 0.0)
    ref = steady.fryba_undamped_deflection(XI, P, V, EI, M, K)
    assert np.abs(W0u - ref).max() / np.abs(ref).max() < 1e-10
    Wsmall = steady.moving_load_deflection(XI, P, V, EI, M, K, C, 1e-6)
    assert np.abs(Wsmall - W0).max() / np.abs(W0).max() < 1e-7
    R = steady.rail_receptance_matrix(
        np.array([0.0, 3.0]), V, 0.0, CFG.track.rail, CFG.track.foundation
    )
    assert R[0, 1] == pytest.approx(W0[XI == -3.0][0] / P, rel=1e-12)


@pytest.mark.parametrize(
    ("speed", "omega"),
    [(0.0, 0.0), (200 / 3.6, 2 * np.pi * 55.6), (400 / 3.6, 2 * np.pi * 222.2), (VCR, 0.0)],
)
def test_residue_matches_fourier_integral_converged(speed, omega):
    # Fourier integral with doubled cutoff and resolution: the change between the last two
    # levels bounds its error (tail ~ cutoff^-3, measured 9e-8 at (400, 4)); it must be below
    # 1e-6, and the residue solution must agree within 1e-6 of max|W|.
    x = np.linspace(-6.0, 6.0, 13)
    rows = steady.fourier_convergence(
        x, P, speed, EI, M, K, C, omega, levels=((200.0, 2.0), (400.0, 4.0))
    )
    assert rows[-1]["rel_change"] < 1e-6
    assert rows[-1]["rel_diff_residue"] < 1e-6
    # the error falls as the parameters grow (a broken integral would not converge)
    assert rows[-1]["rel_diff_residue"] < rows[0]["rel_diff_residue"]


def test_undamped_profile_symmetric_damped_lags():
    V = 250 / 3.6
    Wu = steady.moving_load_deflection(XI, P, V, EI, M, K, 0.0, 0.0)
    assert np.abs(Wu - Wu[::-1]).max() < 1e-12 * np.abs(Wu).max()
    assert np.abs(Wu.imag).max() < 1e-12 * np.abs(Wu).max()
    x = np.linspace(-1.0, 1.0, 2001)
    Wd = steady.moving_load_deflection(x, P, V, EI, M, K, 10 * C, 0.0)
    # viscous damping makes the deepest point trail the load (measured: 0.18 m behind)
    assert x[np.argmin(Wd.real)] < -0.1
    assert np.abs(Wd - Wd[::-1]).max() > 0.1 * np.abs(Wd).max()


def test_critical_speed_is_minimum_phase_velocity():
    # free waves exp(i kappa x) travel at sqrt((EI kappa^4 + k) / (m kappa^2)); its minimum
    # over kappa is v_cr (grid of 1e-6 beta near the minimum: error ~1e-12, tolerance 1e-9)
    kappa = np.linspace(0.99, 1.01, 20001) * math.sqrt(2) * BETA
    cmin = np.sqrt((EI * kappa**4 + K) / (M * kappa**2)).min()
    assert cmin == pytest.approx(VCR, rel=1e-9)


def test_undamped_critical_speed_refused_and_growth_below():
    for alpha in (1.0, 1.01, 1.5):
        with pytest.raises(ValueError, match="do not split 2 \\+ 2"):
            steady.moving_load_deflection(0.0, P, alpha * VCR, EI, M, K, 0.0, 0.0)
    # approaching v_cr the undamped peak grows as 1 / sqrt(1 - alpha^2)
    for alpha in (0.9, 0.999):
        W = steady.moving_load_deflection(0.0, P, alpha * VCR, EI, M, K, 0.0, 0.0)
        assert W.real == pytest.approx(-P * BETA / (2 * K) / math.sqrt(1 - alpha**2), rel=1e-9)
    # damped beams have a steady state at and above v_cr
    assert np.isfinite(steady.moving_load_deflection(0.0, P, 1.5 * VCR, EI, M, K, C)).all()
    undamped = CFG.replace({"track.foundation.damping": 0.0, "track.foundation.stiffness": 1e3})
    with pytest.raises(hsrdyna.ConfigError, match="speed_kmh"):
        steady.linear_steady_state(undamped, 300.0, 1.0, 0.1)


# ---------------------------------------------------------------------------- vehicle
def test_vehicle_dynamic_stiffness_low_frequency():
    hv = half_vehicle(CFG.vehicle, CFG.scenario.gravity)
    p = CFG.vehicle
    d = hv.wheel_offsets
    ones = np.ones(4)
    S0 = steady.wheel_dynamic_stiffness(hv, 0.0)
    # statically determinate suspension: each bogie (bounce + pitch) follows its two wheels
    # and the car body follows the two bogies, so any static wheel pattern stretches no spring
    # and S(0) vanishes (rounding ~1e-16 of the primary stiffness)
    k1 = p.primary_stiffness / 2
    assert np.abs(S0).max() < 1e-12 * k1
    S50 = steady.wheel_dynamic_stiffness(hv, 2 * np.pi * 50)
    assert np.allclose(S50, S50.T, rtol=1e-12, atol=0)
    # ... but inertia: ones.S.ones -> -Omega^2 * total half mass, d.S.d -> -Omega^2 * pitch
    # inertia about the car centre; corrections are O(Omega^2 Mc / k2), 2e-6 at 0.01 rad/s
    # (measured), 2e-8 at 1e-3 rad/s; rounding in the Schur complement ~1e-8
    omega = 1e-3
    S = steady.wheel_dynamic_stiffness(hv, omega)
    m_tot = (p.car_body_mass + 2 * p.bogie_mass + 4 * p.wheelset_mass) / 2
    j_tot = (
        p.car_body_pitch_inertia
        + 2 * (p.bogie_pitch_inertia + p.bogie_mass * p.bogie_half_distance**2)
        + p.wheelset_mass * (d**2).sum()
    ) / 2
    assert (ones @ S @ ones / -(omega**2)).real == pytest.approx(m_tot, rel=1e-6)
    assert (d @ S @ d / -(omega**2)).real == pytest.approx(j_tot, rel=1e-6)
    # receptance is the inverse of the dynamic stiffness (away from Omega = 0)
    H = steady.wheel_receptance(hv, 2 * np.pi * 50)
    assert np.allclose(H @ steady.wheel_dynamic_stiffness(hv, 2 * np.pi * 50), np.eye(4))


def test_rigid_rail_rigid_contact_limit():
    # foundation 1e6 times stiffer and K_H 1e9 times larger: rail and contact compliances
    # fall to ~1e-6 of the vehicle's at the wheels, so F -> S(Omega) eta within ~1e-5
    stiff = CFG.replace({"track.foundation.stiffness": 6e13, "contact.hertz_constant": 8.6e19})
    st = steady.linear_steady_state(stiff, 100.0, 20.0, 1.0)
    hv = half_vehicle(CFG.vehicle, CFG.scenario.gravity)
    ref = steady.wheel_dynamic_stiffness(hv, st.omega) @ st.irregularity
    assert np.abs(st.force - ref).max() / np.abs(ref).max() < 1e-4


def test_steady_state_is_consistent():
    # the returned amplitudes satisfy the contact law, the rail receptance and the 4x4 form
    # (I/k_H - W + H_v) F = eta of the brief (a different algebraic route): rounding only
    st = steady.linear_steady_state(CFG, 200.0, 1.0, 0.5)
    kh = st.hertz_stiffness
    assert np.allclose(
        st.force,
        kh * (st.rail_displacement + st.irregularity - st.wheel_displacement),
        rtol=1e-10,
        atol=0,
    )
    hv = half_vehicle(CFG.vehicle, CFG.scenario.gravity)
    W = steady.rail_receptance_matrix(
        hv.wheel_offsets, 200 / 3.6, st.omega, CFG.track.rail, CFG.track.foundation
    )
    A = np.eye(4) / kh - W + steady.wheel_receptance(hv, st.omega)
    F = np.linalg.solve(A, st.irregularity)
    assert np.abs(F - st.force).max() < 1e-10 * np.abs(F).max()
    # irregularity phases: wheel i sees a sin(2 pi (V t + d_i - x_r0) / lambda)
    phase = 2 * np.pi * (hv.wheel_offsets - CFG.irregularity.rough_start) / 1.0
    assert np.allclose(st.irregularity, 0.5e-3 * np.exp(1j * phase))
    # linearised Hertz spring 1.5 K_H^(2/3) P0^(1/3)
    kH = hsrdyna.physics.contact.zhai_hertz_constant(0.46)
    assert kh == pytest.approx(1.5 * kH ** (2 / 3) * st.static_wheel_load ** (1 / 3), rel=1e-14)


def test_grid_matches_points_and_scales_linearly():
    ds = steady.steady_state_grid(CFG, [100.0, 300.0], [0.5, 2.0], [0.01, 0.5])
    assert ds.force_amplitude.dims == ("speed_kmh", "wavelength_m", "amplitude_mm", "wheel")
    st = steady.linear_steady_state(CFG, 300.0, 0.5, 0.5)
    got = ds.force_amplitude.sel(speed_kmh=300.0, wavelength_m=0.5, amplitude_mm=0.5).values
    assert np.allclose(got, st.force_amplitude, rtol=1e-12)
    ratio = ds.force_amplitude.sel(amplitude_mm=0.5) / ds.force_amplitude.sel(amplitude_mm=0.01)
    assert np.allclose(ratio, 50.0, rtol=1e-12)
    assert (ds.contact_loss_predicted == (ds.force_amplitude >= ds.static_wheel_load)).all()


# ---------------------------------------------------------------------------- CLI
JSON_KEYS = [
    "speed_kmh",
    "wavelength_m",
    "amplitude_mm",
    "wheel",
    "force_amplitude_N",
    "static_wheel_load_N",
    "daf_lin",
    "contact_loss_predicted",
]


def test_cli_json_schema(capsys):
    rc = cli.main(
        [
            "steady",
            "--speed-kmh",
            "200",
            "--wavelength-m",
            "1",
            "--amplitude-mm",
            "0.01",
            "--json",
            "--set",
            "track.foundation.stiffness=8e7",
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0
    obj = json.loads(out)  # exactly one JSON object, nothing else on stdout
    assert list(obj) == JSON_KEYS
    assert obj["wheel"] == [1, 2, 3, 4]
    assert (obj["speed_kmh"], obj["wavelength_m"], obj["amplitude_mm"]) == (200.0, 1.0, 0.01)
    for key in JSON_KEYS[4:]:
        assert len(obj[key]) == 4
    assert all(isinstance(v, bool) for v in obj["contact_loss_predicted"])
    F, P0 = np.array(obj["force_amplitude_N"]), np.array(obj["static_wheel_load_N"])
    assert np.allclose(obj["daf_lin"], 1 + F / P0, rtol=1e-14)
    cfg = CFG.replace({"track.foundation.stiffness": 8e7})
    assert np.allclose(F, steady.linear_steady_state(cfg, 200, 1, 0.01).force_amplitude)


def test_cli_table(capsys):
    assert (
        cli.main(["steady", "--speed-kmh", "200", "--wavelength-m", "1", "--amplitude-mm", "0.5"])
        == 0
    )
    out = capsys.readouterr().out
    assert "DAF_lin" in out and "yes (linearisation invalid)" in out


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("--speed-kmh", "-3"),
        ("--speed-kmh", "nan"),
        ("--speed-kmh", "inf"),
        ("--speed-kmh", "fast"),
        ("--wavelength-m", "0"),
        ("--amplitude-mm", "-0.1"),
    ],
)
def test_cli_bad_input_exit_2(capsys, option, value):
    args = {"--speed-kmh": "200", "--wavelength-m": "1", "--amplitude-mm": "0.5"}
    args[option] = value
    argv = ["steady", "--json"] + [t for kv in args.items() for t in kv]
    assert cli.main(argv) == 2
    captured = capsys.readouterr()
    assert option in captured.err and repr(value) in captured.err
    assert captured.out == ""


def test_cli_bad_set_exit_2(capsys):
    argv = [
        "steady",
        "--speed-kmh",
        "200",
        "--wavelength-m",
        "1",
        "--amplitude-mm",
        "0.5",
        "--set",
        "track.foundation.stifness=1",
    ]
    assert cli.main(argv) == 2
    assert "stifness" in capsys.readouterr().err


def test_cli_grid_csv(tmp_path, capsys):
    import pandas as pd

    cfg_file = tmp_path / "grid.yaml"
    cfg_file.write_text(
        "study: {speeds_kmh: [150.0, 250.0], wavelengths_m: [1.0], amplitudes_mm: [0.1, 0.2]}\n"
    )
    out = tmp_path / "grid.csv"
    assert cli.main(["steady", "--grid", "--config", str(cfg_file), "--output", str(out)]) == 0
    df = pd.read_csv(out)
    assert len(df) == 2 * 1 * 2 * 4
    row = df[(df.speed_kmh == 250.0) & (df.amplitude_mm == 0.2) & (df.wheel == 4)].iloc[0]
    st = steady.linear_steady_state(CFG, 250.0, 1.0, 0.2)
    assert row.force_amplitude_N == pytest.approx(st.force_amplitude[3], rel=1e-12)
    assert row.frequency_Hz == pytest.approx(250 / 3.6, rel=1e-12)
    capsys.readouterr()
    assert cli.main(["steady", "--grid", "--speed-kmh", "100"]) == 2
    assert "--speed-kmh" in capsys.readouterr().err
    assert cli.main(["steady", "--wavelength-m", "1", "--amplitude-mm", "1"]) == 2
    assert "--speed-kmh is required" in capsys.readouterr().err
