"""Results unchanged: every number of a sample of case files, and of the steady state, is
bitwise what the solver gave before the Part II architecture (checksums in
tests/data/checksums.json, recorded on commit f0afdd6 by tests/_checksums.py).

The sample covers the base case, the 8 corners of the default grid, the fixed long-mesh mode
and the frequency-domain steady state. A change that is meant to change results must say so in
its issue and re-record the checksums in the same commit.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import _checksums  # noqa: E402

RECORDED = json.loads((Path(__file__).parent / "data" / "checksums.json").read_text())


@pytest.fixture(scope="module")
def now() -> dict:
    return _checksums.compute()


@pytest.mark.parametrize("case", sorted(RECORDED["cases"]))
def test_case_file_numbers_are_bitwise_unchanged(now, case):
    old, new = RECORDED["cases"][case], now["cases"][case]
    changed = sorted(k for k in old if new.get(k) != old[k])
    assert not changed, f"{case}: changed or missing: {changed}"


@pytest.mark.parametrize("case", sorted(RECORDED["steady"]))
def test_steady_state_numbers_are_bitwise_unchanged(now, case):
    assert now["steady"][case] == RECORDED["steady"][case]


def test_study_batches_give_the_recorded_numbers(tmp_path):
    # the study's path: the cases of one speed in one batched kernel call (hsrdyna.batch),
    # written by the study runner; every number bitwise the recorded one-at-a-time result
    import xarray as xr

    import hsrdyna
    from hsrdyna import study
    from hsrdyna.study.cases import Case

    sample = [(v, lam, a) for v, lam, a, mode in _checksums.SAMPLE if mode == "window"]
    cases = [Case(v, lam, a) for v, lam, a in sample]
    paths = [tmp_path / f"{i}.nc" for i in range(len(cases))]
    study.run_cases(hsrdyna.load_config(), cases, paths)
    for (v, lam, a), path in zip(sample, paths, strict=True):
        with xr.open_dataset(path) as ds:
            new = _checksums.case_digests(ds.load())
        old = RECORDED["cases"][f"{v:g}_{lam:g}_{a:g}_window"]
        changed = sorted(k for k in old if new.get(k) != old[k])
        assert not changed, f"{v}, {lam}, {a}: changed or missing: {changed}"
