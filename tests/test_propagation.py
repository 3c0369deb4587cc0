"""The chain force -> soil -> receiver velocity, on synthetic Green's functions with known
time-domain responses, and once on the package's layered-soil Green's function.

Synthetic soils (causal, closed form in time):
- ``wave_1dof``: ``H = e^{-iωr/c} / (r m (ω_n² − ω² + 2iζω_nω))`` — a wave at speed ``c``
  through a 1-DOF resonance (20 Hz, ζ = 0.05); velocity impulse response
  ``−(1/r) ġ(t − r/c)``, ``ġ(t) = e^{−ζω_n t}(cos ω_d t − ζω_n/ω_d sin ω_d t) / m``;
- ``wave_static``: ``H = e^{-iωr/c} / (k r)`` — the static ``1/r`` field carried at ``c``.

Measured figures behind the tolerances (docs/ground_vibration.md):
- harmonic source, 2.5–4.5 s of a 6 s record, callable H low-passed at 100 Hz: 2.4e-7;
  through a table (Δr = 0.05 m, Δf = 0.05 Hz, phase removed at c): 4.2e-7;
- Hann pulse near the end: error against the closed form 6.0e-5 of the peak (dt = 1 ms);
  start of the record 1.1e-6 of the peak; with the extension cut to 0.05, 0.2, 0.5, 1.0 s
  the start picks up 0.46, 0.21, 1.7e-2, 1.4e-3 of the peak (wrap-around), and
  ``tail_fraction`` is 0.57, 0.11, 7.5e-4, 5.0e-6;
- moving load, V/c = 0.005, 0.01, 0.02: 2.0e-5, 8.3e-5, 3.3e-4 (≈ 0.8 (V/c)², second order:
  the retardation cancels at first order for a uniformly moving source);
- table interpolation in distance, N points per wavelength: 8.5e-3, 5.3e-4, 3.3e-5 at
  N = 8, 16, 32.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from hsrdyna.soil.propagation import (
    GreenGrid,
    interpolate_green,
    interpolation_error_estimate,
    lagrange_weights,
    propagate_to_receivers,
    record_extension,
    tabulate_green,
)

WN, ZETA, C = 2 * np.pi * 20.0, 0.05, 200.0
WD = WN * np.sqrt(1 - ZETA**2)


def wave_1dof(r, f):
    w = 2 * np.pi * np.asarray(f, dtype=float)[None, :]
    r = np.asarray(r, dtype=float)[:, None]
    return 1e-6 * np.exp(-1j * w * r / C) / (r * (WN**2 - w**2 + 2j * ZETA * WN * w))


def g_dot(t):
    """Velocity impulse response of the 1-DOF part (×1e-6, m = 1)."""
    return np.where(
        t >= 0,
        1e-6 * np.exp(-ZETA * WN * t) * (np.cos(WD * t) - ZETA * WN / WD * np.sin(WD * t)),
        0.0,
    )


def wave_static(c, k=1e8):
    def green(r, f):
        w = 2 * np.pi * np.asarray(f, dtype=float)[None, :]
        r = np.asarray(r, dtype=float)[:, None]
        return np.exp(-1j * w * r / c) / (k * r)

    return green


def test_lagrange_weights_reproduce_cubics():
    nodes = np.sort(np.random.default_rng(1).uniform(0, 10, 12))
    x = np.linspace(nodes[0], nodes[-1], 57)
    w = lagrange_weights(nodes, x)
    for p in ([1.0], [0.3, -2.0], [1.0, 0.0, -0.5, 0.1]):
        np.testing.assert_allclose(w @ np.polyval(p, nodes), np.polyval(p, x), atol=1e-11)
    with pytest.raises(ValueError, match="outside the tabulated range"):
        lagrange_weights(nodes, [nodes[-1] + 1.0])


@pytest.mark.parametrize(("n_per_wavelength", "tol"), [(8, 1.2e-2), (16, 8e-4), (32, 5e-5)])
def test_distance_interpolation_converges(n_per_wavelength, tol):
    """Measured 8.5e-3, 5.3e-4, 3.3e-5 (fourth order); the table's own estimate is above."""
    f = np.array([100.0])
    dr = C / 100.0 / n_per_wavelength
    r = np.arange(2.0, 60.0 + dr / 2, dr)
    ft = np.arange(4) * 100.0 / 3
    table = GreenGrid(r, ft, wave_1dof(r, ft))
    rq = np.linspace(5, 55, 2001)
    err = np.max(np.abs(interpolate_green(table, rq, f) - wave_1dof(rq, f)) / abs(wave_1dof(rq, f)))
    assert err < tol
    assert interpolation_error_estimate(table, rq)[0] > 0.5 * err


