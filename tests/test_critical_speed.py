"""The track on the soil: strip stiffness, moving-load solution and critical speed.

Independent references used here:

* Lamb's problem: the closed-form wavenumber-domain surface flexibility of a homogeneous
  damped half-space, written below from the textbook P-SV solution (not the package's code);
* the static strip: the centreline displacement of a uniformly loaded strip on a Boussinesq
  half-space with a ``cos(k x)`` load, in closed form (``int_0^x K0``, scipy ``iti0k0``);
* an adaptive quadrature (scipy ``quad``) of the strip integral;
* the Kelvin-only moving-load solution of ``hsrdyna.steady`` (residues);
* Dieterman & Metrikine (1996): the critical velocity of a beam on a half-space lies slightly
  below the Rayleigh wave speed and tends to it for a light beam.

Tolerances come from the convergence study in ``docs/critical_speed.md`` (measured values in
each test's docstring).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq
from scipy.special import iti0k0, sici

from hsrdyna.config import load_config
from hsrdyna.soil import moving_load as ml
from hsrdyna.soil.strip import strip_stiffness
from hsrdyna.steady import moving_load_deflection


# --------------------------------------------------------------------------------------------
# independent reference: Lamb's problem in the wavenumber domain
@dataclass(frozen=True)
class HalfSpace:
    """A homogeneous half-space (the reference's own parameters, not the package's Soil)."""

    cs: float = 250.0
    cp: float = 500.0
    rho: float = 1900.0
    beta: float = 0.03

    #: the moving-load solver uses its homogeneous wavenumber grid for this soil
    is_homogeneous = True

    @property
    def nu(self) -> float:
        return (self.cp**2 - 2 * self.cs**2) / (2 * (self.cp**2 - self.cs**2))

    @property
    def c_rayleigh(self) -> float:
        """Root of the Rayleigh equation (2 - x^2)^2 = 4 sqrt(1 - x^2 cs^2/cp^2) sqrt(1 - x^2)."""
        r = self.cs / self.cp

        def f(x: float) -> float:
            return (2 - x**2) ** 2 - 4 * math.sqrt(1 - (x * r) ** 2) * math.sqrt(1 - x**2)

        return self.cs * brentq(f, 0.5, 0.9999, xtol=1e-14)

    def layers(self) -> list[dict[str, float | None]]:
        return [
            {
                "thickness": None,
                "shear_wave_speed": self.cs,
                "compression_wave_speed": self.cp,
                "density": self.rho,
                "damping_ratio": self.beta,
            }
        ]


def lamb_flexibility(soil: HalfSpace, kr: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """``H(k, omega) = k_s^2 alpha / (mu (4 k^2 alpha beta - (2 k^2 - k_s^2)^2))`` [m^3/N].

    Vertical surface displacement (down) per unit vertical point load (down), 2-D wavenumber
    domain, ``exp(+i omega t)``, ``alpha = sqrt(k^2 - k_p^2)``, ``beta = sqrt(k^2 - k_s^2)``
    with ``Re >= 0``; complex moduli ``mu (1 + 2 i beta sgn omega)``. Static limit
    ``(1 - nu) / (mu k)`` (used where ``|k_s|^2 < 1e-6 k^2``, where the dynamic form loses
    digits).
    """
    kr, omega = np.broadcast_arrays(np.asarray(kr, float), np.asarray(omega, float))
    damp = 1 + 2j * soil.beta * np.sign(omega)
    mu = soil.rho * soil.cs**2 * damp
    m = soil.rho * soil.cp**2 * damp
    ks2 = soil.rho * omega**2 / mu
    kp2 = soil.rho * omega**2 / m
    k2 = kr**2
    a = np.sqrt(k2 - kp2 + 0j)
    b = np.sqrt(k2 - ks2 + 0j)
    with np.errstate(invalid="ignore", divide="ignore"):
        dyn = ks2 * a / (mu * (4 * k2 * a * b - (2 * k2 - ks2) ** 2))
    static = (1 - soil.nu) / (mu * kr)
    return np.where(np.abs(ks2) < 1e-6 * k2, static, dyn)


def static_strip_stiffness(soil: HalfSpace, k: np.ndarray, b: float) -> np.ndarray:
    """Closed form of the static strip: ``u = 2 (1 - nu) / (pi mu b k) int_0^{k b/2} K0``.

    From the space domain: ``int exp(-i k x) / sqrt(x^2 + y^2) dx = 2 K0(|k y|)`` and the
    Boussinesq ``H = (1 - nu) / (2 pi mu r)`` averaged over the strip's width.
    """
    mu = soil.rho * soil.cs**2
    u = 2 * (1 - soil.nu) / (math.pi * mu * b * k) * iti0k0(k * b / 2)[1]
    return 1.0 / u


def quad_strip_stiffness(soil: HalfSpace, k: float, omega: float, b: float) -> complex:
    """The strip integral by adaptive quadrature up to ``u = k_y b / 2 = 200 pi``, panels split
    at the wave numbers of the P, S and Rayleigh waves and every 1 1/m, plus the ``A / k_y``
    tail."""
    u_end = 200 * math.pi
    y_end = 2 * u_end / b

    def g(ky: float) -> complex:
        return complex(
            lamb_flexibility(soil, math.hypot(k, ky), omega) * np.sinc(ky * b / 2 / np.pi)
        )

    pts = {abs(omega) / soil.cp, abs(omega) / soil.cs}
    for c in (soil.c_rayleigh, soil.cs, soil.cp):
        if abs(omega) / c > k:
            pts.add(math.sqrt((omega / c) ** 2 - k**2))
    edges = sorted({0.0, y_end, *(p for p in pts if 0 < p < y_end), *np.arange(1.0, y_end, 1.0)})
    total = 0j
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        re = quad(lambda y: g(y).real, lo, hi, limit=200, epsabs=0, epsrel=1e-11)[0]
        im = quad(lambda y: g(y).imag, lo, hi, limit=200, epsabs=0, epsrel=1e-11)[0]
        total += re + 1j * im
    kr_end = math.hypot(k, y_end)
    A = complex(lamb_flexibility(soil, kr_end, omega)) * kr_end
    tail = A * (math.sin(u_end) / u_end - sici(u_end)[1])
    return 2 * math.pi / (2 * total + 2 * tail)


DEFAULT = HalfSpace()
SOFT = HalfSpace(cs=80.0, cp=300.0, rho=1700.0, beta=0.04)


@pytest.fixture(scope="module")
def cfg():
    return load_config()


def track_on(cfg, soil: HalfSpace, **kw) -> ml.TrackOnSoil:
    return ml.TrackOnSoil.from_config(cfg, soil=soil, flexibility=lamb_flexibility, **kw)


# --------------------------------------------------------------------------------------------
# strip stiffness
def test_static_strip_matches_closed_form():
    """Static homogeneous strip against the closed form (measured: <= 9.1e-6 for
    1e-5 <= k <= 1 1/m, 1.6e-4 at k = 10 1/m, where the soil hardly matters to the rail)."""
    k = np.logspace(-5, 0, 11)
    K = strip_stiffness(DEFAULT, k, 0.0, 3.0, flexibility=lamb_flexibility)
    assert np.all(np.abs(K.imag) == 0)
    np.testing.assert_allclose(K.real, static_strip_stiffness(DEFAULT, k, 3.0), rtol=2e-5)
    K10 = strip_stiffness(DEFAULT, 10.0, 0.0, 3.0, flexibility=lamb_flexibility)
    assert abs(K10 / static_strip_stiffness(DEFAULT, np.array(10.0), 3.0) - 1) < 5e-4


@pytest.mark.parametrize(
    ("k", "speed"),
    [
        (0.03, 150.0),
        (1.0, 232.0),
        (1.0, 600.0),
        pytest.param(1.0, 150.0, marks=pytest.mark.slow),
        pytest.param(0.3, 300.0, marks=pytest.mark.slow),
        pytest.param(0.3, 450.0, marks=pytest.mark.slow),
    ],
)
@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
def test_dynamic_strip_matches_adaptive_quadrature(k, speed):
    """Dynamic strip (omega = -k V, sub- and supersonic) against an adaptive quadrature
    (measured: <= 2.2e-5 for these cases; <= 4e-4 over 0.003 <= k <= 3, V <= 3 c_R)."""
    w = -k * speed
    ref = quad_strip_stiffness(DEFAULT, k, w, 3.0)
    got = strip_stiffness(DEFAULT, k, w, 3.0, flexibility=lamb_flexibility)
    assert abs(got / ref - 1) < 1e-4


def test_strip_uses_the_package_soil_and_agrees_with_lamb():
    """The product path (package surface_flexibility) and the closed form agree
    (measured 1e-6: the package's flexibility matches Lamb's to 7e-7)."""
    from hsrdyna.soil.layers import Soil

    k = np.array([0.01, 0.1, 1.0, 3.0])
    for V in (0.0, 100.0, 240.0, 400.0):
        ours = strip_stiffness(Soil.from_config(DEFAULT.layers()), k, -k * V, 3.0)
        ref = strip_stiffness(DEFAULT, k, -k * V, 3.0, flexibility=lamb_flexibility)
        np.testing.assert_allclose(ours, ref, rtol=1e-5)


def test_strip_symmetry_and_bad_input():
    K = strip_stiffness(DEFAULT, 0.5, 80.0, 3.0, flexibility=lamb_flexibility)
    Km = strip_stiffness(DEFAULT, -0.5, -80.0, 3.0, flexibility=lamb_flexibility)
    assert Km == pytest.approx(np.conj(K), rel=1e-12)
    with pytest.raises(ValueError, match="wavenumber"):
        strip_stiffness(DEFAULT, 0.0, 1.0, 3.0, flexibility=lamb_flexibility)
    with pytest.raises(ValueError, match="angular_frequency"):
        strip_stiffness(DEFAULT, 1.0, np.nan, 3.0, flexibility=lamb_flexibility)
    with pytest.raises(ValueError, match="width"):
        strip_stiffness(DEFAULT, 1.0, 1.0, -3.0, flexibility=lamb_flexibility)


# --------------------------------------------------------------------------------------------
# (a) a very stiff soil gives the Kelvin-only solution
@pytest.mark.parametrize("speed", [0.0, 50.0, 150.0, 300.0])
def test_stiff_soil_gives_kelvin_only_solution(cfg, speed):
    """Cs = 2e5 m/s: the rail deflection equals hsrdyna.steady's residue solution of the rail
    on its Kelvin foundation (measured: 3.3e-7 .. 2.8e-6 of the peak over |xi| <= 6 m)."""
    stiff = HalfSpace(cs=2e5, cp=4e5)
    tr = track_on(cfg, stiff)
    xi = np.linspace(-6.0, 6.0, 25)
    w = ml.rail_deflection(tr, speed, xi)
    ref = moving_load_deflection(
        xi,
        1.0,
        speed,
        tr.bending_stiffness,
        tr.rail_mass_per_length,
        tr.foundation_stiffness,
        tr.foundation_damping,
    ).real
    assert np.abs(w - ref).max() < 1e-5 * np.abs(ref).max()
    assert np.abs(w - ref).max() < 1e-3 * np.abs(ref).max()  # the requirement (0.1 %)


# --------------------------------------------------------------------------------------------
# (b) homogeneous half-space: the critical speed against the literature
def _beam(soil: HalfSpace, EI: float = 6.4155e6, m: float = 60.34, M: float = 0.0, kf=1e12, cf=0.0):
    return ml.TrackOnSoil(EI, m, kf, cf, M, 3.0, soil, flexibility=lamb_flexibility)


def test_light_beam_critical_speed_just_below_rayleigh():
    """A rail lying on the half-space (stiff Kelvin layer, no track mass): the critical speed is
    slightly below c_R (Dieterman & Metrikine 1996); measured 0.9905 c_R (beta = 0.03)."""
    cR = DEFAULT.c_rayleigh
    v = ml.critical_speed(_beam(DEFAULT), speed_range_m_s=(0.3 * cR, 1.5 * cR))
    assert 0.98 * cR < v < cR


def test_critical_speed_falls_with_mass_and_rises_with_bending_stiffness():
    """Heavier beam -> lower critical speed; stiffer beam (heavy track) -> closer to c_R.

    Follows from the beam's dispersion relation with the half-space's equivalent stiffness
    ``chi(k, V)`` (Dieterman & Metrikine 1996), which falls to 0 as ``V -> c_R``:
    ``m V^2 k^2 - EI k^4 = chi`` has a real root once ``chi`` is below ``max_k`` of the left
    side ``= (m V^2)^2 / (4 EI)``: larger ``m`` reaches it at a lower ``V``, larger ``EI``
    only closer to ``c_R``. Measured (beta = 0.03): m = 60, 600, 1200 kg/m -> 0.9905, 0.9858,
    0.9558 c_R; EI x 1, 4, 16 under 2400 kg/m -> 0.9506, 0.9844, 0.9886 c_R."""
    cR = DEFAULT.c_rayleigh
    rng = (0.85 * cR, 1.1 * cR)

    def vcr(track):
        return ml.critical_speed(track, speed_range_m_s=rng, n_scan=8)

    by_mass = [vcr(_beam(DEFAULT, m=m)) for m in (60, 600, 1200)]
    assert by_mass[0] > by_mass[1] > by_mass[2]
    assert by_mass[2] < 0.97 * cR
    by_ei = [vcr(_beam(DEFAULT, EI=6.4155e6 * f, M=2400.0)) for f in (1, 4, 16)]
    assert by_ei[0] < by_ei[1] < by_ei[2] < cR


# --------------------------------------------------------------------------------------------
# (c) convergence in wavenumber range and resolution
@pytest.mark.parametrize("soil", [DEFAULT, SOFT], ids=["default", "soft"])
def test_convergence_in_wavenumber_grid(cfg, soil):
    """Peak displacement of a unit load at 0.6, 1.0 and 1.5 c_R: resolution x2 (every panel
    and node density), k_max 12 -> 24 (with 0.1 panels above k_fine), k_min 1e-6 -> 1e-7
    change it by at most (measured over 0.3..1.2 V_cr) 8.9e-6, 2.3e-6 and 5.2e-6."""
    tr = track_on(cfg, soil)
    g = tr.grid
    V = soil.c_rayleigh * np.array([0.6, 1.0, 1.5])
    base = np.array([ml.unit_load_peak(tr, v) for v in V])
    for grid, tol in (
        (g.refined(2.0), 3e-5),
        (dataclasses.replace(g, k_max=24.0, coarse_panel=0.1), 1e-5),
        (dataclasses.replace(g, k_min=1e-7), 2e-5),
    ):
        tr2 = dataclasses.replace(tr, grid=grid)
        p = np.array([ml.unit_load_peak(tr2, v) for v in V])
        assert np.abs(p / base - 1).max() < tol, grid


SOFT_LAYERED = [
    {
        "thickness": 5.0,
        "shear_wave_speed": 80.0,
        "compression_wave_speed": 400.0,
        "density": 1600.0,
        "damping_ratio": 0.04,
    },
    DEFAULT.layers()[0],
]


@pytest.mark.slow
def test_convergence_layered_soil(cfg):
    """A soft layer over the half-space (c_min = 76.2 m/s), the package's soil: unit-load peak
    at 0.6, 1.0, 1.3 and 1.6 c_min (supersonic for the top layer, where K(k, -kV) has sharp
    modal features) with 96 instead of 48 soil nodes per decade (measured: <= 3.0e-4 over
    0.6..2.0 c_min; 24 per decade was off by 6.8e-3, hence the default of 48)."""
    from hsrdyna.soil.layers import Soil

    tr = ml.TrackOnSoil.from_config(cfg, soil=Soil.from_config(SOFT_LAYERED))
    fine = dataclasses.replace(tr, grid=dataclasses.replace(tr.grid, soil_per_decade_layered=96))
    for v in 76.2 * np.array([0.6, 1.0, 1.3, 1.6]):
        assert ml.unit_load_peak(tr, v) == pytest.approx(ml.unit_load_peak(fine, v), rel=1e-3)


STIFF_CRUST = [
    {
        "thickness": 2.0,
        "shear_wave_speed": 250.0,
        "compression_wave_speed": 500.0,
        "density": 1900.0,
        "damping_ratio": 0.03,
    },
    {
        "thickness": None,
        "shear_wave_speed": 100.0,
        "compression_wave_speed": 300.0,
        "density": 1700.0,
        "damping_ratio": 0.04,
    },
]


@pytest.mark.slow
def test_convergence_stiff_crust(cfg):
    """A stiff crust over a softer half-space (c_min 95.8 m/s): the critical speed and the
    unit-load peak at 0.6 of it with every resolution twice as fine and a finer search
    (measured: 2.9e-4 and 3.2e-6; docs/critical_speed.md, six layered soils)."""
    from hsrdyna.soil.layers import Soil

    tr = ml.TrackOnSoil.from_config(cfg, soil=Soil.from_config(STIFF_CRUST))
    fine = dataclasses.replace(tr, grid=tr.grid.refined(2.0))
    c = ml.lowest_wave_speed_of(tr.soil)
    assert c == pytest.approx(95.76, rel=1e-3)
    v = ml.critical_speed(tr)
    v_fine = ml.critical_speed(fine, n_scan=32, rtol=1e-4)
    assert v == pytest.approx(v_fine, rel=1e-3)
    assert ml.unit_load_peak(tr, 0.6 * v_fine) == pytest.approx(
        ml.unit_load_peak(fine, 0.6 * v_fine), rel=1e-4
    )


def quad_rail_displacement(track: ml.TrackOnSoil, speed: float, xi: float) -> float:
    """A second method for the whole chain: ``(1/pi) Re int_0^inf exp(i k xi) / D(k) dk`` by
    adaptive quadrature (scipy ``quad``) with the strip stiffness computed at every
    wavenumber the quadrature asks for (no interpolation, no Winkler subtraction), up to
    ``k = 160 1/m`` (the dropped tail is below 1e-6 of the result)."""

    def f(k: float) -> float:
        K = strip_stiffness(
            track.soil, k, -k * speed, track.track_width, flexibility=lamb_flexibility
        )
        D = ml.track_dynamic_stiffness(track, np.array(k), np.array(-k * speed), K)
        return float((np.exp(1j * k * xi) / D).real)

    edges = [0.0, 1e-4, 1e-2, 0.1, 0.3, 0.6, 1, 1.5, 2, 3, 4, 6, 9, 13, 20, 40, 80, 160]
    total = sum(
        quad(f, a, b, limit=400, epsabs=0, epsrel=1e-9)[0]
        for a, b in zip(edges[:-1], edges[1:], strict=True)
    )
    return total / math.pi


@pytest.mark.parametrize("soil", [DEFAULT, SOFT], ids=["default", "soft"])
@pytest.mark.parametrize("ratio", [0.6, pytest.param(0.95, marks=pytest.mark.slow)])
@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
def test_chain_against_direct_quadrature(cfg, soil, ratio):
    """Rail displacement under the load and 1.5 m behind it against the direct quadrature
    (measured: <= 1.8e-5 on the four cases)."""
    tr = track_on(cfg, soil)
    V = ratio * soil.c_rayleigh
    for xi in (0.0, -1.5):
        got = -ml.rail_deflection(tr, V, np.array([xi]))[0]
        assert got == pytest.approx(quad_rail_displacement(tr, V, xi), rel=5e-5)


# --------------------------------------------------------------------------------------------
# (d) the chain with the package's soil against the independent closed form
def test_chain_package_soil_against_lamb(cfg):
    """Critical speed and peak displacement at 0.6 V_cr with the package's soil code versus
    the closed-form flexibility (measured: 5e-13 and 5e-11)."""
    from hsrdyna.soil.layers import Soil

    ours = ml.TrackOnSoil.from_config(cfg, soil=Soil.from_config(DEFAULT.layers()))
    ref = track_on(cfg, DEFAULT)
    cR = DEFAULT.c_rayleigh
    v_ours = ml.critical_speed(ours)  # default range from the package's c_min
    v_ref = ml.critical_speed(ref, speed_range_m_s=(0.3 * cR, 2 * cR))
    assert v_ours == pytest.approx(v_ref, rel=1e-4)
    assert ml.unit_load_peak(ours, 0.6 * v_ref) == pytest.approx(
        ml.unit_load_peak(ref, 0.6 * v_ref), rel=1e-5
    )


def test_critical_speed_is_the_maximum_to_half_a_percent(cfg):
    """The displacement at V_cr (1 +- 0.5 %) is not larger than at V_cr."""
    tr = track_on(cfg, DEFAULT)
    cR = DEFAULT.c_rayleigh
    v = ml.critical_speed(tr, speed_range_m_s=(0.3 * cR, 2 * cR))
    f0 = ml.unit_load_peak(tr, v)
    for s in (0.995, 1.005):
        assert ml.unit_load_peak(tr, v * s) <= f0 * (1 + 1e-9)
    # the default track on the default soil: measured 0.9541 c_R
    assert 0.94 * cR < v < 0.97 * cR


# --------------------------------------------------------------------------------------------
# conventions, superposition, the rail hook, the report, bad input
def test_sign_symmetry_and_superposition(cfg):
    tr = track_on(cfg, DEFAULT)
    xi = np.linspace(-5, 5, 11)
    w0 = ml.rail_deflection(tr, 0.0, xi)
    assert w0[5] < 0  # positive up: a downward load pushes the rail down
    np.testing.assert_allclose(w0, w0[::-1], rtol=1e-9, atol=1e-15)
    d, P = np.array([1.5, -1.5]), np.array([2.0e4, 3.0e4])
    umax = ml.max_rail_displacement(tr, [60.0], d, P)[0]
    grid = np.linspace(-4.0, 4.0, 801)
    w = -(
        P[0] * ml.rail_deflection(tr, 60.0, grid - d[0])
        + P[1] * ml.rail_deflection(tr, 60.0, grid - d[1])
    )
    # the refined maximum is at least the sampled one, and close to it (0.01 m sampling)
    assert w.max() <= umax * (1 + 1e-9)
    assert umax == pytest.approx(w.max(), rel=5e-5)


def test_rail_model_hook(cfg):
    """A rail given as a callable of (k, omega) is used as given (here Euler-Bernoulli again,
    and a stiffer one that must lower the peak)."""
    tr = track_on(cfg, DEFAULT)
    eb = ml.EulerBernoulliRail(tr.bending_stiffness, tr.rail_mass_per_length)
    same = dataclasses.replace(tr, rail_stiffness=eb)
    assert ml.unit_load_peak(same, 150.0) == pytest.approx(ml.unit_load_peak(tr, 150.0), rel=1e-12)
    stiffer = dataclasses.replace(tr, rail_stiffness=lambda k, w: 2 * eb(k, w))
    assert ml.unit_load_peak(stiffer, 150.0) < ml.unit_load_peak(tr, 150.0)


def test_report_json(cfg):
    r = ml.critical_speed_report(cfg, [50.0, 200.0, 400.0])
    assert list(r) == ["speed_kmh", "rail_displacement_max_m", "critical_speed_kmh", "c_min_m_s"]
    assert r["speed_kmh"] == [50.0, 200.0, 400.0]
    u = np.array(r["rail_displacement_max_m"])
    assert np.all(u > 0) and np.all(np.diff(u) > 0)  # below V_cr it grows with speed
    assert r["c_min_m_s"] == pytest.approx(DEFAULT.c_rayleigh, rel=1e-9)
    assert r["critical_speed_kmh"] == pytest.approx(0.9541 * DEFAULT.c_rayleigh * 3.6, rel=2e-3)


@pytest.mark.slow
def test_report_speed_default_config(cfg):
    """The default configuration's report (46 speeds, c_min, critical speed) within 5 s of CPU
    time (measured 1.1 s on one core)."""
    import time

    from hsrdyna.soil.wavenumber import _NODE_CACHE

    _NODE_CACHE.clear()
    t0 = time.process_time()
    r = ml.critical_speed_report(cfg)
    assert time.process_time() - t0 < 5.0
    assert len(r["speed_kmh"]) == 46


@pytest.mark.parametrize(
    ("speeds", "match"),
    [([], "speeds_kmh"), ([100.0, -10.0], "speeds_kmh.*-10"), ([np.nan], "speeds_kmh.*nan")],
)
def test_report_bad_speeds(cfg, speeds, match):
    with pytest.raises(ValueError, match=match):
        ml.critical_speed_report(cfg, speeds)


def test_figures(cfg):
    from hsrdyna.soil.critical_speed_figure import amplification_figure, critical_speed_figure

    report = {
        "speed_kmh": [100.0, 200.0, 300.0],
        "rail_displacement_max_m": [6e-4, 7e-4, 9e-4],
        "critical_speed_kmh": 280.0,
        "c_min_m_s": 80.0,
    }
    fig = critical_speed_figure(report, title="t")
    assert len(fig.axes) == 1 and len(fig.axes[0].lines) == 3
    r = np.array([0.1, 0.5, 1.0])
    fig = amplification_figure(
        [{"label": "a", "speed_ratio": r, "coupled": 1 + r, "one_way": 1 + r / 10}],
        speed_ratio_marks=[(0.4, "limit")],
    )
    assert len(fig.axes) == 2


def test_bad_input(cfg):
    tr = track_on(cfg, DEFAULT)
    with pytest.raises(ValueError, match="speed_m_s"):
        ml.rail_deflection(tr, -1.0, 0.0)
    with pytest.raises(ValueError, match="speed_m_s"):
        ml.unit_load_peak(tr, float("nan"))
    with pytest.raises(ValueError, match="speeds_m_s"):
        ml.max_rail_displacement(tr, [], [0.0], [1.0])
    with pytest.raises(ValueError, match="wheel_loads"):
        ml.max_rail_displacement(tr, [10.0], [0.0, 1.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="track_width"):
        dataclasses.replace(tr, track_width=0.0)
    with pytest.raises(ValueError, match="speed_range_m_s"):
        ml.critical_speed(tr, speed_range_m_s=(100.0, 50.0))
    from hsrdyna.soil.layers import Soil

    undamped = [{**DEFAULT.layers()[0], "damping_ratio": 0.0}]
    with pytest.raises(ValueError, match=r"soil.layers\[0\].damping_ratio"):
        ml.TrackOnSoil.from_config(cfg, soil=Soil.from_config(undamped))
    with pytest.raises(ValueError, match="no critical speed"):
        ml.critical_speed(tr, speed_range_m_s=(20.0, 60.0))
