"""soil.green: the surface Green's function against Boussinesq, Lamb's Rayleigh far field, an
independent quadrature, refinement of its own grid, and disba's fundamental mode.

Figures measured when these tests were written (docs/soil.md has the full tables):
* Boussinesq (homogeneous, f = 0): exact to round-off; split half-space at f = 0: 1e-7.
* Lamb's far field, 50 Hz, beta = 0.01, r = 100-140 m: |H/H_R - 1| <= 1.3 % (body waves, which
  decay like r^-2 against r^-1/2), phase speed from the phase gradient 3.3e-4 from c_R.
* Independent quadrature (J0 zeros + Wynn epsilon, Boussinesq-only subtraction), 1 m of
  C_s = 80 m/s over C_s = 300 m/s, beta = 1 %: <= 6e-11 except r = 200 m, f = 250 Hz
  (|H| = 4.8e-6 of the static term): 1.9e-7.
* Refinement of all grid parameters (4 soils, r = 1..200 m, f = 0..250 Hz): <= 2.8e-6 where
  |H| >= 1e-7 of the static term (1/(2 pi mu r) of the top layer).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from scipy.special import hankel2, j0, jn_zeros

from hsrdyna.soil import Soil, surface_flexibility, surface_green
from hsrdyna.soil.dispersion import fundamental_phase_velocity, rayleigh_wave_speed
from hsrdyna.soil.green import GreenOptions


def layer(h, cs, cp, rho, beta):
    return {
        "thickness": h,
        "shear_wave_speed": cs,
        "compression_wave_speed": cp,
        "density": rho,
        "damping_ratio": beta,
    }


HS = [layer(None, 250.0, 500.0, 1900.0, 0.03)]
SOFT = [layer(1.0, 80.0, 200.0, 1800.0, 0.01), layer(None, 300.0, 600.0, 2000.0, 0.01)]
THREE = [
    layer(1.0, 100.0, 250.0, 1800.0, 0.01),
    layer(3.0, 200.0, 400.0, 1900.0, 0.02),
    layer(None, 400.0, 800.0, 2000.0, 0.02),
]
STIFF = [layer(2.0, 300.0, 600.0, 1900.0, 0.02), layer(None, 1000.0, 1900.0, 2200.0, 0.01)]


def static_scale(soil, r):
    top = Soil.from_config(soil).layers[0]
    return (1 - top.poisson_ratio) / (2 * np.pi * top.density * top.shear_wave_speed**2 * r)


# --- independent reference -------------------------------------------------------------------


def wynn(s):
    """Wynn's epsilon algorithm on partial sums ``s``: the last even-column estimate."""
    prev = np.zeros(len(s) + 1, dtype=complex)
    cur = np.asarray(s, dtype=complex)
    best = cur[-1]
    col = 0
    while cur.size > 1:
        d = cur[1:] - cur[:-1]
        if np.any(d == 0):
            break
        prev, cur = cur, prev[1 : cur.size] + 1.0 / d
        col += 1
        if col % 2 == 0:
            best = cur[-1]
    return best


def reference_green(layers, r, f, nodes=20, n_tail=40):
    """H(r, f) by a different quadrature: Boussinesq subtracted only, Gauss-Legendre between the
    zeros of J0(kr) (subdivided to a quarter of the pole half-width beta k), the alternating tail
    summed by Wynn's epsilon algorithm (Longman's method)."""
    soil = Soil.from_config(layers)
    top = soil.layers[0]
    w = 2 * np.pi * f
    c0 = (1 - top.poisson_ratio) / top.shear_modulus(w)
    beta = min(x.damping_ratio for x in soil.layers)
    cs_min = min(x.shear_wave_speed for x in soil.layers)
    h = top.thickness or np.inf
    k_a = max(4 * w / cs_min, 40 / h, 10 / r)
    nz = int(k_a * r / np.pi) + n_tail + 2
    z = np.concatenate([[0.0], jn_zeros(0, nz) / r])
    x, wt = np.polynomial.legendre.leggauss(nodes)
    lo, hi = z[:-1], z[1:]
    sub = np.ceil((hi - lo) / (0.25 * beta * np.maximum(lo, w / 2000.0))).astype(int)
    sub = np.clip(sub, 1, 400)
    idx = np.repeat(np.arange(lo.size), sub)
    frac = np.concatenate([np.arange(m) / m for m in sub])
    width = (hi - lo)[idx] / sub[idx]
    a = lo[idx] + frac * (hi - lo)[idx]
    kk = (a[:, None] + 0.5 * width[:, None] * (x[None, :] + 1)).ravel()
    ww = (0.5 * width[:, None] * wt[None, :]).ravel()
    g = (surface_flexibility(soil, kk, w) - c0 / kk) * kk * j0(kk * r) * ww / (2 * np.pi)
    ii = np.repeat(idx, nodes)
    per = np.bincount(ii, g.real, lo.size) + 1j * np.bincount(ii, g.imag, lo.size)
    return c0 / (2 * np.pi * r) + wynn(np.cumsum(per)[-n_tail:])


# --- tests -----------------------------------------------------------------------------------