def test_frequency_interpolation_and_its_estimate():
    """Δf = 0.156 Hz (64 points per 1/(r/c)): measured 5.5e-4, estimate 1.0e-3 (the 0 Hz node
    is left out of every stencil for f > 0)."""
    r = np.array([20.0])
    df = C / r[0] / 64
    ft = np.arange(0, 200 + df, df)
    rt = np.array([1.0, 10.0, 20.0, 30.0])
    table = GreenGrid(rt, ft, wave_1dof(rt, ft))
    fq = np.linspace(0, 190, 4001)
    h = wave_1dof(r, fq)[0]
    err = np.max(np.abs(interpolate_green(table, r, fq)[0] - h)) / np.abs(h).max()
    assert err < 8e-4
    est = interpolation_error_estimate(table, r)[1]
    assert err < est < 3 * err


def test_harmonic_source_gives_i_omega_h():
    """cos(ω t) from t = 0: in the middle of the record (start-up decayed as e^{−ζω_n t} =
    2e-7 by 2.5 s; the taper's acausal ringing before the record's end not yet felt) the
    velocity is Re(−iω H e^{iωt}) (up = −H F_down); measured 2.4e-7."""
    dt, f0 = 1e-3, 13.0
    w0 = 2 * np.pi * f0
    t = np.arange(0, 6.0, dt)
    res = propagate_to_receivers(
        np.cos(w0 * t)[:, None], dt, [0.0], [3.0], [4.0], wave_1dof,
        c_min=C, decay_time_s=1.5, f_max_hz=100.0,
    )  # fmt: skip
    exact = np.real(-1j * w0 * wave_1dof([5.0], [f0])[0, 0] * np.exp(1j * w0 * t))
    mid = (t > 2.5) & (t < 4.5)
    err = np.abs(res.velocity[: t.size, 0][mid] - exact[mid]).max() / np.abs(exact).max()
    assert err < 1e-6
    assert res.lowpass_hz == (80.0, 100.0)
    assert res.n_record == t.size
    assert res.extension_s >= res.required_extension_s == pytest.approx(5.0 / C + 1.5)


def test_harmonic_source_through_a_table():
    """The same through a table (Δr = 0.05 m, Δf = 0.05 Hz): the error is the table's."""
    dt, f0 = 1e-3, 13.0
    w0 = 2 * np.pi * f0
    t = np.arange(0, 6.0, dt)
    table = tabulate_green(wave_1dof, np.arange(1.0, 10.0, 0.05), np.arange(0, 4001) * 0.05)
    res = propagate_to_receivers(
        np.cos(w0 * t)[:, None], dt, [0.0], [3.0], [4.0], table, c_min=C, decay_time_s=1.5
    )
    exact = np.real(-1j * w0 * wave_1dof([5.0], [f0])[0, 0] * np.exp(1j * w0 * t))
    mid = (t > 2.5) & (t < 4.5)
    err = np.abs(res.velocity[: t.size, 0][mid] - exact[mid]).max() / np.abs(exact).max()
    assert res.lowpass_hz == (160.0, 200.0)  # Nyquist 500 Hz > the table's 200 Hz
    assert err < max(3 * max(res.interpolation_error), 1e-6)
    with pytest.raises(ValueError, match="Nyquist"):
        propagate_to_receivers(
            np.cos(w0 * t)[:, None], dt, [0.0], [3.0], [4.0], table,
            c_min=C, above_table="refuse",
        )  # fmt: skip
    coarse = tabulate_green(wave_1dof, np.arange(1.0, 10.0, 0.05), np.arange(0, 201) * 1.0)
    with pytest.raises(ValueError, match="too coarse"):
        propagate_to_receivers(np.cos(w0 * t)[:, None], dt, [0.0], [3.0], [4.0], coarse, c_min=C)


def _pulse(t, ta, tp):
    return np.where((t >= ta) & (t <= ta + tp), np.sin(np.pi * (t - ta) / tp) ** 2, 0.0)


