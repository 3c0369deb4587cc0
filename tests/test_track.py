"""Rail finite elements: element integrals, assembly, static deflection vs Winkler."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import solveh_banded

from hsrdyna.physics.track import (
    assemble,
    banded_to_dense,
    element_matrices,
    hermite_shape,
    interpolation_vector,
    rail_deflection_at,
    uniform_mesh,
    window_mesh,
)
from hsrdyna.physics.vehicle import wheel_offsets
from hsrdyna.steady.analytic import winkler_deflection


@pytest.mark.parametrize("length", [0.25, 0.5, 1.3])
def test_element_matrices_are_the_integrals_of_the_shape_functions(length):
    HtH, BtB = element_matrices(length)
    eps = 1e-5

    def N(x):
        return hermite_shape(x / length, length)[0]

    def d2N(x):  # second derivative by central differences of the analytic first derivative
        return (
            hermite_shape((x + eps) / length, length)[1]
            - hermite_shape((x - eps) / length, length)[1]
        ) / (2 * eps)

    for a in range(4):
        for b in range(4):
            m = quad(lambda x, a=a, b=b: N(x)[a] * N(x)[b], 0, length)[0]
            k = quad(lambda x, a=a, b=b: d2N(x)[a] * d2N(x)[b], 0, length)[0]
            assert HtH[a, b] == pytest.approx(m, rel=1e-9, abs=1e-12)
            assert BtB[a, b] == pytest.approx(k, rel=1e-5, abs=1e-6)


def test_shape_functions_interpolate_a_cubic_exactly():
    L, x0 = 0.7, 2.0
    poly = np.poly1d([0.3, -1.2, 0.5, 2.0])
    dpoly = poly.deriv()
    nodal = np.array([poly(x0), dpoly(x0), poly(x0 + L), dpoly(x0 + L)])
    xi = np.linspace(0, 1, 11)
    N, dN = hermite_shape(xi, L)
    assert np.allclose(N @ nodal, poly(x0 + xi * L), atol=1e-13)
    assert np.allclose(dN @ nodal, dpoly(x0 + xi * L), atol=1e-12)


def test_assembled_matrices_are_symmetric_positive_and_consistent(cfg):
    mesh = window_mesh(cfg.track.mesh, wheel_offsets(cfg.vehicle), 1.0)
    tm = assemble(mesh, cfg.track.rail, cfg.track.foundation)
    M = banded_to_dense(tm.M)
    K = banded_to_dense(tm.K)
    assert np.all(np.linalg.eigvalsh(K) > 0) and np.all(np.linalg.eigvalsh(M) > 0)
    # rigid translation: total mass and total foundation force of a unit uniform deflection
    ones = np.zeros(mesh.n_dof)
    ones[0::2] = 1.0
    length = mesh.offsets[-1] - mesh.offsets[0]
    assert ones @ M @ ones == pytest.approx(cfg.track.rail.mass_per_length * length, rel=1e-12)
    assert ones @ K @ ones == pytest.approx(cfg.track.foundation.stiffness * length, rel=1e-12)
    assert np.allclose(
        banded_to_dense(tm.C),
        cfg.track.foundation.damping * M / cfg.track.rail.mass_per_length,
        rtol=1e-12,
        atol=1e-9,
    )


def _static_error(cfg, mesh, x_load):
    tm = assemble(mesh, cfg.track.rail, cfg.track.foundation)
    P = 46.7e3
    dofs, w = interpolation_vector(mesh, x_load)
    F = np.zeros(mesh.n_dof)
    F[dofs] -= P * w
    u = solveh_banded(tm.K, F)
    x = np.linspace(x_load - 6, x_load + 6, 1201)
    ref = winkler_deflection(
        x - x_load, P, cfg.track.rail.bending_stiffness, cfg.track.foundation.stiffness
    )
    return np.abs(rail_deflection_at(mesh.nodes, u, x) - ref).max() / np.abs(ref).max()


@pytest.mark.parametrize("xi", [0.0, 0.3, 0.5])
def test_static_deflection_default_mesh_within_half_percent(cfg, xi):
    # docs/model.md §9 / issue acceptance: 0.5 % of the peak with the default mesh, for a
    # load anywhere in an element (measured: 0.005 % at a node, 0.11 % mid-element)
    mesh = window_mesh(cfg.track.mesh, wheel_offsets(cfg.vehicle), 1.0)
    h = cfg.track.mesh.fine_element_size
    err = _static_error(cfg, mesh, 10.0 + xi * h)
    assert err < 0.005
    assert err < 0.002  # the measured margin: a regression to the paper's 0.5 m mesh fails


def test_static_deflection_mid_element_converges_at_third_order(cfg):
    # a load between nodes is what the moving wheel sees; measured rates 2.8-2.9
    errs = [_static_error(cfg, uniform_mesh(-20, 20, h), 0.5 * h) for h in (0.5, 0.25, 0.125)]
    rates = [math.log2(errs[i] / errs[i + 1]) for i in range(2)]
    assert all(2.6 < r < 3.3 for r in rates), rates


def test_window_mesh_pattern(cfg):
    m = cfg.track.mesh
    mesh = window_mesh(m, wheel_offsets(cfg.vehicle), 1.0)
    lengths = mesh.element_lengths
    assert set(np.round(lengths, 12)) == {m.fine_element_size, m.coarse_element_size}
    assert mesh.offsets[0] == -m.window_length / 2 and mesh.offsets[-1] == m.window_length / 2
    fine = mesh.offsets[:-1][np.isclose(lengths, m.fine_element_size)]
    d = wheel_offsets(cfg.vehicle)
    assert fine.min() <= d.min() - m.fine_zone_margin
    assert fine.max() + m.fine_element_size >= d.max() + m.fine_zone_margin + 1.0
    # a shift by the re-injection interval maps nodes onto the same lattice
    shifted = mesh.offsets + 1.0
    assert np.allclose(np.round(shifted / 0.25), shifted / 0.25)


def test_interpolation_outside_mesh_is_refused(cfg):
    mesh = uniform_mesh(0, 10, 0.5)
    with pytest.raises(ValueError, match="outside the mesh"):
        interpolation_vector(mesh, 10.5)
