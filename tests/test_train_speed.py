"""The long train's faster kernel paths are bitwise the old ones, and a run streamed to a sink
holds a bounded number of samples (docs/performance.md, "Large work").

Each fused or cached phase is compared with the phase it replaces, on the arrays of a packed
two-car train on discrete track (or random ones of the same shapes): ``np.array_equal``, not a
tolerance. The reference row-by-row Cholesky is the kernel's former loop, in Python (the same
IEEE operations in the same order: no fused multiply-add, no reassociation).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import hsrdyna
from hsrdyna.kernels import abi
from hsrdyna.kernels import banded as kb
from hsrdyna.kernels import contact as kc
from hsrdyna.model.build import build_model
from hsrdyna.model.limits import UnresolvedInputWarning
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import pack_case, pack_track
from hsrdyna.solver.state import rest_state

ROOT = Path(__file__).resolve().parents[1]
ICE3 = ROOT / "config" / "examples" / "ice3_pass.yaml"


def _train(cars: int = 2, length: float = 10.0):
    over = {
        "train.cars": cars,
        "irregularity.random.length": length,
        "output.observation_points": [25.0],
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnresolvedInputWarning)
        return build_model(hsrdyna.load_config(ICE3, overrides=over), 300.0)


@pytest.fixture(scope="module")
def packed():
    model = _train()
    return model, pack_case(model, rest_state(model, static_equilibrium(model)))


def test_one_pass_predictor_is_the_masked_one_bitwise(packed):
    _, pk = packed
    Md, Cd = pk.bands
    n = Md.shape[1]
    cmask = np.zeros(Md.shape[0], dtype=np.int64)
    kb.nonzero_diagonals(Cd, cmask)
    assert kb.is_band5_pad_mask(Md, cmask)  # the discrete track's pattern
    rng = np.random.default_rng(1)
    p_pad = np.zeros(n + 10)
    c_pad = np.zeros(n + 10)
    p_pad[5:-5] = rng.standard_normal(n)
    c_pad[5:-5] = rng.standard_normal(n)
    old = np.empty(n)
    new = np.empty(n)
    kb.band_predictor_masked(Md, Cd, cmask, p_pad, c_pad, old)
    kb.band_predictor11_sym(Md, Cd, p_pad, c_pad, new)  # one pass, the upper diagonals only
    assert np.array_equal(old, new)
    cmask[0] = 1  # another pattern: not this path
    assert not kb.is_band5_pad_mask(Md, cmask)


def test_fused_correction_is_solve_then_update_bitwise(packed):
    model, pk = packed
    par = pk.par
    fac = pack_track(model.track, pk.a)[1]  # the one-sided factor (a single car's solve)
    n = fac.shape[0]
    rng = np.random.default_rng(2)
    b = np.zeros(n)
    j0 = n // 3
    b[j0 + rng.integers(0, n - j0, 40)] = rng.standard_normal(40)
    ustar, u, v, a = (rng.standard_normal(n) * s for s in (1e-3, 1e-3, 1e-2, 1.0))
    # the former path: band_solve, then the update loop of kernels.step.correct
    x = np.empty(n)
    kb.band_solve(fac, b, x)
    dt, gamma, a0, a2, a3 = par[abi.P_DT], par[abi.P_GAMMA], *par[[abi.P_A0, 4, 5]]
    unew = ustar - x
    anew = a0 * (unew - u) - a2 * v - a3 * a
    vnew = v + dt * ((1.0 - gamma) * a + gamma * anew)
    u2, v2, a2_ = u.copy(), v.copy(), a.copy()
    kb.correct_solve5(par, fac, b, j0, ustar, u2, v2, a2_, np.empty(n))
    assert np.array_equal(u2, unew) and np.array_equal(v2, vnew) and np.array_equal(a2_, anew)


def _cholesky_reference(S, m):
    """The kernel's former row-by-row Cholesky and forward substitution (Python floats)."""
    S = [[float(x) for x in row] for row in S]
    for i in range(m):
        for j in range(i + 1):
            p = [0.0, 0.0, 0.0, 0.0]
            k4 = j - j % 4
            for k in range(0, k4, 4):
                for q in range(4):
                    p[q] += S[i][k + q] * S[j][k + q]
            for k in range(k4, j):
                p[0] += S[i][k] * S[j][k]
            v = S[i][j] - ((p[0] + p[1]) + (p[2] + p[3]))
            if j < i:
                S[i][j] = v / S[j][j]
            elif v > 0.0:
                S[i][i] = math.sqrt(v)
            else:
                return None
    return S


