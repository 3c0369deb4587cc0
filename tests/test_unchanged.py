"""Results unchanged: every number of a sample of case files, and of the steady state, is what
the solver gave before (tests/_checksums.py has the sample, the fingerprint and the bounds).

The sample covers the base case, the 8 corners of the default grid, the fixed long-mesh mode
and the frequency-domain steady state. It is simulated once per test session and checked in two
layers:

* **bitwise** (``*_bitwise_unchanged``): the sha256 digest of every number, against the digests
  recorded for *this machine's fingerprint* in tests/data/checksums.json (CPU model, LLVM host
  CPU, numpy/scipy/numba/llvmlite versions, BLAS and its core type: another CPU or library
  build changes the last bits). On a machine with no recorded set these tests are skipped with
  the reason "no recorded checksums for this machine (fingerprint ...): values compared within
  round-off only".
* **values** (``*_values_unchanged``, on every machine): against tests/data/reference_values.npz
  (recorded from commit cda9e19), contact forces within max(1e-9 x P0, a case's measured bound),
  P0 the static wheel load (46.7 kN for the default vehicle), DAFs within max(1e-9 relative,
  the measured bound), wheel displacements likewise (1e-9 x their largest magnitude). The
  measured bound is 10 x the largest difference between the results with the 7 OpenBLAS core
  types (_checksums.case_bounds says why the round-off is that large: the contact forces are
  converged to the Newton tolerance, 1e-10 x P0, and contact loss amplifies it); it is 1.2e-7
  to 2.0e-7 x P0 for the cases where every wheel keeps contact and up to 3.9e-4 x P0 for the
  worst one that loses it. A 1e-6 relative change of the foundation stiffness is caught
  (``test_the_value_comparison_catches_a_foundation_stiffness_change``).

To record this machine's digests, on **unchanged** code (a clean checkout of a commit whose
results are the recorded ones, e.g. ``git worktree add /tmp/base <commit>`` and
``PYTHONPATH=/tmp/base/src``; the values layer must pass there first)::

    python3 tests/_checksums.py --fingerprint   # this machine's fingerprint
    python3 tests/_checksums.py --record        # add its digests to tests/data/checksums.json

A change that is meant to change results must say so in its issue and, in the same commit,
re-record the reference values (``python3 tests/_checksums.py --record-values``) and the digests
of every machine it can (other machines' sets are then stale and must be removed).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
import _checksums  # noqa: E402

KEY, RECORDED = _checksums.checksums_for_this_machine()
REFERENCE = _checksums.load_values()
NO_SET = (
    f"no recorded checksums for this machine (fingerprint {KEY}): values compared within "
    "round-off only"
)
CASES = [_checksums.case_key(*s) for s in _checksums.SAMPLE]
STEADY = [_checksums.steady_key(*s) for s in _checksums.STEADY]


@pytest.fixture(scope="module")
def now() -> tuple[dict, dict]:
    # one simulation of the sample for both layers: (digests, values)
    return _checksums.compute(values=True)


def _recorded() -> dict:
    if RECORDED is None:
        pytest.skip(NO_SET)
    return RECORDED


def _case_out_of_bounds(new: dict, key: str) -> dict:
    ref = REFERENCE["cases"][key]
    return _checksums.compare_values(new, ref, _checksums.case_bounds(ref))


@pytest.mark.parametrize("case", CASES)
def test_case_file_numbers_are_bitwise_unchanged(now, case):
    old, new = _recorded()["cases"][case], now[0]["cases"][case]
    changed = sorted(k for k in old if new.get(k) != old[k])
    assert not changed, f"{case}: changed or missing: {changed}"


@pytest.mark.parametrize("case", STEADY)
def test_steady_state_numbers_are_bitwise_unchanged(now, case):
    assert now[0]["steady"][case] == _recorded()["steady"][case]


@pytest.mark.parametrize("case", CASES)
def test_case_file_values_are_unchanged(now, case):
    bad = _case_out_of_bounds(now[1]["cases"][case], case)
    assert not bad, f"{case}: out of the round-off bound (max |difference| / bound): {bad}"


@pytest.mark.parametrize("case", STEADY)
def test_steady_state_values_are_unchanged(now, case):
    ref = REFERENCE["steady"][case]
    p0 = float(np.max(REFERENCE["cases"][CASES[0]]["static_wheel_load"]))
    bad = _checksums.compare_values(now[1]["steady"][case], ref, _checksums.steady_bounds(ref, p0))
    assert not bad, f"{case}: out of the round-off bound (max |difference| / bound): {bad}"


def test_the_value_comparison_catches_a_foundation_stiffness_change():
    # the base case with k x (1 + 1e-6): the same code, a perturbed input; the comparison must
    # see it in the contact force, the wheel displacement and the DAF (measured: 7.2, 6.7 and
    # 12.6 times their bounds)
    import hsrdyna

    v, lam, a, mode = _checksums.SAMPLE[0]
    cfg = hsrdyna.load_config(overrides={"solver.mode": mode})
    k = cfg.track.foundation.stiffness
    cfg = hsrdyna.load_config(
        overrides={"solver.mode": mode, "track.foundation.stiffness": k * (1.0 + 1e-6)}
    )
    ds = hsrdyna.simulate(cfg, speed_kmh=v, wavelength_m=lam, amplitude_mm=a, progress=False)
    bad = _case_out_of_bounds(_checksums.case_values(ds), CASES[0])
    assert {"contact_force", "wheel_displacement", "daf"} <= set(bad), bad
    assert min(bad.values()) > 3.0, bad


def test_study_batches_give_the_recorded_numbers(tmp_path):
    # the study's path: the cases of one speed in one batched kernel call (hsrdyna.batch),
    # written by the study runner; every number within round-off of the reference values and,
    # on a machine with recorded digests, bitwise the recorded one-at-a-time result
    import xarray as xr

    import hsrdyna
    from hsrdyna import study
    from hsrdyna.study.cases import Case

    sample = [(v, lam, a) for v, lam, a, mode in _checksums.SAMPLE if mode == "window"]
    cases = [Case(v, lam, a) for v, lam, a in sample]
    paths = [tmp_path / f"{i}.nc" for i in range(len(cases))]
    study.run_cases(hsrdyna.load_config(), cases, paths)
    for (v, lam, a), path in zip(sample, paths, strict=True):
        key = _checksums.case_key(v, lam, a, "window")
        with xr.open_dataset(path) as ds:
            ds = ds.load()
        bad = _case_out_of_bounds(_checksums.case_values(ds), key)
        assert not bad, f"{key}: out of the round-off bound: {bad}"
        if RECORDED is not None:
            old, new = RECORDED["cases"][key], _checksums.case_digests(ds)
            changed = sorted(k for k in old if new.get(k) != old[k])
            assert not changed, f"{key}: changed or missing: {changed}"
    if RECORDED is None:
        pytest.skip(f"bitwise part: {NO_SET}")
