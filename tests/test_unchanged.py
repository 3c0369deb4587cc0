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