@pytest.mark.parametrize("m", [1, 7, 32])
def test_blocked_cholesky_is_row_by_row_bitwise(m):
    rng = np.random.default_rng(m)
    B = rng.standard_normal((m, m))
    S = B @ B.T + m * np.eye(m)
    S[np.triu_indices(m, 1)] = 0.0  # the kernel reads the lower triangle only
    ref = _cholesky_reference(S, m)
    r = rng.standard_normal(m)
    y = list(r)
    for i in range(m):  # the former forward substitution
        s = y[i]
        for k in range(i):
            s -= ref[i][k] * y[k]
        y[i] = s / ref[i][i]
    got = S.copy()
    assert kc._cholesky_rows(got, m, np.zeros(m))
    assert np.array_equal(np.tril(got), np.tril(np.array(ref)))
    kc._forward_rows(got, r, m)
    assert np.array_equal(r, np.array(y))
    S[m // 2, m // 2] = -1.0  # not positive definite: refused, as before
    assert _cholesky_reference(S, m) is None and not kc._cholesky_rows(S, m, np.zeros(m))


def test_cached_flexibility_is_the_gathered_one_bitwise(packed):
    model, pk = packed
    nw = pk.wheel.shape[1]
    par, iwheel = pk.par.copy(), pk.iwheel.copy()
    nodes = par[abi.P_ORIGIN] + pk.offsets
    N = np.empty((nw, 4))
    dofs = np.empty((nw, 4), dtype=np.int64)
    Q = np.empty((nw, nw, 16))
    qzero = np.empty((nw, nw), dtype=np.int64)
    qkey = np.full((2, nw), -1, dtype=np.int64)
    G0 = np.empty((nw, nw))
    G1 = np.empty((nw, nw))
    cols, wheel = pk.cols.copy(), pk.wheel.copy()
    # the car moves across several elements (wheels change element at different steps)
    for xc in np.linspace(0.0, 0.9, 13):
        assert kc.locate_contacts(
            par, xc, 0.0, nodes, pk.rail_dof, pk.fac, wheel, iwheel, N, dofs, cols
        )
        kc.flexibility(N, dofs, cols, pk.vmat, iwheel, G0)
        kc.flexibility_cached(N, dofs, cols, pk.vmat, iwheel, Q, qzero, qkey, G1)
        assert np.array_equal(G0, G1)
    assert model.train.n_wheels == nw == 8


def _stream(model, chunk_steps):
    parts = []
    sizes = []

    def sink(first, out, obs):
        assert first == sum(sizes)
        sizes.append(out.shape[1])
        parts.append((out.copy(), obs.copy()))

    run = integrate(model, chunk_steps=chunk_steps, sink=sink)
    out = np.concatenate([p[0] for p in parts], axis=1)
    obs = np.concatenate([p[1] for p in parts], axis=0)
    return run, out, obs, sizes


def test_streamed_histories_are_the_held_ones_and_bounded():
    model = _train(length=10.0)
    held = integrate(model, chunk_steps=2000)
    run, out, obs, sizes = _stream(model, 2000)
    assert np.array_equal(out[abi.O_FORCE], held.contact_force)
    assert np.array_equal(out[abi.O_WHEEL], held.wheel_displacement)
    assert np.array_equal(out[abi.O_RAIL], held.rail_displacement_at_wheel)
    assert np.array_equal(out[abi.O_ETA], held.irregularity_at_wheel)
    assert np.array_equal(obs, held.observation)
    assert np.array_equal(run.max_contact_force, held.max_contact_force)
    assert run.contact_force.shape[0] == 0 and run.observation.shape[0] == 0
    # memory flat in length: no call hands on (holds) more than a call's samples
    assert max(sizes) <= 2000 // held.stride + 1 < len(held.time) // 4


def test_history_file_holds_the_streamed_samples(tmp_path):
    netCDF4 = pytest.importorskip("netCDF4")
    from hsrdyna.outputs.stream import CHUNK_CACHE_BYTES, HistoryFile

    model = _train(length=10.0)
    held = integrate(model, chunk_steps=2000)
    nobs = held.observation.shape[1]
    path = tmp_path / "h.nc"
    with HistoryFile(path, held.contact_force.shape[1], nobs, held.stride * model.time_step) as s:
        integrate(model, chunk_steps=2000, sink=s)
        # a small chunk cache: netCDF's default keeps tens of MB of written chunks per variable
        for name in ("time", "contact_force", "observation"):
            assert s._ds[name].get_var_chunk_cache()[0] == CHUNK_CACHE_BYTES
    with netCDF4.Dataset(path) as ds:
        assert s.n == len(held.time)
        assert np.array_equal(ds["contact_force"][:].data, held.contact_force)
        assert np.array_equal(ds["observation"][:].data, held.observation)
        np.testing.assert_allclose(ds["time"][:].data, held.time, rtol=1e-15, atol=0.0)


@pytest.mark.parametrize("m", [9, 32])
def test_profile_cholesky_is_row_by_row_bitwise(m):
    """A banded profile (wheels far apart do not couple): the zeros left of each row's first
    non-zero are set and the dot products start there, with the row-by-row factor's bits."""
    rng = np.random.default_rng(10 + m)
    x = np.cumsum(rng.uniform(0.5, 3.0, m))
    S = np.exp(-np.abs(x[:, None] - x[None, :])) * (np.abs(x[:, None] - x[None, :]) < 6.0)
    S += np.eye(m)
    S[np.triu_indices(m, 1)] = 0.0
    first = np.array([np.flatnonzero(S[i])[0] for i in range(m)], dtype=float)
    assert first.max() > 4  # a profile with zeros to skip
    ref = _cholesky_reference(S, m)
    got = S.copy()
    assert kc._cholesky_rows(got, m, first)
    assert np.array_equal(np.tril(got), np.tril(np.array(ref)))
    kt = rng.uniform(1.0, 2.0, m)
    G = np.tril(S) + np.tril(S, -1).T - np.diag(1.0 / kt)
    g = rng.standard_normal(m)
    dx0 = np.empty(m)
    dx1 = np.empty(m)
    assert kc._solve_spd(kt, G, g, dx0, np.empty((m, m)), np.empty(m), np.zeros(m))
    J = np.empty((m, m))
    kc._solve_dense(np.eye(m) + kt[:, None] * G, g, dx1, J, np.empty(m))
    np.testing.assert_allclose(dx0, dx1, rtol=1e-12, atol=1e-14)


def _backward_reference(L, y, m):
    """The full backward substitution ``Lᵀ x = y``, every term, in order (pure Python)."""
    x = list(y)
    for i in range(m - 1, -1, -1):
        v = x[i]
        for k in range(i + 1, m):
            v -= L[k][i] * x[k]
        x[i] = v / L[i][i]
    return x


@pytest.mark.parametrize("m", [9, 32])
def test_profile_backward_substitution_is_the_full_loop_bitwise(m):
    """The backward substitution over the profile (kernels.newton._backward_rows) leaves out
    the zeros below each column's last non-zero, with the full loop's bits, also where a sum
    is exactly zero (-0.0 minus the zero products of negative unknowns is +0.0)."""
    rng = np.random.default_rng(20 + m)
    x = np.cumsum(rng.uniform(0.5, 3.0, m))
    S = np.exp(-np.abs(x[:, None] - x[None, :])) * (np.abs(x[:, None] - x[None, :]) < 6.0)
    S += np.eye(m)
    S[np.triu_indices(m, 1)] = 0.0
    first = np.array([np.flatnonzero(S[i])[0] for i in range(m)], dtype=float)
    assert kc._cholesky_rows(S, m, first)
    y = rng.standard_normal(m)
    got = y.copy()
    kc._backward_rows(S, got, m, first)
    assert np.array_equal(got, np.array(_backward_reference(S.tolist(), y.tolist(), m)))
    # a zero sum: row 0 couples to nobody below it, its y is -0.0, the unknowns below negative
    L = np.eye(m)
    L[2:, 1] = 0.5
    first = np.array([0.0, 1.0] + [1.0] * (m - 2))
    y = np.array([-0.0, 1.0] + [-1.0] * (m - 2))
    got = y.copy()
    kc._backward_rows(L, got, m, first)
    ref = np.array(_backward_reference(L.tolist(), y.tolist(), m))
    assert np.array_equal(got, ref) and np.signbit(got).tolist() == np.signbit(ref).tolist()
    assert not np.signbit(ref[0])  # the case is there: -0.0 - (+0.0 * -1.0) is +0.0
