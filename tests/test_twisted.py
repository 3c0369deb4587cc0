"""The two-chain (twisted) banded solve of a train on discrete track (hsrdyna.solver.twisted,
hsrdyna.kernels.twisted): the same solution as a one-sided Cholesky solve to round-off, and a
whole run that differs from the one-sided factor's by round-off only.

Independent references: scipy's ``solveh_banded`` (LAPACK) for the solve; for a run, the same
kernel with the one-sided factor (the form every case had before), on the same packed case.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import solveh_banded

import hsrdyna
from hsrdyna.kernels import abi
from hsrdyna.kernels import columns as kcol
from hsrdyna.kernels import contact as kc
from hsrdyna.kernels import twisted as kt
from hsrdyna.kernels.banded import band_solve
from hsrdyna.model.build import build_model
from hsrdyna.model.limits import UnresolvedInputWarning
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import pack_case
from hsrdyna.solver.state import rest_state
from hsrdyna.solver.twisted import TWIST_EXTRA, twisted_factor, twisted_solve

ROOT = Path(__file__).resolve().parents[1]
ICE3 = ROOT / "config" / "examples" / "ice3_pass.yaml"


def _random_spd(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    ab = rng.normal(size=(6, n)) * 0.3
    ab[5] = 4.0 + rng.random(n)  # diagonally dominant: SPD
    for d in range(1, 6):
        ab[5 - d, :d] = 0.0
    return ab


def _train(cars: int = 2, length: float = 10.0):
    over = {
        "train.cars": cars,
        "irregularity.random.length": length,
        "output.observation_points": [25.0],
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnresolvedInputWarning)
        return build_model(hsrdyna.load_config(ICE3, overrides=over), 300.0)


@pytest.mark.parametrize("n", [20, 21, 22, 57, 400])
def test_twisted_solve_matches_lapack(n):
    ab = _random_spd(n, n)
    b = np.random.default_rng(7).standard_normal(n)
    ref = solveh_banded(ab, b)
    tw = twisted_factor(ab)
    assert tw.shape == (n + TWIST_EXTRA, 12)
    x = np.empty(n)
    kt.twisted_solve5(tw, b, x)
    scale = np.max(np.abs(ref))
    assert np.max(np.abs(x - ref)) < 1e-14 * scale
    assert np.max(np.abs(twisted_solve(tw, b) - ref)) < 1e-14 * scale  # the numpy form
    y = b.copy()
    band_solve(tw, y, y)  # the dispatch, in place
    assert np.array_equal(y, x)


def test_twisted_solve_of_the_track_matrix():
    """The packed train's own matrix (rail, pads, sleepers, ballast: entries over 12 orders of
    magnitude), against LAPACK."""
    model = _train()
    pk = pack_case(model, rest_state(model, static_equilibrium(model)))
    assert pk.fac.shape[1] == 12  # a train on discrete track gets the twisted factor
    tr = model.track
    ab = tr.K + pk.a[0] * tr.M + pk.a[1] * tr.C
    n = ab.shape[1]
    b = np.random.default_rng(3).standard_normal(n) * 1e5
    ref = solveh_banded(ab, b)
    x = np.empty(n)
    kt.twisted_solve5(pk.fac, b, x)
    assert np.max(np.abs(x - ref)) < 1e-13 * np.max(np.abs(ref))


def test_twisted_factor_refuses_other_bandwidths():
    with pytest.raises(ValueError, match="half-bandwidth 3"):
        twisted_factor(np.ones((4, 50)))
    with pytest.raises(ValueError, match="12 rows"):
        twisted_factor(_random_spd(12, 0))


def test_run_differs_from_the_one_sided_solve_by_round_off():
    """A three-car train over 40 m on discrete track, integrated with the twisted factor and
    with the one-sided one: contact forces within 1e-9 P0 (issue 24's bound), the rail within
    1e-9 of its largest displacement."""
    model = _train(cars=3, length=40.0)
    a, b = (integrate(model, twisted=twisted) for twisted in (True, False))
    P0 = model.vehicle.static_wheel_load
    assert np.max(np.abs(a.contact_force - b.contact_force)) < 1e-9 * P0
    ra, rb = a.rail_displacement_at_wheel, b.rail_displacement_at_wheel
    assert np.max(np.abs(ra - rb)) < 1e-9 * np.max(np.abs(rb))
    assert not np.array_equal(a.contact_force, b.contact_force)  # the two solves did differ


def test_fixed_mesh_train_differs_from_the_one_sided_solve_by_round_off():
    """A train on a long fixed mesh (solver.mode fixed: no column store, the columns solved
    anew at every element change) takes the same paths: the column supports follow the
    element (a stale support once gave forces 5 P0 off)."""
    over = {
        "train.cars": 2,
        "irregularity.random.length": 10.0,
        "output.observation_points": [25.0],
        "solver.mode": "fixed",
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnresolvedInputWarning)
        model = build_model(hsrdyna.load_config(ICE3, overrides=over), 300.0)
    a, b = (integrate(model, twisted=twisted) for twisted in (True, False))
    P0 = model.vehicle.static_wheel_load
    assert np.max(np.abs(a.contact_force - b.contact_force)) < 1e-9 * P0


@pytest.fixture(scope="module")
def running_train():
    """A two-car train on discrete track after 600 kernel steps: its column store filled."""
    from hsrdyna.kernels import loader
    from hsrdyna.solver.chunks import irregularity_chunk

    model = _train()
    pk = pack_case(model, rest_state(model, static_equilibrium(model)))
    pk.ictl[abi.I_N_STEPS] = 600
    pk.ictl[abi.I_STEP0] = 0
    eta = irregularity_chunk(model, 0, 600, pk.x0)
    status = loader.load_kernels().advance(
        *(pk.ictl, pk.par, pk.offsets, pk.rail_dof, pk.carry, pk.bands, pk.fac, pk.vmat),
        *(pk.vload, eta, pk.rail, pk.veh, pk.wheel, pk.iwheel, pk.cols, pk.out, pk.points),
        pk.obs,
    )
    assert status == abi.OK
    return model, pk


def test_column_supports_hold_every_entry_above_the_threshold(running_train):
    """Outside its support every entry of a cached column is at most COLUMN_SUPPORT of its
    peak, and the supports are short (the inverse decays): the correction summed over them
    equals the full sum to 1e-18 of its largest value."""
    _, pk = running_train
    nw, ncol, n = pk.cols.shape
    supp = np.full((2, pk.offsets.shape[0]), -1, dtype=np.int64)  # by element
    kcol.column_supports(pk.iwheel, pk.cols, supp)
    rng = np.random.default_rng(5)
    full = np.zeros(n)
    cut = np.zeros(n)
    for j in range(nw):
        s = pk.iwheel[abi.IW_SLOT, j]
        lo, hi = supp[:, pk.iwheel[abi.IW_COLS, j]]
        assert 0 < hi - lo < n // 4  # about 12 m of a 60 m window
        for c in range(4):
            col = pk.cols[j, 4 * s + c]
            outside = np.r_[col[:lo], col[hi:]]
            assert np.all(np.abs(outside) <= kcol.COLUMN_SUPPORT * np.max(np.abs(col)))
            w = rng.standard_normal() * 1e5
            full += w * col
            cut[lo:hi] += w * col[lo:hi]
    assert np.max(np.abs(cut - full)) <= 1e-18 * np.max(np.abs(full))


def test_an_elements_columns_are_a_function_of_the_element_alone(running_train):
    """The supports are kept per element (kernels.columns), whichever wheel meets it: that
    holds because a wheel's cached columns of element e are exactly the solve of the unit
    loads at e's DOFs, the same for any wheel (each stored set, solved anew, bitwise)."""
    _, pk = running_train
    nw = pk.cols.shape[0]
    checked = 0
    for j in range(nw):
        for s in range(pk.iwheel.shape[0] - abi.N_WHEEL_I):
            e = pk.iwheel[abi.N_WHEEL_I + s, j]
            if e < 0:
                continue
            dofs = np.empty((1, 4), dtype=np.int64)
            kc.element_dofs(pk.rail_dof, e, dofs, 0)
            for c in range(4):
                col = np.zeros(pk.cols.shape[2])
                col[dofs[0, c]] = 1.0
                band_solve(pk.fac, col, col)
                assert np.array_equal(col, pk.cols[j, 4 * s + c])
                checked += 1
    assert checked > 8 * nw


def test_far_pairs_drop_only_negligible_coupling(running_train):
    """The train's flexibility with far pairs dropped (kernels.contact.flexibility) against the
    full sum over every pair (numpy): what is dropped is below 1e-25 of the largest entry,
    some pairs (the other car's far bogie) were dropped, and the rest agrees to round-off."""
    _, pk = running_train
    nw = pk.cols.shape[0]
    N = np.empty((nw, 4))
    dofs = np.empty((nw, 4), dtype=np.int64)
    ok = kc.locate_contacts(
        pk.par,
        pk.par[abi.P_SPEED] * 600 * pk.par[abi.P_DT],
        0.0,
        pk.par[abi.P_ORIGIN] + pk.offsets,
        pk.rail_dof,
        pk.fac,
        pk.wheel,
        pk.iwheel,
        N,
        dofs,
        pk.cols,
    )
    assert ok
    G = np.empty((nw, nw))
    kc.flexibility(N, dofs, pk.cols, pk.vmat, pk.iwheel, G)
    full = np.empty((nw, nw))
    far = 0
    for i in range(nw):
        for j in range(nw):
            sj = 4 * pk.iwheel[abi.IW_SLOT, j]
            cols_j = pk.cols[j, sj : sj + 4][:, dofs[i]]  # (cc, c)
            full[i, j] = N[i] @ cols_j.T @ N[j]
            if pk.iwheel[abi.IW_CAR, i] == pk.iwheel[abi.IW_CAR, j]:
                full[i, j] += pk.vmat[
                    2, pk.iwheel[abi.IW_CAR, i], pk.iwheel[abi.IW_DOF, i], pk.iwheel[abi.IW_DOF, j]
                ]
            far += i < j and G[i, j] == 0.0 and full[i, j] != 0.0
    assert far > 0
    full = 0.5 * (full + full.T)
    big = np.max(np.abs(full))
    dropped = (G == 0.0) & (full != 0.0)
    assert np.max(np.abs(full[dropped])) <= 1e-25 * big  # what the far pairs leave out
    assert np.max(np.abs(G - full)) <= 1e-14 * big  # the rest: round-off of the sum order


@pytest.mark.slow
def test_a_train_on_discrete_random_track_is_the_same_with_the_jit_kernel(monkeypatch):
    """The ahead-of-time kernel and numba's JIT of the same sources give a train on discrete
    random track bit for bit: the two-chain solve, the column supports, the far pairs, the
    trains' Newton and the compiled random profile (kernels.loader: the fallback's result)."""
    from hsrdyna.kernels import loader
    from hsrdyna.kernels import profile as kprofile
    from hsrdyna.kernels import step as kstep
    from hsrdyna.solver import chunks

    if loader.load_kernels().kind != "aot":
        pytest.skip("the ahead-of-time build is not available on this machine")
    model = _train(cars=2, length=40.0)
    aot = integrate(model)
    jit = loader.Kernels(kstep.advance, kstep.reinject, "jit", kprofile.hermite_profile)
    monkeypatch.setattr(loader, "load_kernels", lambda: jit)
    monkeypatch.setattr(chunks, "load_kernels", lambda: jit)
    ref = integrate(_train(cars=2, length=40.0))
    assert aot.n_steps > 5000 and aot.reinjections > 10
    for name in ("contact_force", "wheel_displacement", "rail_displacement_at_wheel"):
        assert np.array_equal(getattr(aot, name), getattr(ref, name)), name
    assert np.array_equal(aot.final.u, ref.final.u)
