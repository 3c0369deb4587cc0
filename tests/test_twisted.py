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


def test_fused_twisted_correction_is_solve_then_update_bitwise():
    model = _train()
    pk = pack_case(model, rest_state(model, static_equilibrium(model)))
    fac, par = pk.fac, pk.par
    n = pk.rail.shape[1]
    rng = np.random.default_rng(2)
    b = np.zeros(n)
    b[rng.integers(0, n, 40)] = rng.standard_normal(40)
    ustar, u, v, a = (rng.standard_normal(n) * s for s in (1e-3, 1e-3, 1e-2, 1.0))
    x = np.empty(n)
    kt.twisted_solve5(fac, b, x)
    dt, gamma, a0, a2, a3 = par[abi.P_DT], par[abi.P_GAMMA], *par[[abi.P_A0, 4, 5]]
    unew = ustar - x
    anew = a0 * (unew - u) - a2 * v - a3 * a
    vnew = v + dt * ((1.0 - gamma) * a + gamma * anew)
    u2, v2, a2_ = u.copy(), v.copy(), a.copy()
    kt.correct_twisted5(par, fac, b, ustar, u2, v2, a2_, np.empty(n))
    assert np.array_equal(u2, unew) and np.array_equal(v2, vnew) and np.array_equal(a2_, anew)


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