def test_boussinesq_static_limit():
    r = np.array([0.5, 1.0, 7.0, 50.0, 200.0])
    mu = 1900 * 250.0**2
    h = surface_green(HS, r, [0.0])[:, 0]
    np.testing.assert_allclose(h, (1 - 1 / 3) / (2 * np.pi * mu * r), rtol=1e-14)
    # the same half-space split into layers goes through the numerical quadrature
    split = [dict(HS[0], thickness=1.0), dict(HS[0], thickness=4.0), HS[0]]
    hs = surface_green(split, r, [0.0])[:, 0]
    np.testing.assert_allclose(hs, (1 - 1 / 3) / (2 * np.pi * mu * r), rtol=1e-6)
    # a very low frequency: Boussinesq with the complex modulus mu (1 + 2 i beta); the first
    # dynamic correction is O(k_s r) = 1.8e-4 at 7 m
    hl = surface_green(HS, r[:3], [0.001])[:, 0]
    np.testing.assert_allclose(hl, (1 - 1 / 3) / (2 * np.pi * mu * (1 + 0.06j) * r[:3]), rtol=5e-4)


def test_layered_static_limits():
    """Static layered soil: near the load the top layer, far from it the half-space."""
    soil = [layer(1.0, 100.0, 250.0, 1800.0, 0.01), layer(None, 400.0, 800.0, 2000.0, 0.02)]
    h = surface_green(soil, [0.01, 500.0], [0.0])[:, 0]
    top = static_scale([dict(soil[0], thickness=None)], np.array([0.01]))
    bottom = static_scale([soil[1]], np.array([500.0]))
    assert abs(h[0] / top[0] - 1) < 0.02  # r = h/100
    assert abs(h[1] / bottom[0] - 1) < 0.01  # r = 500 h


def test_lamb_rayleigh_far_field():
    cs, cp, rho, beta = 250.0, 500.0, 1900.0, 0.01
    f = 50.0
    w = 2 * np.pi * f
    fac = 1 + 2j * beta
    mu = rho * cs**2 * fac
    ks2 = rho * w**2 / mu
    kp2 = rho * w**2 / (rho * cp**2 * fac)
    c_r = rayleigh_wave_speed(cs, cp)
    k_r = w / (c_r * np.sqrt(fac))  # all speeds scale by sqrt(1 + 2 i beta)
    nup = np.sqrt(k_r**2 - kp2)
    nus = np.sqrt(k_r**2 - ks2)
    # R(k) = (2k^2 - k_s^2)^2 - 4 k^2 nu_p nu_s and its derivative at the Rayleigh pole
    d_r = (
        8 * k_r * (2 * k_r**2 - ks2)
        - 8 * k_r * nup * nus
        - 4 * k_r**2 * (k_r / nup * nus + nup * k_r / nus)
    )
    r = np.arange(100.0, 140.01, 0.25)
    # residue of (1/4pi) int Hhat H0^(2)(kr) k dk, closed below: Hhat = -k_s^2 nu_p / (mu R)
    h_r = 0.5j * k_r * ks2 * nup / (mu * d_r) * hankel2(0, k_r * r)
    h = surface_green([layer(None, cs, cp, rho, beta)], r, [f])[:, 0]
    assert np.max(np.abs(h / h_r - 1)) < 0.02
    slope = np.polyfit(r, np.unwrap(np.angle(h)), 1)[0]
    assert abs(-w / slope / c_r - 1) < 1e-3
    decay = np.polyfit(r, np.log(np.abs(h) * np.sqrt(r)), 1)[0]
    assert abs(decay / k_r.imag - 1) < 0.03


@pytest.mark.parametrize(
    ("r", "f", "tol"),
    [
        (1.0, 10.0, 1e-9),
        (5.0, 50.0, 1e-9),
        (20.0, 250.0, 1e-9),
        (50.0, 100.0, 1e-9),
        (100.0, 30.0, 1e-9),
        (200.0, 10.0, 1e-9),
        (200.0, 50.0, 1e-9),
        (200.0, 250.0, 1e-5),  # |H| = 4.8e-6 of the static term
    ],
)
def test_independent_quadrature_thin_soft_layer(r, f, tol):
    ref = reference_green(SOFT, r, f)
    h = surface_green(SOFT, [r], [f])[0, 0]
    assert abs(h - ref) / abs(ref) < tol


@pytest.mark.parametrize("soil", [HS, THREE, STIFF], ids=["homogeneous", "three", "stiff"])
def test_refinement(soil):
    r = np.array([1.0, 8.0, 32.0, 64.0, 128.0, 200.0])
    f = np.array([0.0, 1.0, 4.0, 16.0, 63.0, 125.0, 250.0])
    h = surface_green(soil, r, f)
    fine = GreenOptions(
        nodes=16,
        j0_panel=0.5,
        pole_panel=0.5,
        interp_panel=0.5,
        interp_nodes=24,
        kmax_shear=12.0,
        kmax_layer=40.0,
    )
    h2 = surface_green(soil, r, f, options=fine)
    err = np.abs(h - h2) / np.abs(h2)
    resolved = np.abs(h2) >= 1e-7 * static_scale(soil, r)[:, None]
    assert resolved.sum() >= 30
    assert err[resolved].max() < 1e-4


