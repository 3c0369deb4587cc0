"""The Timoshenko rail in the solver against an independent time-domain solution of the same
problem (``hsrdyna.verification.timoshenko_reference``: linear Timoshenko elements with
one-point shear integration on a long fixed graded mesh, its own Newmark and Hertz contact,
none of the kernel's or the solver's code): the impact force of a wheel flat and the DAF of a
short wave (issue 22's "within 1.5 % in DAF"); and the reference's own rail against the
closed-form receptance of the Timoshenko beam (figures: docs/timoshenko.md)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse.linalg import spsolve

import hsrdyna
from hsrdyna.model.build import build_model
from hsrdyna.physics import timoshenko as T
from hsrdyna.physics.track import timoshenko_rail
from hsrdyna.solver.newmark import integrate
from hsrdyna.verification.timoshenko_reference import (
    linear_timoshenko_rail,
    timoshenko_reference_run,
)

K_F, C_F = 6e7, 6e4
BASE = {
    "track.rail.beam": "timoshenko",
    "track.mesh.fine_element_size": 0.1,
    "output.sample_interval": None,
}
FLAT = {
    "irregularity.kind": "none",
    "irregularity.wheel_flats": [{"wheel": 4, "length": 0.05, "first_contact": -9.0}],
    "solver.time_step": 2e-5,
}
WAVE = {
    "irregularity.rough_start": 13.0,
    "irregularity.rough_length": 2.0,
    "solver.time_step": 1e-5,
}


def _receptance(h: float, frequency: float, xi: float, shear_modulus: float = 8.1e10) -> complex:
    """Point receptance [m/N, down per down] of the reference's rail (40 m, h [m]) under a
    harmonic load at ``xi`` inside the element that starts at x = 0."""
    r = hsrdyna.load_config(overrides=BASE).track.rail
    ei = r.youngs_modulus * r.second_moment_of_area
    kga = r.shear_coefficient * shear_modulus * r.area
    rho_i = r.mass_per_length * r.second_moment_of_area / r.area
    nodes = np.arange(-20.0, 20.0 + h / 2, h)
    M, C, K = linear_timoshenko_rail(nodes, ei, kga, r.mass_per_length, rho_i, K_F, C_F)
    om = 2 * np.pi * frequency
    i0 = int(np.argmin(np.abs(nodes)))
    load = np.zeros(M.shape[0], dtype=complex)
    load[[2 * i0, 2 * i0 + 2]] = [-(1 - xi), -xi]
    u = spsolve((K - om**2 * M + 1j * om * C).tocsc(), load)
    return complex(-((1 - xi) * u[2 * i0] + xi * u[2 * i0 + 2]))


@pytest.mark.parametrize(
    ("frequency", "xi", "tol"), [(0, 0, 2e-5), (0, 0.5, 2e-3), (300, 0, 3e-5), (300, 0.5, 4e-3)]
)
def test_reference_rail_receptance_against_the_closed_form(frequency, xi, tol):
    # h = 0.01 m, against the residue solution of the two beam equations. Measured (|error|
    # of the complex receptance): at a node 6.7e-6 (static) / 1.2e-5 (300 Hz), mid-element
    # 9.9e-4 / 2.3e-3: the linear element misses part of the kink under the load, an error
    # of first order in h (halved at h = 0.005 m), which the DAF comparison carries too
    rail = timoshenko_rail(hsrdyna.load_config(overrides=BASE).track.rail)
    exact = complex(T.point_load_receptance(0.0, frequency, rail, K_F, C_F))
    err = abs(_receptance(0.01, frequency, xi) / exact - 1)
    assert err < tol
    if xi:
        half = abs(_receptance(0.005, frequency, xi) / exact - 1)
        assert 1.8 < err / half < 2.2
    # it can fail: a shear modulus 20 % off moves the receptance by more than the tolerance
    assert abs(_receptance(0.01, frequency, xi, 0.8 * 8.1e10) / exact - 1) > 2 * tol


def _model(irregularity: dict, speed: float, extra: dict | None = None, wave: bool = False):
    cfg = hsrdyna.load_config(overrides={**BASE, **irregularity, **(extra or {})})
    return build_model(cfg, speed, 0.2, 0.1) if wave else build_model(cfg, speed)


def _peak(m, t_end: float, wheel: int) -> float:
    """Peak contact force of ``wheel`` (0 leads) per P0 over ``t <= t_end`` (every step)."""
    r = integrate(m)
    return (
        float(r.contact_force[r.time <= t_end + 1e-12, wheel].max()) / m.vehicle.static_wheel_load
    )


@pytest.mark.slow
@pytest.mark.parametrize(
    ("support", "wave"),
    [("continuous", False), ("continuous", True), ("discrete", False)],
    ids=["flat_100kmh_continuous", "wave_0.2m_200kmh_continuous", "flat_100kmh_discrete"],
)
def test_daf_against_the_independent_timoshenko_reference(support, wave):
    # Wheel flat: 50 mm on wheel 4, 100 km/h, its first impact (the run until wheel 4 is
    # 0.6 m past the flat's first contact). Short wave: 0.2 m, 0.1 mm, 200 km/h, leading
    # wheel over a 2 m zone. The reference at h = 0.01 m, the solver's dt. Measured hsrdyna /
    # reference - 1 (docs/timoshenko.md, down to h = 0.0025 m): continuous flat +0.78 %
    # (+0.21 % at 0.0025 m), wave -0.59 % (-0.47 % at 0.005 m); discrete flat +1.06 %
    # (+0.54 % at 0.0025 m)
    speed = 200.0 if wave else 100.0
    irr = {**(WAVE if wave else FLAT), "track.support": support}
    if support == "discrete":
        irr["solver.reinjection_interval"] = 1.2
    m = _model(irr, speed, wave=wave)
    v = m.speed
    t_end, wheel = ((15.2 - 10.85) / v, 0) if wave else ((-8.4 + 10.85) / v, 3)
    ref = timoshenko_reference_run(m, 0.01, m.time_step, t_end)
    want = ref.contact_force[:, wheel].max() / ref.static_wheel_load
    got = _peak(m, t_end, wheel)
    assert abs(got / want - 1) < 0.015, (got, want)
    # it can fail: the Euler-Bernoulli rail (measured +21 % continuous flat, +6.7 % wave,
    # +21 % discrete flat) and half the shear modulus (-12 %, -5.5 %, -15 %) lie outside
    # (1.5 x G: +6.7 %, +1.6 %, +6.8 %)
    for extra in ({"track.rail.beam": "euler_bernoulli"}, {"track.rail.shear_modulus": 4.05e10}):
        assert abs(_peak(_model(irr, speed, extra, wave), t_end, wheel) / want - 1) > 0.015
