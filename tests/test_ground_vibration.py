"""The receiver measures against direct evaluations of their definitions on synthetic signals.

Figures behind the tolerances (measured, see docs/ground_vibration.md):
- running RMS of a 40 Hz Hann-windowed burst, τ = 0.125 s, against a brute-force trapezoid
  of the integral definition (4e5 points): largest error relative to the peak 5.8e-4,
  1.1e-5, 2.7e-6, 6.7e-7, 1.7e-7 at dt = 1/250 ... 1/4000 s (second order);
- KB: the digital filter's magnitude against 1/sqrt(1 + (5.6/f)²) over 1–200 Hz: largest
  error 1.0e-4, 2.5e-5, 1.0e-6 at dt = 1, 0.5, 0.1 ms.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import trapezoid

from hsrdyna.outputs.ground_vibration import (
    VDB_REFERENCE,
    exponential_average_coefficients,
    kb_digital_response,
    kb_f_max,
    kb_weighting,
    receiver_measures,
    receiver_measures_from_response,
    running_rms,
    running_rms_max,
    vdb,
    vdb_margin,
    velocity_band_levels,
)


def test_sine_running_rms_tends_to_amplitude_over_root_two():
    """Steady state of the exponential average of A² sin²(ωt) = A²(1 − cos 2ωt)/2:
    A²/2 (1 − Re[e^{2iωt} / (1 + 2iωτ)]); its mean is A²/2, so the running RMS → A/√2 with a
    ripple of relative amplitude ≈ 1 / (2 sqrt(1 + (2ωτ)²)) (3.2e-3 here)."""
    a, f, tau, dt = 3e-3, 12.5, 1.0, 1e-3
    w = 2 * np.pi * f
    t = np.arange(0, 12.0, dt)
    r = running_rms(a * np.sin(w * t), dt, tau)
    late = t > 11.0  # the start-up term e^{-t/τ} is 2e-5 of the mean by then
    exact = a * np.sqrt(0.5 * (1 - np.real(np.exp(2j * w * t[late]) / (1 + 2j * w * tau))))
    np.testing.assert_allclose(r[late], exact, rtol=3e-5)  # measured 1.7e-5 (start-up tail)
    assert abs(np.mean(r[late] ** 2) / (a**2 / 2) - 1) < 1e-4  # mean square A²/2
    assert np.abs(r[late] / (a / np.sqrt(2)) - 1).max() < 3.3e-3


def test_step_in_v_squared_gives_exponential_approach():
    tau, dt = 0.125, 1e-3
    t = np.arange(0, 1.0, dt)
    v = np.full_like(t, 2.0)  # constant from the first sample: w = 4 for t >= t_0
    r = running_rms(v, dt, tau)
    exact = 2.0 * np.sqrt(1 - np.exp(-t / tau))
    # w is exactly constant (piecewise linear) after t_0, so the recursion is exact
    np.testing.assert_allclose(r, exact, rtol=1e-12, atol=1e-12)


def test_recursion_coefficients_reduce_to_trapezoid_for_small_steps():
    a, b0, b1 = exponential_average_coefficients(1e-6, 1.0)
    assert a == pytest.approx(np.exp(-1e-6), rel=1e-15)
    assert b0 == pytest.approx(0.5e-6, rel=1e-6)
    assert b1 == pytest.approx(0.5e-6, rel=1e-6)
    # the three always integrate a constant exactly: b0 + b1 = 1 - a
    a, b0, b1 = exponential_average_coefficients(0.3, 0.125)
    assert b0 + b1 == pytest.approx(1 - a, rel=1e-14)


def _burst(t):
    on = (t >= 0.2) & (t <= 0.7)
    return 2e-3 * np.sin(2 * np.pi * 40.0 * t) * on * np.sin(np.pi * (t - 0.2) / 0.5) ** 2


def _brute_running_rms(tk: float, tau: float, n: int = 400001) -> float:
    s = np.linspace(0.0, tk, n)
    return float(np.sqrt(trapezoid(_burst(s) ** 2 * np.exp(-(tk - s) / tau) / tau, s)))


@pytest.mark.parametrize(("fs", "tol"), [(500, 3e-5), (2000, 2e-6)])
def test_tone_burst_against_brute_force_integral(fs, tol):
    """Measured 1.1e-5 at 500 Hz and 6.7e-7 at 2 kHz (second order): tolerance ~3x that."""
    tau, dt = 0.125, 1.0 / fs
    tc = np.array([0.3, 0.45, 0.6, 0.7, 0.9, 1.2])
    ref = np.array([_brute_running_rms(tk, tau) for tk in tc])
    t = np.arange(0, 1.3 + dt / 2, dt)
    r = running_rms(_burst(t), dt, tau)
    err = np.abs(r[np.round(tc / dt).astype(int)] - ref) / ref.max()
    assert err.max() < tol


def test_running_rms_is_per_column_and_maximum():
    dt = 1e-3
    t = np.arange(0, 3.0, dt)
    v = np.stack([np.sin(2 * np.pi * 10 * t), 2 * _burst(t)], axis=1)
    r = running_rms(v, dt, 1.0)
    np.testing.assert_allclose(r[:, 1], running_rms(2 * _burst(t), dt, 1.0), rtol=1e-14)
    np.testing.assert_allclose(running_rms_max(v, dt), r.max(axis=0), rtol=0)


@pytest.mark.parametrize("f", [2.0, 5.6, 16.0, 63.0])
def test_kb_steady_state_gain(f):
    dt = 5e-4
    t = np.arange(0, 4.0, dt)
    y = kb_weighting(np.sin(2 * np.pi * f * t), dt)
    late = t > 2.0  # start-up decays with e^{-2π 5.6 t}: 1e-30 by then
    basis = np.stack([np.sin(2 * np.pi * f * t[late]), np.cos(2 * np.pi * f * t[late])], 1)
    coef = np.linalg.lstsq(basis, y[late], rcond=None)[0]
    target = 1 / np.sqrt(1 + (5.6 / f) ** 2)
    # the digital response is within 2.5e-5 of the definition at dt = 0.5 ms (1–200 Hz)
    assert np.hypot(*coef) == pytest.approx(target, abs=3e-5)
    assert abs(kb_digital_response(np.array([f]), dt)[0]) == pytest.approx(target, abs=3e-5)


def test_kb_f_max_of_a_sustained_sine():
    """A sine of amplitude A at f: the KB_F peaks at |H_KB(f)| A sqrt((1 + 1/sqrt(1 + (2ωτ)²))/2)
    (the steady maximum of the exponential average of sin², see the sine test above)."""
    a, f, dt, tau = 1e-3, 20.0, 5e-4, 0.125
    t = np.arange(0, 3.0, dt)
    kb = kb_f_max(a * np.sin(2 * np.pi * f * t), dt)
    g = 1 / np.sqrt(1 + (5.6 / f) ** 2)
    peak = np.sqrt(0.5 * (1 + 1 / np.sqrt(1 + (4 * np.pi * f * tau) ** 2)))
    assert kb == pytest.approx(1e3 * a * g * peak, rel=1e-4)


def test_vdb_of_known_rms_and_margin():
    assert vdb(VDB_REFERENCE) == pytest.approx(0.0, abs=1e-12)
    assert vdb(10 * VDB_REFERENCE) == pytest.approx(20.0, rel=1e-12)
    # 72 VdB is 1.0e-4 m/s (FTA: 72 VdB = 0.004 in/s re 1e-6 in/s)
    assert vdb(2.54e-8 * 10 ** (72 / 20)) == pytest.approx(72.0, rel=1e-12)
    np.testing.assert_allclose(vdb_margin(np.array([70.0, 75.0])), [-2.0, 3.0])
    assert vdb(0.0) == -np.inf
    with pytest.raises(ValueError, match="rms"):
        vdb(-1.0)
    with pytest.raises(ValueError, match="criterion_vdb"):
        vdb_margin(70.0, np.nan)


def test_band_levels_of_a_band_centred_tone():
    """A sine at the 31.5 Hz mid-band over an integer number of periods: all its mean square
    A²/2 lands in that band (periodogram bin exactly on f)."""
    a, dt = 1e-4, 1e-3
    f = 1000 * 10 ** (-15 / 10)  # exact base-10 mid-band 31.62 Hz
    n = int(round(40 / f / dt))  # near 40 periods
    t = np.arange(n) * dt
    fi = round(f * n * dt) / (n * dt)  # on a bin
    centre, level = velocity_band_levels(a * np.sin(2 * np.pi * fi * t), dt)
    k = int(np.argmin(np.abs(centre - f)))
    assert level[k] == pytest.approx(10 * np.log10(a**2 / 2 / 1e-18), abs=1e-9)
    others = np.delete(level, k)
    assert np.nanmax(others) < level[k] - 60


def test_receiver_measures_dataset():
    dt = 1e-3
    t = np.arange(0, 4.0, dt)
    v = np.stack([1e-4 * np.sin(2 * np.pi * 10 * t), 3e-4 * _burst(t) / 2e-3], axis=1)
    ds = receiver_measures(t, v, [10.0, 20.0], [8.0, 16.0], criterion_vdb=70.0)
    assert ds.receiver_velocity.dims == ("time", "receiver")
    assert ds.receiver_velocity_band_level.dims == ("band", "receiver")
    for name, unit in [
        ("receiver_velocity", "m s-1"),
        ("receiver_running_rms_max", "m s-1"),
        ("receiver_vdb", "dB"),
        ("receiver_vdb_margin", "dB"),
        ("receiver_kb_f_max", "mm s-1"),
        ("receiver_velocity_band_level", "dB"),
        ("receiver_x", "m"),
        ("receiver_y", "m"),
    ]:
        assert ds[name].attrs["units"] == unit
        assert ds[name].attrs["long_name"]
    np.testing.assert_allclose(ds.receiver_running_rms_max, running_rms_max(v, dt))
    np.testing.assert_allclose(ds.receiver_vdb_margin, ds.receiver_vdb - 70.0)
    np.testing.assert_allclose(ds.receiver_kb_f_max, kb_f_max(v, dt))
    np.testing.assert_allclose(ds.receiver_y, [8.0, 16.0])


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: running_rms(np.ones(10), 0.0, 1.0), "dt"),
        (lambda: running_rms(np.ones(10), 1e-3, -1.0), "tau"),
        (lambda: running_rms(np.array([1.0, np.nan]), 1e-3, 1.0), "finite"),
        (lambda: kb_weighting(np.ones(10), 0.1), "f0"),
        (lambda: receiver_measures(np.arange(5.0), np.ones((5, 1)), [0.0], [-1.0]), "receiver_y"),
        (lambda: receiver_measures(np.arange(4.0), np.ones((5, 1)), [0.0], [1.0]), "time"),
    ],
)
def test_bad_input_is_refused(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_receiver_measures_from_a_propagation_result():
    from hsrdyna.soil.propagation import propagate_to_receivers

    def green(r, f):
        w = 2 * np.pi * np.asarray(f)[None, :]
        r = np.asarray(r)[:, None]
        return np.exp(-1j * w * r / 200.0) / (1e8 * r * (1 + 1j * w / 300.0))

    dt = 2e-3
    t = np.arange(0, 2.0, dt)
    force = 1e4 * np.exp(-(((t - 1.0) / 0.05) ** 2))[:, None]
    res = propagate_to_receivers(force, dt, [0.0], [0.0, 0.0], [8.0, 16.0], green,
                                 c_min=200.0, decay_time_s=0.2, f_max_hz=200.0)  # fmt: skip
    ds = receiver_measures_from_response(res, [0.0, 0.0], [8.0, 16.0])
    assert ds.sizes["time"] == res.velocity.shape[0] > t.size
    np.testing.assert_allclose(ds.receiver_running_rms_max, running_rms_max(res.velocity, dt))
    assert ds.receiver_velocity.attrs["record_extension_s"] == res.extension_s
    assert "200 Hz" in ds.receiver_velocity.attrs["lowpass"]
    assert np.all(ds.receiver_tail_fraction < 1e-6)
    # farther receiver, lower level
    assert ds.receiver_vdb[1] < ds.receiver_vdb[0]
