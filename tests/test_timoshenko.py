"""Timoshenko rail (hsrdyna.physics.timoshenko): the IIE element against closed forms.

Tolerances come from the convergence study of docs/timoshenko.md (UIC60, k_f = 6e7 N/m^2,
c_f = 6e4 N s/m^2); each test states the figure it was set from.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import eigh, solveh_banded

from hsrdyna.config import FoundationParams, RailParams
from hsrdyna.physics.timoshenko import (
    BANDWIDTH,
    TimoshenkoRail,
    assemble,
    bending_wavenumber,
    bloch_frequencies,
    dispersion_frequencies,
    element_matrices,
    euler_bernoulli_pinned_pinned_frequency,
    harmonic_point_receptance,
    iie_shape,
    iie_shape_derivatives,
    iie_unit_matrices,
    in_element_compliance,
    interpolation_vector,
    pinned_pinned_frequency,
    point_load_receptance,
    rail_deflection_at,
    shear_parameter,
    simply_supported_frequencies,
    timoshenko_dynamic_stiffness,
)
from hsrdyna.physics.track import assemble as eb_assemble
from hsrdyna.physics.track import banded_to_dense
from hsrdyna.physics.track import element_matrices as eb_element_matrices
from hsrdyna.steady import winkler_deflection

RAIL = TimoshenkoRail(2.1e11, 3.055e-5, 60.34)
KF, CF = 6.0e7, 6.0e4  # continuous-track foundation per rail (MODEL defaults)
SPACING = 0.6


def _dense(ab: np.ndarray) -> np.ndarray:
    return banded_to_dense(ab)


# ------------------------------------------------------------------------------------------
# parameters
@pytest.mark.parametrize(
    "name", ["youngs_modulus", "second_moment_of_area", "mass_per_length", "shear_modulus",
             "shear_coefficient", "area"],
)  # fmt: skip
@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, True, "8e10"])
def test_bad_parameter_names_the_key(name, bad):
    kw = {"youngs_modulus": 2.1e11, "second_moment_of_area": 3.055e-5, "mass_per_length": 60.34}
    kw[name] = bad
    with pytest.raises(ValueError, match=rf"track\.rail\.{name} = "):
        TimoshenkoRail(**kw)


def test_derived_values():
    assert RAIL.bending_stiffness == pytest.approx(6.4155e6)
    assert RAIL.shear_stiffness == pytest.approx(0.4 * 8.1e10 * 7.687e-3)
    assert RAIL.rotary_inertia == pytest.approx(60.34 * 3.055e-5 / 7.687e-3)
    assert shear_parameter(RAIL, 0.3) == pytest.approx(12 * 6.4155e6 / (2.490588e8 * 0.09))
    with pytest.raises(ValueError, match="element length"):
        shear_parameter(RAIL, 0.0)
    with pytest.raises(ValueError, match="foundation_stiffness = -1"):
        assemble(np.array([0.0, 0.3]), RAIL, -1.0)
    with pytest.raises(ValueError, match="foundation_damping = nan"):
        assemble(np.array([0.0, 0.3]), RAIL, KF, math.nan)
    with pytest.raises(ValueError, match="strictly increasing"):
        assemble(np.array([0.0, 0.3, 0.3]), RAIL)
    with pytest.raises(ValueError, match="mass = 'lumped'"):
        element_matrices(RAIL, 0.3, "lumped")
    with pytest.raises(ValueError, match="mode"):
        simply_supported_frequencies(0.6, RAIL, 0)


# ------------------------------------------------------------------------------------------
# the element
@pytest.mark.parametrize("h", [0.1, 0.3, 0.6])
def test_shape_functions_interpolate_the_nodes_and_solve_the_static_beam(h):
    phi = shear_parameter(RAIL, h)
    Nw, Nt = iie_shape(np.array([0.0, 1.0]), h, phi)
    np.testing.assert_allclose(Nw[:, [0, 2]], np.eye(2), atol=1e-15)  # w at the nodes
    np.testing.assert_allclose(Nt[:, [1, 3]], np.eye(2), atol=1e-15)  # theta at the nodes
    np.testing.assert_allclose(Nw[:, [1, 3]], 0.0, atol=1e-15)
    np.testing.assert_allclose(Nt[:, [0, 2]], 0.0, atol=1e-15)
    # derivatives against central differences
    xi, d = np.linspace(0.05, 0.95, 7), 1e-6
    dNw, dNt = iie_shape_derivatives(xi, h, phi)
    fw = (iie_shape(xi + d, h, phi)[0] - iie_shape(xi - d, h, phi)[0]) / (2 * d * h)
    ft = (iie_shape(xi + d, h, phi)[1] - iie_shape(xi - d, h, phi)[1]) / (2 * d * h)
    np.testing.assert_allclose(dNw, fw, rtol=1e-7, atol=1e-7 * np.abs(fw).max())
    np.testing.assert_allclose(dNt, ft, rtol=1e-7, atol=1e-7 * np.abs(ft).max())
    # exact homogeneous static solution: constant shear, EI theta'' + Q = 0
    EI, a = RAIL.bending_stiffness, RAIL.shear_stiffness
    Nw0, Nt0 = iie_shape(xi, h, phi)
    Q = a * (dNw - Nt0)
    np.testing.assert_allclose(Q, Q[:1].repeat(xi.size, 0), rtol=1e-9, atol=1e-6 * a / h)
    d2t = iie_shape_derivatives(xi + d, h, phi)[1] - iie_shape_derivatives(xi - d, h, phi)[1]
    np.testing.assert_allclose(EI * d2t / (2 * d * h) + Q, 0.0, atol=1e-6 * np.abs(Q).max())


@pytest.mark.parametrize("h", [0.05, 0.3, 0.6])
def test_closed_form_matrices_are_gauss_integrals_of_the_shape_functions(h):
    phi = shear_parameter(RAIL, h)
    x, wt = np.polynomial.legendre.leggauss(6)  # exact for the degree-6 integrands
    xi, wt = (x + 1) / 2, wt / 2 * h
    Nw, Nt = iie_shape(xi, h, phi)
    dNw, dNt = iie_shape_derivatives(xi, h, phi)
    NwNw, NtNt, Ku = iie_unit_matrices(h, phi)
    np.testing.assert_allclose(NwNw, np.einsum("g,gi,gj->ij", wt, Nw, Nw), rtol=1e-13, atol=0)
    np.testing.assert_allclose(
        NtNt, np.einsum("g,gi,gj->ij", wt, Nt, Nt), rtol=1e-12, atol=1e-14 * np.abs(NtNt).max()
    )
    g = dNw - Nt  # shear strain per DOF
    K_num = np.einsum(
        "g,gi,gj->ij", wt, dNt, dNt
    ) + RAIL.shear_stiffness / RAIL.bending_stiffness * (np.einsum("g,gi,gj->ij", wt, g, g))
    np.testing.assert_allclose(Ku, K_num, rtol=1e-11, atol=1e-12 * np.abs(Ku).max())
    M, K, H = element_matrices(RAIL, h)
    np.testing.assert_allclose(M, RAIL.mass_per_length * NwNw + RAIL.rotary_inertia * NtNt)
    np.testing.assert_allclose(K, RAIL.bending_stiffness * Ku)
    # rigid-body modes: translation and rotation about the left node carry no strain energy
    for q in (np.array([1.0, 0, 1.0, 0]), np.array([0, 1.0, h, 1.0])):
        assert abs(q @ K @ q) < 1e-9 * np.abs(K).max()
    assert np.linalg.eigvalsh(M).min() > 0


@pytest.mark.parametrize("h", [0.1, 0.25, 0.6, 1.0])
def test_euler_bernoulli_limit_reproduces_the_hermite_element(h):
    """Phi = 0 is the Hermite element exactly; G -> inf and rhoI -> 0 (A -> inf) to
    round-off."""
    HtH, BtB = eb_element_matrices(h)
    NwNw, NtNt, Ku = iie_unit_matrices(h, 0.0)
    np.testing.assert_allclose(NwNw, HtH, rtol=1e-15, atol=1e-17)
    np.testing.assert_allclose(Ku, BtB, rtol=1e-15, atol=1e-14)
    eb = TimoshenkoRail(2.1e11, 3.055e-5, 60.34, area=7.687e15)
    assert shear_parameter(eb, h) < 1e-15 and eb.rotary_inertia < 1e-12
    M, K, H = element_matrices(eb, h)
    np.testing.assert_allclose(K, eb.bending_stiffness * BtB, rtol=1e-12)
    np.testing.assert_allclose(M, 60.34 * HtH, rtol=1e-12, atol=1e-12 * 60.34 * h**3)
    np.testing.assert_allclose(H, HtH, rtol=1e-12, atol=1e-14)
    # and the assembled global matrices equal hsrdyna.physics.track's, DOF for DOF
    nodes = np.array([0.0, 0.25, 0.5, 1.5, 2.0])
    Mt, Ct, Kt = assemble(nodes, eb, KF, CF)
    ref = eb_assemble(
        type("M", (), {"offsets": nodes})(), RailParams(2.1e11, 3.055e-5, 60.34),
        FoundationParams(KF, CF),
    )  # fmt: skip
    assert Mt.shape == ref.M.shape == (BANDWIDTH + 1, 10)
    for A, B in ((Mt, ref.M), (Ct, ref.C), (Kt, ref.K)):
        np.testing.assert_allclose(A, B, rtol=1e-12, atol=1e-12 * np.abs(B).max())


def test_interpolation_uses_the_element_shape_functions():
    nodes = np.array([0.0, 0.3, 0.6, 0.75])
    rng = np.random.default_rng(3)
    u = rng.normal(size=8)
    x = np.array([0.0, 0.1, 0.3, 0.45, 0.7, 0.75])
    w, t = rail_deflection_at(nodes, u, x, RAIL)
    for xx, ww, tt in zip(x, w, t, strict=True):
        dofs, Nw, h, xi = interpolation_vector(nodes, xx, RAIL)
        assert ww == pytest.approx(Nw @ u[dofs], rel=1e-14)
        assert tt == pytest.approx(iie_shape(xi, h, shear_parameter(RAIL, h))[1] @ u[dofs])
    np.testing.assert_allclose(w[[0, 2, 5]], u[[0, 2, 6]], rtol=1e-14)
    assert np.isnan(rail_deflection_at(nodes, u, [0.8], RAIL)[0][0])
    with pytest.raises(ValueError, match="outside the mesh"):
        interpolation_vector(nodes, -0.1, RAIL)


# ------------------------------------------------------------------------------------------
# closed forms of the continuous beam
def test_closed_forms_and_their_euler_bernoulli_limit():
    f_t, f_shear = simply_supported_frequencies(SPACING, RAIL)
    f_eb = euler_bernoulli_pinned_pinned_frequency(SPACING, RAIL)
    assert f_eb == pytest.approx(1422.7545, rel=1e-6)  # docs/verification.md value
    assert f_t == pytest.approx(1068.887, rel=1e-5) and f_t == pinned_pinned_frequency(
        SPACING, RAIL
    )
    assert f_t < f_eb < f_shear
    # the frequencies satisfy the frequency equation D(k, omega) = 0 of the free beam
    k = math.pi / SPACING
    for f in (f_t, f_shear):
        D = timoshenko_dynamic_stiffness(k, 2 * math.pi * f, RAIL)
        assert abs(D) < 1e-9 * RAIL.bending_stiffness * k**4
    # Euler-Bernoulli limit of every closed form
    eb = TimoshenkoRail(2.1e11, 3.055e-5, 60.34, area=7.687e15)
    assert pinned_pinned_frequency(SPACING, eb) == pytest.approx(f_eb, rel=1e-10)
    kk, om = np.array([0.5, 3.0, 10.0]), np.array([100.0, 3000.0, 9000.0])
    np.testing.assert_allclose(
        timoshenko_dynamic_stiffness(kk, om, eb).real,
        eb.bending_stiffness * kk**4 - eb.mass_per_length * om**2, rtol=1e-9,
    )  # fmt: skip
    w1, _ = dispersion_frequencies(kk, eb, KF)
    np.testing.assert_allclose(w1, np.sqrt((eb.bending_stiffness * kk**4 + KF) / 60.34), rtol=1e-9)


def test_dispersion_relation_roots():
    k = np.linspace(0.0, 30.0, 31)
    w1, w2 = dispersion_frequencies(k, RAIL, KF)
    assert w1[0] == pytest.approx(math.sqrt(KF / RAIL.mass_per_length), rel=1e-12)
    assert w2[0] == pytest.approx(math.sqrt(RAIL.shear_stiffness / RAIL.rotary_inertia), rel=1e-12)
    for w in (w1, w2):  # both roots make the foundation-loaded dynamic stiffness vanish
        D = timoshenko_dynamic_stiffness(k[1:], w[1:], RAIL) + KF
        scale = RAIL.bending_stiffness * k[1:] ** 4 + KF + RAIL.mass_per_length * w[1:] ** 2
        assert np.abs(D / scale).max() < 1e-10
    # bending_wavenumber inverts the flexural branch; nothing propagates below sqrt(kf/m)
    np.testing.assert_allclose(bending_wavenumber(w1[1:] / (2 * np.pi), RAIL, KF), k[1:], rtol=1e-9)
    assert np.isnan(bending_wavenumber(100.0, RAIL, KF))


def test_point_load_receptance_against_fourier_integral_and_winkler():
    # static: the residue sum against a numerical Fourier integral of 1 / (D + k_f)
    def g(k):
        return 1.0 / (timoshenko_dynamic_stiffness(k, 0.0, RAIL).real + KF)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # QAWF's cycle diagnostics; the result is checked
        num = [quad(g, 0, np.inf, epsabs=1e-22, limit=500)[0]] + [
            quad(g, 0, np.inf, weight="cos", wvar=x, epsabs=1e-22, limlst=200)[0]
            for x in (0.7, 2.0)
        ]
    res = point_load_receptance(np.array([0.0, 0.7, 2.0]), 0.0, RAIL, KF).real
    np.testing.assert_allclose(res, np.array(num) / math.pi, rtol=1e-9)
    # Euler-Bernoulli limit: Winkler's closed form
    eb = TimoshenkoRail(2.1e11, 3.055e-5, 60.34, area=7.687e15)
    x = np.array([0.0, 0.5, 2.0])
    np.testing.assert_allclose(
        point_load_receptance(x, 0.0, eb, KF).real,
        -winkler_deflection(x, 1.0, eb.bending_stiffness, KF), rtol=1e-9,
    )  # fmt: skip
    # the shear kink makes the Timoshenko rail softer under the load (~ 6 % for UIC60)
    ratio = (
        point_load_receptance(0.0, 0.0, RAIL, KF).real
        / point_load_receptance(0.0, 0.0, eb, KF).real
    )
    assert 1.03 < ratio < 1.10
    with pytest.raises(ValueError, match="foundation_damping"):
        point_load_receptance(0.0, 500.0, RAIL, KF, 0.0)


# ------------------------------------------------------------------------------------------
# checks by mesh
def test_mesh_free_waves_follow_the_dispersion_relation():
    """Bloch waves of the IIE mesh vs the closed form. Study (docs/timoshenko.md): with
    consistent mass the flexural frequency error is 0.004 % / 0.04 % / 0.43 % at 12 elements
    per wavelength for h = 0.5 / 0.3 / 0.1 m, and falls at second order in h."""
    for h, tol in ((0.5, 1e-4), (0.3, 6e-4), (0.1, 6e-3)):
        mu = 2 * np.pi / 12
        wb = bloch_frequencies([mu], h, RAIL, KF)[0, 0]
        we = dispersion_frequencies(mu / h, RAIL, KF)[0]
        assert 0 < wb / we - 1 < tol  # consistent mass: from above
    # second order: halving h at fixed wavenumber quarters the error
    k = 2 * np.pi / 1.26  # the Timoshenko bending wave at 1 kHz
    err = [bloch_frequencies([k * h], h, RAIL, KF)[0, 0] / dispersion_frequencies(k, RAIL, KF)[0]
           - 1 for h in (0.1, 0.05, 0.025)]  # fmt: skip
    assert 3.6 < err[0] / err[1] < 4.4 and 3.6 < err[1] / err[2] < 4.4


def test_simply_supported_beam_on_foundation_modes():
    """A second mesh check: sin(n pi x / L) modes of a simply supported beam on the Winkler
    layer are exact Timoshenko modes, and the FE's standing waves are its Bloch waves, so the
    eigenfrequencies of a 6 m span (h = 0.05 m) equal bloch_frequencies(n pi h / L) to
    round-off and dispersion_frequencies(n pi / L) within the mesh error (measured from
    5e-9 at n = 1 to +0.79 % at n = 20, 2.3 kHz, 12 elements per wavelength)."""
    L, h = 6.0, 0.05
    nodes = np.linspace(0.0, L, round(L / h) + 1)
    M, _, K = assemble(nodes, RAIL, KF)
    keep = np.setdiff1d(np.arange(2 * nodes.size), [0, 2 * nodes.size - 2])
    w2 = eigh(_dense(K)[np.ix_(keep, keep)], _dense(M)[np.ix_(keep, keep)], eigvals_only=True,
              subset_by_index=[0, 19])  # fmt: skip
    k = np.arange(1, 21) * np.pi / L
    np.testing.assert_allclose(np.sqrt(w2), bloch_frequencies(k * h, h, RAIL, KF)[:, 0], rtol=1e-8)
    rel = np.sqrt(w2) / dispersion_frequencies(k, RAIL, KF)[0] - 1
    assert np.all(rel > 0) and rel[:10].max() < 1.5e-3 and rel.max() < 1e-2


def _span_frequency(n_el: int, mass: str = "consistent", n_bays: int = 1) -> float:
    """Pinned-pinned frequency [Hz] of rigid supports every 0.6 m: n_bays bays of n_el IIEs,
    w = 0 at every support node; the lowest eigenfrequency (alternate bays in anti-phase: the
    single span's first mode, the lower edge of the first pass band)."""
    nodes = np.linspace(0.0, n_bays * SPACING, n_bays * n_el + 1)
    M, _, K = assemble(nodes, RAIL, mass=mass)
    keep = np.setdiff1d(np.arange(2 * nodes.size), 2 * n_el * np.arange(n_bays + 1))
    w2 = eigh(_dense(K)[np.ix_(keep, keep)], _dense(M)[np.ix_(keep, keep)], eigvals_only=True,
              subset_by_index=[0, 0])  # fmt: skip
    return float(np.sqrt(w2[0]) / (2 * np.pi))


def test_pinned_pinned_frequency_of_the_mesh():
    """Closed form 1068.89 Hz (EB 1422.75 Hz). Study: consistent mass +4.05 / +1.78 / +1.00 /
    +0.44 % with 2 / 3 / 4 / 6 elements per bay (second order); averaged mass -0.37 / -0.06 /
    -0.02 %. The default discrete-track mesh (0.3 m, 2 per bay) does NOT hold 0.5 % with the
    consistent mass; 6 per bay (0.1 m) or the averaged mass at 0.3 m does."""
    f0 = pinned_pinned_frequency(SPACING, RAIL)
    assert abs(_span_frequency(6) / f0 - 1) < 5e-3
    f6 = _span_frequency(6)
    assert abs(f6 / f0 - 1) < 5e-3
    assert _span_frequency(6, n_bays=20) == pytest.approx(f6, rel=1e-9)  # the periodic rail
    fa = _span_frequency(2, "averaged")
    assert abs(fa / f0 - 1) < 5e-3
    assert _span_frequency(2, "averaged", n_bays=20) == pytest.approx(fa, rel=1e-9)
    e2, e4 = _span_frequency(2) / f0 - 1, _span_frequency(4) / f0 - 1
    assert 0.035 < e2 < 0.045  # the default 0.3 m mesh with consistent mass: 4 % high
    assert 3.5 < e2 / e4 < 4.5  # second order


# ------------------------------------------------------------------------------------------
# contact between nodes
def test_in_element_compliance_is_exact_on_a_beam_without_foundation():
    """Cantilever (clamped at 0, free at 1.2 m) under a point load at a inside an element:
    w(a) = P a^3/(3EI) + P a/kGA. The IIE nodal values are exact, so FE interpolation plus
    in_element_compliance is exact to round-off, without it 5.6 / 4.9 / 0.6 % short
    (xi = 0.25, 0.5, 0.8)."""
    L = 1.2
    nodes = np.linspace(0.0, L, 5)
    _, _, K = assemble(nodes, RAIL)
    Kd = _dense(K)[2:, 2:]
    EI, kga = RAIL.bending_stiffness, RAIL.shear_stiffness
    for a in (0.375, 0.45, 0.6 + 0.3 * 0.8):
        dofs, Nw, hh, xi = interpolation_vector(nodes, a, RAIL)
        F = np.zeros(2 * nodes.size)
        F[dofs] = Nw
        u = np.r_[0.0, 0.0, np.linalg.solve(Kd, F[2:])]
        exact = a**3 / (3 * EI) + a / kga
        c = in_element_compliance(RAIL, hh, xi)
        assert Nw @ u[dofs] + c == pytest.approx(exact, rel=1e-11)
        assert (exact - Nw @ u[dofs]) / exact > 0.005
        # bending + shear alone (no coupling term) is exact only at mid-element
        p = xi * (1 - xi)
        approx = p**3 * hh**3 / (3 * EI) + p * hh / kga
        assert (approx == pytest.approx(c, rel=1e-12)) == (abs(xi - 0.5) < 1e-12)
    assert in_element_compliance(RAIL, 0.3, 0.0) == 0.0
    with pytest.raises(ValueError, match="xi"):
        in_element_compliance(RAIL, 0.3, 1.5)


def _static_error(h: float, xi: float, correct: bool) -> float:
    n = round(20.0 / h)
    nodes = np.arange(-n, n + 1) * h
    _, _, K = assemble(nodes, RAIL, KF)
    dofs, Nw, hh, x = interpolation_vector(nodes, xi * h, RAIL)
    F = np.zeros(K.shape[1])
    F[dofs] = Nw
    w = Nw @ solveh_banded(K, F)[dofs]
    if correct:
        w += in_element_compliance(RAIL, hh, x)
    return w / point_load_receptance(0.0, 0.0, RAIL, KF).real - 1


def test_static_deflection_under_the_load_converges_with_the_correction():
    """Winkler beam, load at mid-element. Study: uncorrected -2.53 / -2.12 / -0.88 / -0.45 %
    at h = 0.3 / 0.25 / 0.1 / 0.05 m (first order), corrected +0.43 / +0.29 / +0.046 /
    +0.011 % (second order)."""
    u = [_static_error(h, 0.5, False) for h in (0.1, 0.05)]
    c = [_static_error(h, 0.5, True) for h in (0.25, 0.1, 0.05)]
    assert 1.8 < u[0] / u[1] < 2.2  # first order
    assert 3.6 < c[1] / c[2] < 4.4  # second order
    assert -0.03 < u[0] < -0.0075 and 0 < c[0] < 0.0035
    assert abs(_static_error(0.25, 0.25, True)) < 0.0025  # +0.19 % at xi = 1/4


def test_harmonic_receptance_at_the_contact_point():
    """Receptance under a harmonic point load at mid-element vs the continuous beam (k_f, c_f).
    The mesh converges to the closed form at a node (1 kHz, h = 0.02 m: 0.02 %); between
    nodes the correction turns first-order into second-order convergence. Study at 300 Hz:
    uncorrected 6.15 / 5.16 / 2.14 %, corrected 1.41 / 0.96 / 0.15 % at h = 0.3 / 0.25 / 0.1 m.
    """
    ex = point_load_receptance(0.0, 1000.0, RAIL, KF, CF)
    nodes = np.arange(-3000, 3001) * 0.02
    fe = harmonic_point_receptance(nodes, RAIL, 0.0, 1000.0, KF, CF)
    assert abs(fe / ex - 1) < 5e-4
    ex = complex(point_load_receptance(0.0, 300.0, RAIL, KF, CF))
    errs = {}
    for h in (0.25, 0.1, 0.05):
        n = round(60 / h)
        nodes = np.arange(-n, n + 1) * h
        for corr in (False, True):
            r = harmonic_point_receptance(nodes, RAIL, 0.5 * h, 300.0, KF, CF, correct=corr)
            errs[h, corr] = abs(r / ex - 1)
    assert errs[0.25, True] < 0.012 and errs[0.25, False] > 4 * errs[0.25, True]
    assert 1.8 < errs[0.1, False] / errs[0.05, False] < 2.2
    assert 3.4 < errs[0.1, True] / errs[0.05, True] < 4.6


def test_euler_bernoulli_limit_of_the_harmonic_receptance():
    """The residue receptance in the EB limit against hsrdyna's Hermite track (a second code:
    hsrdyna.physics.receptance.point_receptance on a 120 m mesh of 0.05 m elements)."""
    from hsrdyna.physics.receptance import point_receptance
    from hsrdyna.physics.supports import rail_layout
    from hsrdyna.physics.track import uniform_mesh

    eb = TimoshenkoRail(2.1e11, 3.055e-5, 60.34, area=7.687e15)
    mesh = uniform_mesh(-60.0, 60.0, 0.05)
    tr = eb_assemble(mesh, RailParams(2.1e11, 3.055e-5, 60.34), FoundationParams(KF, CF))
    f = np.array([50.0, 500.0, 1500.0])
    fe = point_receptance(tr, rail_layout(mesh.n_nodes), mesh, 0.0, f)
    ex = np.array([complex(point_load_receptance(0.0, x, eb, KF, CF)) for x in f])
    np.testing.assert_allclose(fe, ex, rtol=2e-5)


def test_contact_force_transfer_with_the_correction():
    """|F / eta| of a wheel (1001.5 kg) on the linearised Hertz spring (k_H = 1.0525e9 N/m)
    on the rail, the load at mid-element. Study (docs/timoshenko.md): h = 0.1 m corrected
    +0.34 / +0.32 / -0.39 % at 500 / 1000 / 2000 Hz, uncorrected +0.55 / +8.1 / +11.0 %."""
    k_h, m_w = 1.0525e9, 1001.5
    nodes = np.arange(-600, 601) * 0.1

    def transfer(alpha, f):
        return 1.0 / abs(alpha + 1.0 / k_h - 1.0 / (m_w * (2 * np.pi * f) ** 2))

    for f, tol_c, min_u in ((500.0, 0.005, 0.004), (1000.0, 0.005, 0.06), (2000.0, 0.006, 0.08)):
        ex = transfer(complex(point_load_receptance(0.0, f, RAIL, KF, CF)), f)
        c = transfer(harmonic_point_receptance(nodes, RAIL, 0.05, f, KF, CF, True), f)
        u = transfer(harmonic_point_receptance(nodes, RAIL, 0.05, f, KF, CF, False), f)
        assert abs(c / ex - 1) < tol_c
        assert u / ex - 1 > min_u
