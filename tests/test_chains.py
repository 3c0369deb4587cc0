"""The four-chain banded solve of a train on discrete track (hsrdyna.solver.chains,
hsrdyna.kernels.chains): the same solution as a one-sided Cholesky solve to round-off, the
four-lane kernel the same as the numpy form row by row, and a whole run that differs from the
one-sided factor's by round-off only.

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
from hsrdyna.kernels import chains as kch
from hsrdyna.kernels import columns as kcol
from hsrdyna.kernels import contact as kc
from hsrdyna.kernels.banded import band_solve
from hsrdyna.model.build import build_model
from hsrdyna.model.limits import UnresolvedInputWarning
from hsrdyna.solver.chains import (
    CHAIN_COLS,
    CHAIN_MIN_ROWS,
    SPIKE_TOL,
    chain_factor,
    chain_rows,
    chain_solve,
)
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import pack_case
from hsrdyna.solver.state import rest_state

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


@pytest.mark.parametrize("n", [55, 56, 57, 58, 121, 400, 3077])
def test_chain_solve_matches_lapack(n):
    """Every remainder of the block split (n - 15 mod 4: the middle separator's extra rows),
    blocks shorter than the spike and longer: the kernel and the numpy form against LAPACK."""
    ab = _random_spd(n, n)
    b = np.random.default_rng(7).standard_normal(n)
    ref = solveh_banded(ab, b)
    fac = chain_factor(ab)
    assert fac.shape[1] == CHAIN_COLS
    x = np.empty(n)
    kch.chain_solve(fac, b, x)
    scale = np.max(np.abs(ref))
    assert np.max(np.abs(x - ref)) < 1e-14 * scale
    assert np.max(np.abs(chain_solve(fac, b) - ref)) < 1e-14 * scale  # the numpy form
    y = b.copy()
    band_solve(fac, y, y)  # the dispatch, in place
    assert np.array_equal(y, x)


def test_the_lanes_cover_every_row_once():
    """The four blocks and three separators partition the rows, the blocks equally long."""
    for n in range(CHAIN_MIN_ROWS, CHAIN_MIN_ROWS + 8):
        g = chain_rows(n)
        L, r = g["L"], g["r"]
        rows = np.concatenate(
            [
                np.arange(L),  # B0, downwards
                g["s1"] + np.arange(5),
                g["b1"] + np.arange(L),  # B1, downwards
                g["s2"] + np.arange(5 + r),
                g["b2"] - np.arange(L),  # B2, upwards
                g["s3"] + np.arange(5),
                n - 1 - np.arange(L),  # B3, upwards
            ]
        )
        assert np.array_equal(np.sort(rows), np.arange(n)) and 0 <= r < 4


def test_chain_solve_of_the_track_matrix():
    """The packed train's own matrix (rail, pads, sleepers, ballast: entries over 12 orders of
    magnitude), against LAPACK; its spike is cut to a few dozen steps of the block."""
    model = _train()
    pk = pack_case(model, rest_state(model, static_equilibrium(model)))
    assert pk.fac.shape[1] == CHAIN_COLS  # a train on discrete track gets the chain factor
    tr = model.track
    ab = tr.K + pk.a[0] * tr.M + pk.a[1] * tr.C
    n = ab.shape[1]
    L, Lw = int(pk.fac[0, 0]), int(pk.fac[0, 1])
    assert 5 < Lw < L
    b = np.random.default_rng(3).standard_normal(n) * 1e5
    ref = solveh_banded(ab, b)
    x = np.empty(n)
    kch.chain_solve(pk.fac, b, x)
    assert np.max(np.abs(x - ref)) < 1e-13 * np.max(np.abs(ref))


def test_the_spike_is_cut_only_below_its_tolerance():
    """The factor built with the spike's tail (SPIKE_TOL 0: all of it) solves the same system
    to round-off: the tail left out is negligible."""
    model = _train()
    pk = pack_case(model, rest_state(model, static_equilibrium(model)))
    tr = model.track
    ab = tr.K + pk.a[0] * tr.M + pk.a[1] * tr.C
    import hsrdyna.solver.chains as ch

    old = ch.SPIKE_TOL
    try:
        ch.SPIKE_TOL = 0.0
        whole = ch.chain_factor(ab)
    finally:
        ch.SPIKE_TOL = old
    assert int(whole[0, 1]) == int(whole[0, 0]) > int(pk.fac[0, 1])  # the whole block
    b = np.random.default_rng(4).standard_normal(ab.shape[1]) * 1e5
    x, y = np.empty_like(b), np.empty_like(b)
    kch.chain_solve(pk.fac, b, x)
    kch.chain_solve(whole, b, y)
    assert np.max(np.abs(x - y)) < 1e-15 * np.max(np.abs(y))
    assert SPIKE_TOL < 1e-29


def test_chain_factor_refuses_other_bandwidths():
    with pytest.raises(ValueError, match="half-bandwidth 3"):
        chain_factor(np.ones((4, 80)))
    with pytest.raises(ValueError, match="54 rows"):
        chain_factor(_random_spd(54, 0))


def test_run_differs_from_the_one_sided_solve_by_round_off():
    """A three-car train over 40 m on discrete track, integrated with the four-chain factor and
    with the one-sided one: contact forces within 1e-9 P0 (issue 24's bound), the rail within
    1e-9 of its largest displacement."""
    model = _train(cars=3, length=40.0)
    a, b = (integrate(model, chains=chains) for chains in (True, False))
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
    a, b = (integrate(model, chains=chains) for chains in (True, False))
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
    random track bit for bit: the four-lane chain solve (LLVM vector instructions), the column
    supports, the far pairs, the trains' Newton and the compiled random profile
    (kernels.loader: the fallback's result)."""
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
