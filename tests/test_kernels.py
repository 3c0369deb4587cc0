"""Building blocks of the compiled kernel against dense numpy/scipy."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import cholesky_banded

from hsrdyna import kernels
from hsrdyna.integrator import _proportional
from hsrdyna.model import build_model
from hsrdyna.track import banded_to_dense


@pytest.fixture(scope="module")
def track(cfg):
    return build_model(cfg, 200, 1.0, 0.5).track


def test_scaled_cholesky_solve_equals_dense_solve(track):
    A = track.K + 1.6e9 * track.M + 2e4 * track.C
    fac = kernels.scaled_factor(cholesky_banded(A, lower=False))
    rng = np.random.default_rng(1)
    b = rng.standard_normal(A.shape[1])
    x = np.empty_like(b)
    kernels.cho_solve(fac, b, x)
    ref = np.linalg.solve(banded_to_dense(A), b)
    assert np.allclose(x, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    kernels.cho_solve(fac, b, b)  # in place
    assert np.array_equal(b, x)


def test_banded_products_equal_dense_products(track):
    n = track.M.shape[1]
    rng = np.random.default_rng(2)
    p, c = rng.standard_normal(n), rng.standard_normal(n)
    pad = np.zeros((2, n + 6))
    pad[0, 3:-3], pad[1, 3:-3] = p, c
    Md, Cd = kernels.band_diagonals(track.M), kernels.band_diagonals(track.C)
    y = np.empty(n)
    kernels.band_predictor(Md, Cd, pad[0], pad[1], y)
    ref = banded_to_dense(track.M) @ p + banded_to_dense(track.C) @ c
    assert np.allclose(y, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    kernels.band_product(Md, pad[0], y)
    assert np.allclose(y, banded_to_dense(track.M) @ p, rtol=1e-12, atol=1e-9)


def test_proportional_damping_is_detected_only_when_exact(track):
    r = _proportional(track.C, track.M)
    assert r == pytest.approx(6.0e4 / 60.34, rel=1e-12)
    C = track.C.copy()
    C[3, 5] *= 1.001
    assert _proportional(C, track.M) == -1.0