def pole_speed(layers, f, beta=5e-4):
    """omega / k of the largest-k peak of |Hhat(k, omega)| along real k (small damping)."""
    soil = Soil.from_config([dict(x, damping_ratio=beta) for x in layers])
    w = 2 * np.pi * f
    cs = [x.shear_wave_speed for x in soil.layers]
    k = np.geomspace(w / max(cs), w / (0.8 * min(cs)), 40_000)
    a = np.abs(surface_flexibility(soil, k, w))
    peaks = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] > a[2:])) + 1
    i = peaks[-1]
    res = minimize_scalar(
        lambda x: -abs(surface_flexibility(soil, x, w)),
        bounds=(k[i - 1], k[i + 1]),
        method="bounded",
        options={"xatol": 1e-12 * k[i]},
    )
    return w / res.x


@pytest.mark.parametrize("soil", [THREE, SOFT, STIFF], ids=["three", "soft", "stiff"])
def test_poles_against_disba_fundamental_mode(soil):
    f = np.array([5.0, 20.0, 60.0, 100.0])
    c_disba = fundamental_phase_velocity(soil, f)
    c_pole = np.array([pole_speed(soil, x) for x in f])
    np.testing.assert_allclose(c_pole, c_disba, rtol=2e-4)


def test_negative_frequency_and_shape():
    h = surface_green(THREE, [3.0, 30.0], [-20.0, 20.0, 0.0])
    assert h.shape == (2, 3)
    np.testing.assert_allclose(h[:, 0], np.conj(h[:, 1]), rtol=1e-14)
    assert np.isfinite(h).all()
    assert surface_green(HS, [], [1.0]).shape == (0, 1)


@pytest.mark.parametrize(
    ("r", "f", "soil", "words"),
    [
        ([0.0, 1.0], [1.0], HS, "distance_m = 0.0"),
        ([-2.0], [1.0], HS, "distance_m = -2.0"),
        ([np.nan], [1.0], HS, "distance_m"),
        ([1.0], [np.inf], HS, "frequency_hz"),
        ([1.0], [1.0], [dict(HS[0], damping_ratio=0.0)], "soil.layers[0].damping_ratio"),
    ],
)
def test_bad_input(r, f, soil, words):
    with pytest.raises(ValueError) as err:
        surface_green(soil, r, f)
    assert words in str(err.value)


@pytest.mark.parametrize(
    ("cs", "cp", "beta"),
    [(250.0, 500.0, 0.03), (150.0, 260.0, 0.01), (400.0, 1200.0, 0.05), (80.0, 140.0, 0.02)],
)
def test_homogeneous_far_field_contour_form(cs, cp, beta):
    """The contour-deformation form (Rayleigh residue + the two branch-cut integrals) against
    the real-axis quadrature where the latter is resolved (|H| >= 1e-5 static, r >= 20 m):
    measured <= 1.7e-6; its own convergence (400 -> 2000 panels) <= 4e-10."""
    from hsrdyna.soil.green import _lamb_far_field

    soil = [layer(None, cs, cp, 1900.0, beta)]
    top = Soil.from_config(soil).layers[0]
    r = np.array([20.0, 50.0, 100.0, 200.0])
    f = np.array([10.0, 40.0, 100.0, 250.0])
    real_axis = surface_green(soil, r, f, options=GreenOptions(far_field_switch=0.0))
    contour = np.array([_lamb_far_field(top, r, 2 * np.pi * x) for x in f]).T
    finer = np.array([_lamb_far_field(top, r, 2 * np.pi * x, panels=2000) for x in f]).T
    resolved = np.abs(real_axis) >= 1e-5 * static_scale(soil, r)[:, None]
    assert np.max(np.abs(contour - real_axis)[resolved] / np.abs(contour[resolved])) < 1e-5
    assert np.max(np.abs(contour - finer) / np.abs(finer)) < 1e-8
    # surface_green switches to it below far_field_switch (here 1e-5) of the static term
    switched = surface_green(soil, r, f, options=GreenOptions(far_field_switch=1e-5))
    np.testing.assert_allclose(switched[~resolved], contour[~resolved], rtol=1e-12)
    np.testing.assert_allclose(switched[resolved], real_axis[resolved], rtol=1e-12)


def test_default_soil_far_corner():
    """200 m, 250 Hz on the default soil (|H| = 1.6e-11 of the static term): the real-axis
    result is off by 3.9 %, the default call uses the contour form (converged to 1e-13)."""
    from hsrdyna.soil.green import _lamb_far_field

    top = Soil.from_config(HS).layers[0]
    h = surface_green(HS, [200.0], [250.0])[0, 0]
    ref = _lamb_far_field(top, np.array([200.0]), 2 * np.pi * 250.0, panels=2000)[0]
    assert abs(h / ref - 1) < 1e-10
    real_axis = surface_green(HS, [200.0], [250.0], options=GreenOptions(far_field_switch=0.0))
    assert 0.01 < abs(real_axis[0, 0] / ref - 1) < 0.1  # the cancellation the switch avoids
