"""Building blocks of the compiled kernel against dense numpy/scipy, and the ahead-of-time
build against numba's JIT."""

from __future__ import annotations

import inspect
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import cholesky_banded

from hsrdyna.kernels import abi as kernel_abi
from hsrdyna.kernels import banded, contact
from hsrdyna.kernels import batch as kernels_batch
from hsrdyna.kernels import loader as backend
from hsrdyna.kernels import step as kernels
from hsrdyna.model.build import build_model
from hsrdyna.physics.track import banded_to_dense
from hsrdyna.solver import packing
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import _proportional


@pytest.fixture(scope="module")
def track(cfg):
    return build_model(cfg, 200, 1.0, 0.5).track


def test_scaled_cholesky_solve_equals_dense_solve(track):
    A = track.K + 1.6e9 * track.M + 2e4 * track.C
    fac = packing.scaled_factor(cholesky_banded(A, lower=False))
    rng = np.random.default_rng(1)
    b = rng.standard_normal(A.shape[1])
    x = np.empty_like(b)
    banded.cho_solve(fac, b, x)
    ref = np.linalg.solve(banded_to_dense(A), b)
    assert np.allclose(x, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    banded.cho_solve(fac, b, b)  # in place
    assert np.array_equal(b, x)


def test_banded_products_equal_dense_products(track):
    n = track.M.shape[1]
    rng = np.random.default_rng(2)
    p, c = rng.standard_normal(n), rng.standard_normal(n)
    pad = np.zeros((2, n + 6))
    pad[0, 3:-3], pad[1, 3:-3] = p, c
    Md, Cd = packing.band_diagonals(track.M), packing.band_diagonals(track.C)
    y = np.empty(n)
    banded.band_predictor(Md, Cd, pad[0], pad[1], y)
    ref = banded_to_dense(track.M) @ p + banded_to_dense(track.C) @ c
    assert np.allclose(y, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    banded.band_product(Md, pad[0], y)
    assert np.allclose(y, banded_to_dense(track.M) @ p, rtol=1e-12, atol=1e-9)


def test_proportional_damping_is_detected_only_when_exact(track):
    r = _proportional(track.C, track.M)
    assert r == pytest.approx(6.0e4 / 60.34, rel=1e-12)
    C = track.C.copy()
    C[3, 5] *= 1.001
    assert _proportional(C, track.M) == -1.0


def test_status_codes_are_defined_once():
    codes = (kernel_abi.OK, kernel_abi.NOT_CONVERGED, kernel_abi.OUT_OF_MESH, kernel_abi.NON_FINITE)
    assert len(set(codes)) == 4 and set(kernel_abi.STATUS_NAMES) == set(codes)
    for name in ("OK", "NOT_CONVERGED", "OUT_OF_MESH", "NON_FINITE"):
        assert getattr(backend, name) is getattr(kernel_abi, name)
        assert getattr(kernels, name) is getattr(kernel_abi, name)


@pytest.mark.parametrize(
    ("func", "table"),
    [
        (kernels.advance, kernel_abi.ADVANCE_PARAMS),
        (kernels.reinject, kernel_abi.REINJECT_PARAMS),
        (kernels_batch.advance_batch, kernel_abi.ADVANCE_BATCH_PARAMS),
    ],
)
def test_aot_signature_table_matches_the_kernel_parameters(func, table):
    names = list(inspect.signature(func.py_func).parameters)
    assert names == [name for name, _, _ in table]
    sig = kernel_abi.signature(table, "void")
    assert sig.count(",") == len(names) - 1 + sum(t.count(",") for _, t, _ in table)


def test_packed_slots_are_distinct_and_in_range():
    # the batched kernel's slots extend the one-case arrays (I_FAIL_CASE, W_FPREV)
    groups = {
        "I_": kernel_abi.N_ICTL_BATCH,
        "P_": kernel_abi.N_PAR,
        "W_": kernel_abi.N_WHEEL_F_BATCH,
        "IW_": kernel_abi.N_WHEEL_I,
        "O_": kernel_abi.N_OUT,
    }
    for prefix, size in groups.items():
        slots = [v for k, v in vars(kernel_abi).items() if k.startswith(prefix)]
        assert sorted(slots) == sorted(set(slots)) and all(0 <= v < size for v in slots), prefix


def _banded_spd(n, bw, seed):
    rng = np.random.default_rng(seed)
    ab = rng.standard_normal((bw + 1, n))
    ab[bw] = np.abs(ab[bw]) + 2.0 * (bw + 1)  # diagonally dominant
    for d in range(1, bw + 1):
        ab[bw - d, :d] = 0.0
    return ab


@pytest.mark.parametrize("bw", [1, 3, 5, 8])
def test_general_bandwidth_solve_equals_dense_solve(bw):
    ab = _banded_spd(60, bw, bw)
    fac = packing.scaled_factor(cholesky_banded(ab, lower=False))
    assert fac.shape == (60, 2 * bw + 1)
    b = np.random.default_rng(0).standard_normal(60)
    x = np.empty_like(b)
    banded.cho_solve_band(fac, b, x)
    ref = np.linalg.solve(banded_to_dense(ab), b)
    assert np.allclose(x, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    y = np.empty_like(b)
    banded.band_solve(fac, b, y)
    if bw == 3:  # the specialised solve runs the same operations in the same order
        z = np.empty_like(b)
        banded.cho_solve(fac, b, z)
        assert np.array_equal(y, z) and np.array_equal(z, x)
    else:
        assert np.array_equal(y, x)


@pytest.mark.parametrize("bw", [2, 5])
def test_general_bandwidth_products_equal_dense_products(bw):
    ab = _banded_spd(40, bw, 10 + bw)
    D = packing.band_diagonals(ab)
    p = np.random.default_rng(1).standard_normal(40)
    pad = np.zeros(40 + 2 * bw)
    pad[bw:-bw] = p
    y = np.empty(40)
    banded.band_product(D, pad, y)
    assert np.allclose(y, banded_to_dense(ab) @ p, rtol=1e-12, atol=1e-12)
    banded.band_predictor(D, D, pad, pad, y)
    assert np.allclose(y, 2 * banded_to_dense(ab) @ p, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("extra", [4, 1])
def test_corrector_for_more_wheels_keeps_the_four_wheel_result(extra):
    # wheels beyond the fourth (general path) that carry no force leave the rail update of
    # the four-wheel path bitwise unchanged: same terms, same order
    rng = np.random.default_rng(5)
    n, nq = 50, 10
    par = np.zeros(kernel_abi.N_PAR)
    par[kernel_abi.P_DT] = 1e-4
    par[kernel_abi.P_GAMMA] = 0.5
    par[kernel_abi.P_A0 : kernel_abi.P_A0 + 6] = rng.uniform(1.0, 2.0, 6)
    vmat = rng.standard_normal((3, 1, nq, nq))
    ustar, qstar = rng.standard_normal(n), rng.standard_normal(nq)
    N4, cols4 = rng.standard_normal((4, 4)), rng.standard_normal((4, 4, n))
    results = []
    for nw in (4, 4 + extra):
        N = np.vstack([N4, np.ones((nw - 4, 4))])
        cols = np.concatenate([cols4, np.ones((nw - 4, 4, n))])
        f = np.zeros(nw)
        f[:4] = [4e4, 5e4, 0.0, 6e4]
        iwheel = np.zeros((kernel_abi.N_WHEEL_I, nw), dtype=np.int64)
        iwheel[kernel_abi.IW_DOF] = np.arange(nw) % 4 + 6
        rail = np.tile(ustar * 0.9, (3, 1))
        veh = np.tile(qstar * 0.9, (3, 1))
        kernels.correct(
            par,
            N,
            cols,
            f,
            ustar,
            qstar.copy(),  # (overwritten: the vehicle's new displacements)
            vmat,
            iwheel,
            *rail,
            *veh,
            np.empty((nw, 4)),
            np.empty(n),
            np.zeros((n, 7)),
            np.zeros((nw, 4), dtype=np.int64),
            np.empty(n),
            np.full((2, n), -1, dtype=np.int64),  # column supports (trains on discrete track)
            np.empty(0),  # no predictors written (p_pad, c_pad)
            np.empty(0),
        )
        results.append((rail, veh))
    assert np.array_equal(results[0][0], results[1][0])
    assert np.array_equal(results[0][1], results[1][1])


def test_contact_residual_is_nan_when_a_force_is_not_finite():
    G = np.eye(4) * 1e-9
    g = np.empty(4)
    dstar = np.full(4, 1e-4)
    for bad in (np.nan, np.inf):
        f = np.array([1e4, bad, 1e4, 1e4])
        assert np.isnan(contact._residual(f, dstar, G, 1e11, np.empty(4), g))
    # a NaN penetration must not pass for converged (NaN > tol is False)
    f = np.full(4, 1e4)
    scratch = [np.empty(4) for _ in range(7)]
    it, res = contact.solve_contact(
        f, np.full(4, np.nan), G, 1e11, 1e-3, 50, *scratch, np.empty((4, 4)), np.empty((4, 4))
    )
    assert np.isnan(res)


def test_ahead_of_time_kernels_equal_jit_bitwise(cfg, monkeypatch):
    k = backend.load_kernels()
    if os.environ.get("CI") == "true" and os.environ.get("HSRDYNA_KERNEL", "auto") != "jit":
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


def test_cache_folder_is_the_user_cache_unless_overridden(monkeypatch, tmp_path):
    import platformdirs

    monkeypatch.delenv("HSRDYNA_CACHE_DIR", raising=False)
    assert backend.cache_dir() == Path(platformdirs.user_cache_dir("hsrdyna", appauthor=False))
    assert Path(backend.__file__).parent not in backend.aot_path().parents
    monkeypatch.setenv("HSRDYNA_CACHE_DIR", str(tmp_path))
    assert backend.aot_path().parent == tmp_path


def test_jit_cache_is_keyed_by_the_build_tag(monkeypatch, tmp_path):
    """numba's JIT cache goes to a folder of the cache folder named for the build tag (a
    changed kernel file gets a fresh one: numba itself checks a cached function against its
    own file only), unless NUMBA_CACHE_DIR says otherwise."""
    monkeypatch.setenv("HSRDYNA_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    tag = backend.aot_path().name.split("-")[1].split(".")[0]
    assert backend.jit_cache_dir() == tmp_path / f"jit-{tag}"
    import numba.core.config

    monkeypatch.setattr(numba.core.config, "CACHE_DIR", numba.core.config.CACHE_DIR)
    backend.use_keyed_jit_cache()
    assert os.environ["NUMBA_CACHE_DIR"] == str(tmp_path / f"jit-{tag}")
    assert numba.core.config.CACHE_DIR == str(tmp_path / f"jit-{tag}")  # numba is imported
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "mine"))
    backend.use_keyed_jit_cache()
    assert os.environ["NUMBA_CACHE_DIR"] == str(tmp_path / "mine")


def test_failed_build_says_why_in_one_line(monkeypatch, tmp_path):
    # the build subprocess fails (a kind of kernel that does not exist) and says why
    with pytest.raises(backend.KernelBuildError) as err:
        backend.build_aot(tmp_path / "cache" / "k.so", "no_such_kernel")
    msg = str(err.value)
    assert "\n" not in msg and "no_such_kernel" in msg
    assert "JIT" in backend._fallback_message(err.value)


def test_build_without_setuptools_names_it(monkeypatch, tmp_path):
    # a fresh Python >= 3.12 venv has no setuptools, which numba.pycc imports
    shadow = tmp_path / "shadow"
    shadow.mkdir()
    (shadow / "setuptools.py").write_text("raise ImportError('no setuptools here')\n")
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(shadow), *sys.path]))
    with pytest.raises(backend.KernelBuildError, match="setuptools"):
        backend.build_aot(tmp_path / "cache" / "k.so")
