"""soil.flexibility: the direct stiffness method against Lamb's closed form and layer splitting.

Measured (see docs/soil.md): Lamb's closed form agreed to 2e-14 (relative) and a half-space
split into layers to 3e-10 (dynamic, k from 1e-6 to 1e3 rad/m) and 1.2e-8 (static, where the
``STATIC_OFFSET = 1e-7`` floor of omega^2 sets the error: 8e-8 against Boussinesq).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hsrdyna.soil import Soil, surface_flexibility
from hsrdyna.soil.flexibility import STATIC_OFFSET

HS = {
    "thickness": None,
    "shear_wave_speed": 250.0,
    "compression_wave_speed": 500.0,
    "density": 1900.0,
    "damping_ratio": 0.03,
}
LAYERED = [
    {
        "thickness": 1.0,
        "shear_wave_speed": 100.0,
        "compression_wave_speed": 250.0,
        "density": 1800.0,
        "damping_ratio": 0.01,
    },
    {
        "thickness": 4.0,
        "shear_wave_speed": 200.0,
        "compression_wave_speed": 420.0,
        "density": 1900.0,
        "damping_ratio": 0.02,
    },
    {
        "thickness": None,
        "shear_wave_speed": 400.0,
        "compression_wave_speed": 800.0,
        "density": 2000.0,
        "damping_ratio": 0.02,
    },
]


def lamb_flexibility(k, w, cs, cp, rho, beta):
    """Homogeneous half-space, written independently from the plane-strain P-SV potentials.

    Surface pressure p exp(-ikx) (down); phi = A exp(-nu_p z), psi = B exp(-nu_s z),
    sigma_xz(0) = 0, sigma_zz(0) = -p give u_z(0) = -k_s^2 nu_p p / (mu R) with
    R = (2k^2 - k_s^2)^2 - 4 k^2 nu_p nu_s (Rayleigh's function).
    """
    s = np.sign(w)
    mu = rho * cs**2 * (1 + 2j * beta * s)
    m = rho * cp**2 * (1 + 2j * beta * s)
    ks2 = rho * w**2 / mu
    kp2 = rho * w**2 / m
    nup = np.sqrt(k**2 - kp2 + 0j)
    nus = np.sqrt(k**2 - ks2 + 0j)
    rr = (2 * k**2 - ks2) ** 2 - 4 * k**2 * nup * nus
    return -ks2 * nup / (mu * rr)


def split(layer, thicknesses):
    return [dict(layer, thickness=h) for h in thicknesses] + [dict(layer)]


@pytest.mark.parametrize("f", [0.5, 10.0, 63.0, 250.0])
def test_lamb_closed_form(f):
    w = 2 * np.pi * f
    ks = w / 250.0
    # below k_p, between k_p and k_s, around the Rayleigh pole, far beyond
    k = np.concatenate([[0.0], np.linspace(1e-3, 3 * ks, 400), [10 * ks, 100 * ks]])
    got = surface_flexibility([HS], k, w)
    ref = lamb_flexibility(k, w, 250.0, 500.0, 1900.0, 0.03)
    np.testing.assert_allclose(got, ref, rtol=1e-10)


def test_boussinesq_static_wavenumber_domain():
    k = np.logspace(-4, 3, 30)
    mu = 1900 * 250.0**2
    nu = 1.0 / 3.0
    got = surface_flexibility([HS], k, 0.0)
    assert np.all(got.imag == 0.0)  # real moduli at omega = 0
    np.testing.assert_allclose(got.real, (1 - nu) / (mu * k), rtol=10 * STATIC_OFFSET)
    # a tiny frequency: Boussinesq with the complex modulus (hysteretic damping at omega -> 0+)
    near = surface_flexibility([HS], k, 1e-6)
    np.testing.assert_allclose(near, (1 - nu) / (mu * (1 + 0.06j) * k), rtol=10 * STATIC_OFFSET)


@pytest.mark.parametrize("w", [0.0, 1e-3, 2 * np.pi * 5, 2 * np.pi * 80, 2 * np.pi * 250])
def test_half_space_split_into_layers(w):
    k = np.concatenate([[0.0] if w else [], np.logspace(-6, 3, 60)])
    one = surface_flexibility([HS], k, w)
    for parts in ([1.0], [0.3, 7.0], [1.0, 1.0, 30.0]):
        many = surface_flexibility(split(HS, parts), k, w)
        np.testing.assert_allclose(many, one, rtol=1e-7 if w < 1 else 1e-8)


def test_thick_layer_high_wavenumber_no_overflow():
    layers = [dict(LAYERED[0], thickness=5000.0), LAYERED[-1]]
    k = np.array([1e-3, 1.0, 1e2, 1e4])
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        h = surface_flexibility(layers, k, 2 * np.pi * 100.0)
    top = Soil.from_config([dict(LAYERED[0], thickness=None)])
    np.testing.assert_allclose(h[1:], surface_flexibility(top, k[1:], 2 * np.pi * 100.0), rtol=1e-9)


def test_layered_limits():
    """Static: k -> inf sees the top layer only, k -> 0 the half-space only."""
    top = dict(LAYERED[0], thickness=None)
    bottom = LAYERED[-1]
    k_hi = np.array([200.0, 500.0])
    k_lo = np.array([1e-5, 1e-6])
    np.testing.assert_allclose(
        surface_flexibility(LAYERED, k_hi, 0.0), surface_flexibility([top], k_hi, 0.0), rtol=1e-8
    )
    np.testing.assert_allclose(
        surface_flexibility(LAYERED, k_lo, 0.0), surface_flexibility([bottom], k_lo, 0.0), rtol=1e-4
    )


def test_conjugate_symmetry_and_broadcasting():
    k = np.linspace(0.0, 5.0, 7)[:, None]
    w = 2 * np.pi * np.array([-40.0, -1.0, 1.0, 40.0])[None, :]
    h = surface_flexibility(LAYERED, k, w)
    assert h.shape == (7, 4)
    np.testing.assert_allclose(h[:, 0], np.conj(h[:, 3]), rtol=1e-14)
    np.testing.assert_allclose(h[:, 1], np.conj(h[:, 2]), rtol=1e-14)
    assert np.isfinite(h).all()
    assert surface_flexibility(LAYERED, 1.0, 3.0).shape == ()


def test_k_zero_limits():
    w = 2 * np.pi * 20.0
    h0 = surface_flexibility(LAYERED, 0.0, w)
    h1 = surface_flexibility(LAYERED, 1e-7, w)
    assert np.isfinite(h0) and abs(h0 / h1 - 1) < 1e-9
    assert surface_flexibility(LAYERED, 0.0, 0.0) == np.inf  # static 1/k: infinite, not NaN


def test_dissipation_sign():
    """Im H(k, omega) < 0 for omega > 0 at every k: a downward harmonic load does positive work
    (power -omega Im(u) |p|^2 / 2 > 0 with exp(+i omega t)) for each wavenumber."""
    k = np.linspace(0.0, 10.0, 501)
    for f in (2.0, 30.0, 120.0):
        h = surface_flexibility(LAYERED, k, 2 * np.pi * f)
        assert np.all(h.imag < 0.0)


@pytest.mark.parametrize(
    ("k", "w", "name"),
    [(-1.0, 1.0, "wavenumber"), (np.nan, 1.0, "wavenumber"), (1.0, np.inf, "angular_frequency")],
)
def test_bad_arguments(k, w, name):
    with pytest.raises(ValueError, match=name):
        surface_flexibility([HS], k, w)


def test_numba_and_numpy_backends_agree():
    """The compiled kernel solves the same equations point by point: agreement to round-off
    amplified by the static conditioning (measured 4e-8 over random (k, omega) and limits)."""
    rng = np.random.default_rng(7)
    k = np.concatenate([rng.random(3000) * 50.0, np.logspace(-6, 4, 200), [0.0, 0.0]])
    w = np.concatenate([rng.random(3000) * 1500.0, np.full(200, 0.05), [5.0, 0.0]])
    w[::7] *= -1.0
    a = surface_flexibility(LAYERED, k, w, backend="numpy")
    b = surface_flexibility(LAYERED, k, w, backend="numba")
    assert np.isinf(a[-1]) and np.isinf(b[-1])
    np.testing.assert_allclose(b[:-1], a[:-1], rtol=1e-6)
    with pytest.raises(ValueError, match="backend"):
        surface_flexibility(LAYERED, k, w, backend="fortran")


def ode_flexibility(layers, k, w):
    """Hhat by a different method: the P-SV equations as a first-order ODE in z for
    [Ux, Uz, s_xz, s_zz] (exp(-ikx)), integrated numerically (DOP853, rtol 1e-12) through the
    layers from the half-space's two decaying solutions up to the surface, where the
    combination with s_xz = 0, s_zz = -1 (unit downward load) gives Uz(0)."""
    soil = Soil.from_config(layers)
    s = 1.0 if w > 0 else 0.0

    def moduli(x):
        f = 1 + 2j * x.damping_ratio * s
        mu = x.density * x.shear_wave_speed**2 * f
        m = x.density * x.compression_wave_speed**2 * f
        return mu, m, m - 2 * mu, x.density

    mu, m, lam, rho = moduli(soil.layers[-1])
    nup = np.sqrt(k * k - rho * w * w / m + 0j)
    nus = np.sqrt(k * k - rho * w * w / mu + 0j)
    ik = 1j * k
    y = np.array(
        [
            [ux, uz, mu * (d * ux - ik * uz), -ik * lam * ux + m * d * uz]
            for ux, uz, d in ((-ik, -nup, -nup), (nus, -ik, -nus))
        ]
    ).T
    for x in reversed(soil.layers[:-1]):
        mu, m, lam, rho = moduli(x)

        def rhs(z, v, mu=mu, m=m, lam=lam, rho=rho):
            ux, uz, sxz, szz = v.reshape(4, 2)
            duz = (szz + ik * lam * ux) / m
            sxx = -ik * m * ux + lam * duz
            return np.array(
                [sxz / mu + ik * uz, duz, ik * sxx - rho * w * w * ux, ik * sxz - rho * w * w * uz]
            ).ravel()

        sol = solve_ivp(
            rhs, (x.thickness, 0.0), y.ravel(), method="DOP853", rtol=1e-12, atol=1e-300
        )
        y = sol.y[:, -1].reshape(4, 2)
        y = y / np.abs(y).max(axis=0)
    a = np.linalg.solve(y[2:4, :], np.array([0.0, -1.0]))
    return y[1] @ a


LVL = [
    dict(LAYERED[0], thickness=2.6, shear_wave_speed=500.0, compression_wave_speed=1000.0),
    dict(LAYERED[0], thickness=4.9, shear_wave_speed=91.0, compression_wave_speed=250.0),
    dict(LAYERED[2], shear_wave_speed=656.0, compression_wave_speed=1300.0),
]


@pytest.mark.parametrize("soil", [LAYERED, LVL], ids=["stiffening", "low-velocity-layer"])
def test_layered_flexibility_against_ode_integration(soil):
    """Measured: <= 2.2e-9 on four soils (0.5-120 Hz, k = 1e-3..3 rad/m)."""
    for f in (0.5, 30.0, 120.0):
        w = 2 * np.pi * f
        for k in (1e-3, 0.5, 1.3, 3.0):
            ref = ode_flexibility(soil, k, w)
            assert abs(surface_flexibility(soil, k, w) / ref - 1) < 1e-7