def test_no_wrap_around_of_a_pulse_near_the_end():
    """A 20 ms Hann pulse 0.1 s before the end of a 3 s record: its full response lies in the
    extended record (against the closed form), nothing reaches the start; a too-short
    extension makes it wrap and ``tail_fraction`` says so."""
    dt, ta, tp = 1e-3, 2.9, 0.02
    t = np.arange(3000) * dt
    force = 1e3 * _pulse(t, ta, tp)[:, None]
    r = 5.0
    res = propagate_to_receivers(force, dt, [0.0], [3.0], [4.0], wave_1dof, c_min=C,
                                 decay_time_s=2.0)  # fmt: skip
    tt = res.time_s
    exact = np.empty(tt.size)
    for n, x in enumerate(tt):  # −(1/r) ∫ ġ(x − r/c − s) P(s) ds, split at the arrival
        hi = min(ta + tp, x - r / C)
        if hi <= ta:
            exact[n] = 0.0
            continue
        s = np.linspace(ta, hi, 801)
        exact[n] = -np.trapezoid(g_dot(x - r / C - s) * 1e3 * _pulse(s, ta, tp), s) / r
    peak = np.abs(exact).max()
    assert np.abs(res.velocity[:, 0] - exact).max() < 2e-4 * peak
    assert np.abs(res.velocity[: int(2.5 / dt), 0]).max() < 1e-5 * peak
    assert res.tail_fraction[0] < 1e-6
    short = propagate_to_receivers(force, dt, [0.0], [3.0], [4.0], wave_1dof, c_min=C,
                                   extension_s=0.2)  # fmt: skip
    assert np.abs(short.velocity[: int(2.5 / dt), 0]).max() > 0.1 * peak
    assert short.tail_fraction[0] > 0.05


def test_superposition_and_reciprocity():
    rng = np.random.default_rng(7)
    dt = 2e-3
    f1, f2 = rng.normal(size=(2, 1500)) * 1e3
    kw = dict(c_min=C, extension_s=1.0, f_max_hz=150.0)
    both = propagate_to_receivers(np.stack([f1, f2], 1), dt, [-4.0, 6.5], [1.0, 2.0],
                                  [3.0, 8.0], wave_1dof, **kw)  # fmt: skip
    one = propagate_to_receivers(f1[:, None], dt, [-4.0], [1.0, 2.0], [3.0, 8.0], wave_1dof, **kw)
    two = propagate_to_receivers(f2[:, None], dt, [6.5], [1.0, 2.0], [3.0, 8.0], wave_1dof, **kw)
    scale = np.abs(both.velocity).max()
    assert np.abs(both.velocity - one.velocity - two.velocity).max() < 1e-12 * scale
    # reciprocity: source at x_a, receiver at (x_b, y)  <->  source at x_b, receiver at (x_a, y)
    ab = propagate_to_receivers(f1[:, None], dt, [-4.0], [6.5], [3.0], wave_1dof, **kw)
    ba = propagate_to_receivers(f1[:, None], dt, [6.5], [-4.0], [3.0], wave_1dof, **kw)
    np.testing.assert_allclose(ab.velocity, ba.velocity, rtol=0, atol=1e-14 * scale)
    # symmetric sources share one distance: same result as two separate runs
    sym = propagate_to_receivers(np.stack([f1, f2], 1), dt, [-3.0, 3.0], [0.0], [4.0],
                                 wave_1dof, **kw)  # fmt: skip
    s1 = propagate_to_receivers(f1[:, None], dt, [-3.0], [0.0], [4.0], wave_1dof, **kw)
    s2 = propagate_to_receivers(f2[:, None], dt, [3.0], [0.0], [4.0], wave_1dof, **kw)
    np.testing.assert_allclose(sym.velocity, s1.velocity + s2.velocity, atol=1e-12 * scale)


@pytest.mark.parametrize(("speed", "dx", "tol"), [(1.0, 0.05, 3e-5), (4.0, 0.2, 4.5e-4)])
def test_slow_moving_constant_load_gives_the_quasi_static_field(speed, dx, tol):
    """P moving at V over sources every dx (shared by linear interpolation, like sleepers),
    static H = e^{−iωr/c}/(k r), low-passed at 10 Hz below the source-passing frequency
    V/dx = 20 Hz: the receiver at y = 10 m sees v = d/dt(−P/(k R(t))) = P V x / (k R³);
    measured 2.0e-5 and 3.3e-4 ≈ 0.8 (V/c)² at V/c = 0.005 and 0.02."""
    k, p, y, x0, length, dt = 1e8, 1e5, 10.0, -60.0, 120.0, 0.01
    t = np.arange(0, length / speed, dt)
    xs = np.arange(x0 - 1, x0 + length + 1 + dx / 2, dx)
    xl = x0 + speed * t
    force = p * np.clip(1 - np.abs(xl[:, None] - xs[None, :]) / dx, 0, None)
    res = propagate_to_receivers(force, dt, xs, [0.0], [y], wave_static(C, k), c_min=C,
                                 decay_time_s=0.1, f_max_hz=10.0)  # fmt: skip
    big_r = np.hypot(xl, y)
    v_qs = p / k * xl * speed / big_r**3
    mid = (t > 0.25 * t[-1]) & (t < 0.75 * t[-1])
    err = np.abs(res.velocity[: t.size, 0][mid] - v_qs[mid]).max() / np.abs(v_qs).max()
    assert err < tol


