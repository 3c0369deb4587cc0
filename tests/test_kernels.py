"""Building blocks of the compiled kernel against dense numpy/scipy, and the ahead-of-time
build against numba's JIT."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.linalg import cholesky_banded

from hsrdyna import backend, kernels
from hsrdyna.integrator import _proportional, integrate
from hsrdyna.model import build_model
from hsrdyna.track import banded_to_dense


@pytest.fixture(scope="module")
def track(cfg):
    return build_model(cfg, 200, 1.0, 0.5).track


def test_scaled_cholesky_solve_equals_dense_solve(track):
    A = track.K + 1.6e9 * track.M + 2e4 * track.C
    fac = backend.scaled_factor(cholesky_banded(A, lower=False))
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
    Md, Cd = backend.band_diagonals(track.M), backend.band_diagonals(track.C)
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


def test_status_codes_agree():
    assert (backend.OK, backend.NOT_CONVERGED, backend.OUT_OF_MESH) == (
        kernels.OK,
        kernels.NOT_CONVERGED,
        kernels.OUT_OF_MESH,
    )


def test_ahead_of_time_kernels_equal_jit_bitwise(cfg, monkeypatch):
    k = backend.load_kernels()
    if os.environ.get("CI") == "true":
        assert k.kind == "aot"  # CI must exercise the default path
    if k.kind != "aot":
        pytest.skip("the ahead-of-time build is not available on this machine")
    c = cfg.replace({"irregularity.rough_start": 11.0, "irregularity.rough_length": 3.0})
    model = build_model(c, 250, 1.0, 1.0)  # loses contact, re-injects the window
    aot = integrate(model)
    jit = backend.Kernels(kernels.advance, kernels.reinject, "jit")
    monkeypatch.setattr(backend, "load_kernels", lambda: jit)
    ref = integrate(model)
    assert aot.reinjections > 10 and np.any(aot.contact_force == 0.0)
    for name in ("contact_force", "wheel_displacement", "rail_displacement_at_wheel"):
        assert np.array_equal(getattr(aot, name), getattr(ref, name)), name
    assert np.array_equal(aot.final.u, ref.final.u)


def test_a_case_runs_without_numba_in_the_process():
    # the point of the ahead-of-time build: numba's compiler and JIT stay out of memory
    if backend.load_kernels().kind != "aot":
        pytest.skip("the ahead-of-time build is not available on this machine")
    code = (
        "import sys, hsrdyna\n"
        "c = hsrdyna.load_config(overrides={'irregularity.rough_length': 2.0})\n"
        "hsrdyna.simulate(c, speed_kmh=300, wavelength_m=1.0, amplitude_mm=0.5)\n"
        "print('numba' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