def test_record_extension_rule():
    assert record_extension(100.0, 200.0, 0.5) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="c_min"):
        record_extension(100.0, 0.0, 0.5)
    with pytest.raises(ValueError, match="decay_time_s"):
        record_extension(100.0, 200.0, -1.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(force=np.ones(5)), "force"),
        (dict(source_x=[0.0, 1.0]), "source_x"),
        (dict(receiver_y=[-1.0]), "receiver_y"),
        (dict(receiver_x=[0.0], receiver_y=[0.0]), "lies on a source"),
        (dict(dt=0.0), "dt"),
        (dict(above_table="clip"), "above_table"),
    ],
)
def test_bad_input_is_refused(kwargs, match):
    args = dict(force=np.ones((50, 1)), dt=1e-3, source_x=[0.0], receiver_x=[1.0],
                receiver_y=[2.0], green=wave_1dof)  # fmt: skip
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        propagate_to_receivers(**args, c_min=C)


def test_table_distance_range_is_checked():
    table = tabulate_green(wave_1dof, np.linspace(1.0, 5.0, 40), np.arange(0, 401) * 0.5)
    with pytest.raises(ValueError, match="outside the Green's function table"):
        propagate_to_receivers(np.ones((50, 1)), 1e-3, [0.0], [10.0], [1.0], table, c_min=C)


@pytest.mark.slow
def test_timing_300_sources_4_receivers_20000_samples():
    """Measured 1.4–2.1 s on this 2-core machine under load (docs/ground_vibration.md);
    bound 30 s."""
    rng = np.random.default_rng(3)
    dt = 2.5e-4
    force = rng.normal(size=(20000, 300))
    xs = 0.6 * np.arange(300) - 90.0
    table = tabulate_green(wave_1dof, np.arange(1.0, 120.0, 0.1), np.arange(0, 5001) * 0.05)
    t0 = time.perf_counter()
    res = propagate_to_receivers(force, dt, xs, [0.0, 0.0, 0.0, 0.0], [8.0, 16.0, 32.0, 64.0],
                                 table, c_min=C, decay_time_s=0.5, check_tail=False,
                                 max_interpolation_error=1.0)  # fmt: skip
    assert time.perf_counter() - t0 < 30.0
    assert res.velocity.shape[1] == 4


HALF_SPACE = [dict(thickness=None, shear_wave_speed=250.0, compression_wave_speed=500.0,
                   density=1900.0, damping_ratio=0.03)]  # fmt: skip


@pytest.fixture(scope="module")
def half_space_table():
    """The package's H of the default half-space, 8–12 m × 0–25 Hz (Δr = 0.5 m, Δf = 0.125 Hz),
    from ``hsrdyna.soil.green_table`` (no disk cache)."""
    soil = pytest.importorskip("hsrdyna.soil")
    if not hasattr(soil, "green_table"):
        pytest.skip("hsrdyna.soil.green_table not available")
    return soil.green_table(HALF_SPACE, np.arange(8.0, 12.01, 0.5), np.arange(0, 201) * 0.125,
                            use_cache=False)  # fmt: skip


def test_with_the_layered_soil_green_function(half_space_table):
    """The package's H (hsrdyna.soil) on the default half-space: a harmonic source through
    its table gives iω H at the receiver; the tolerance is 3 times the table's own
    interpolation estimate (measured 4.3e-5 with this table; estimate 1.1e-3)."""
    from hsrdyna.soil import surface_green

    dt, f0 = 2e-3, 10.0
    w0 = 2 * np.pi * f0
    t = np.arange(0, 4.0, dt)
    res = propagate_to_receivers(np.cos(w0 * t)[:, None], dt, [0.0], [6.0], [8.0],
                                 half_space_table, c_min=230.0, decay_time_s=1.0)  # fmt: skip
    assert res.lowpass_hz == (20.0, 25.0)
    h = surface_green(HALF_SPACE, [10.0], [f0])[0, 0]
    exact = np.real(-1j * w0 * h * np.exp(1j * w0 * t))
    mid = (t > 1.5) & (t < 3.0)
    err = np.abs(res.velocity[: t.size, 0][mid] - exact[mid]).max() / np.abs(exact).max()
    assert err < max(3 * max(res.interpolation_error), 1e-4)


def test_the_soil_packages_cached_table_is_taken_as_is(half_space_table):
    """``hsrdyna.soil.green_table``'s table (attributes distance_m, frequency_hz, green) goes
    in directly and gives the same velocity as the same values in a GreenGrid."""
    table = half_space_table
    dt = 2e-3
    force = np.cos(2 * np.pi * 10.0 * np.arange(0, 2.0, dt))[:, None]
    kw = dict(c_min=230.0, decay_time_s=1.0, check_tail=False)
    a = propagate_to_receivers(force, dt, [0.0], [6.0], [8.0], table, **kw)
    grid = GreenGrid(table.distance_m, table.frequency_hz, table.green)
    b = propagate_to_receivers(force, dt, [0.0], [6.0], [8.0], grid, **kw)
    np.testing.assert_array_equal(a.velocity, b.velocity)


def test_automatic_decay_time_meets_its_tail_tolerance():
    """The synthetic 1-DOF soil rings with e^{−ζω_n t} (6.3 s⁻¹): ``"auto"`` extends until the
    tail is below 1e-6 and the velocity then agrees with a 4 s extension to sqrt(1e-6)."""
    rng = np.random.default_rng(11)
    dt = 2e-3
    force = rng.normal(size=(1000, 2)) * 1e3
    kw = dict(c_min=C, f_max_hz=150.0)
    auto = propagate_to_receivers(force, dt, [0.0, 5.0], [2.0], [6.0], wave_1dof,
                                  decay_time_s="auto", **kw)  # fmt: skip
    assert auto.tail_fraction[0] <= 1e-6
    assert auto.required_extension_s == pytest.approx(np.hypot(3.0, 6.0) / C + 1.6)
    ref = propagate_to_receivers(force, dt, [0.0, 5.0], [2.0], [6.0], wave_1dof,
                                 extension_s=4.0, **kw)  # fmt: skip
    n = auto.velocity.shape[0]
    scale = np.abs(ref.velocity).max()
    assert np.abs(auto.velocity[:, 0] - ref.velocity[:n, 0]).max() < 1e-3 * scale
    with pytest.raises(ValueError, match="decay_time_s"):
        propagate_to_receivers(force, dt, [0.0, 5.0], [2.0], [6.0], wave_1dof,
                               decay_time_s="long", **kw)  # fmt: skip


def test_phase_removal_on_the_half_space():
    """Taking the phase e^{-iωr/c_min} out before interpolating (the default of
    propagate_to_receivers) on the package's half-space H (c_min = c_R = 233.1 m/s):
    in distance (Δr = 0.5 m, 200 Hz, 10–30 m) measured 2.8e-3 against 0.59 without; in
    frequency (Δf = 0.5 Hz, 50 m, 1–55 Hz) 2.0e-5 against 4.5e-3 without, and the table's
    own estimate (6.2e-5) above it."""
    soil = pytest.importorskip("hsrdyna.soil")
    c_r = soil.lowest_wave_speed(HALF_SPACE)
    assert c_r == pytest.approx(233.13, rel=1e-3)
    ft = np.arange(4) * 200.0 / 3  # only the 200 Hz column is used
    rt = np.arange(8.0, 32.01, 0.5)
    grid = GreenGrid(rt, ft, soil.surface_green(HALF_SPACE, rt, ft))
    rq = np.linspace(10, 30, 201)
    href = soil.surface_green(HALF_SPACE, rq, [200.0])[:, 0]
    scale = np.abs(href).max()
    with_phase = interpolate_green(grid, rq, [200.0], c_r)[:, 0]
    plain = interpolate_green(grid, rq, [200.0])[:, 0]
    assert np.abs(with_phase - href).max() / scale < 4e-3
    assert np.abs(plain - href).max() / scale > 0.1
    ft = np.arange(0, 60.01, 0.5)
    rt = np.arange(46.0, 54.01, 1.0)
    grid = GreenGrid(rt, ft, soil.surface_green(HALF_SPACE, rt, ft))
    fq = np.linspace(1, 55, 301)
    href = soil.surface_green(HALF_SPACE, [50.0], fq)[0]
    err = np.abs(interpolate_green(grid, [50.0], fq, c_r)[0] - href).max() / np.abs(href).max()
    assert err < 3e-5
    assert interpolation_error_estimate(grid, [50.0], phase_speed_m_s=c_r)[1] > err
    plain = np.abs(interpolate_green(grid, [50.0], fq)[0] - href).max() / np.abs(href).max()
    assert plain > 1e-3
