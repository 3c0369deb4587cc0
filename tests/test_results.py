"""Case files follow CF-1.10: the IOOS compliance-checker on a short case, and the round trip.

The case is the tiny workflow case (tests/data/tiny.yaml: a 2 m rough zone, dt = 2e-4 s), so
that it runs in about a second once the kernel is built.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import hsrdyna
from hsrdyna.outputs.dataset import CONTACT_LOSS_FLAGS, write_netcdf

TINY = Path(__file__).parent / "data" / "tiny.yaml"

#: The one message the checker still gives, and why it is accepted (docs/model.md §6):
#: ``time`` is model time since the start of the run (units "s"). CF's standard_name "time"
#: would require units "seconds since <a date>", a calendar instant the model does not have
#: (and xarray would decode the values into dates). The checker asks for the standard name
#: because the dimension is called ``time``; renaming it would break every reader.
ACCEPTED = {"Coordinate variable 'time' should have standard_name='time', found: 'None'"}


@pytest.fixture(scope="module")
def case(tmp_path_factory) -> tuple[xr.Dataset, Path]:
    cfg = hsrdyna.load_config(TINY)
    ds = hsrdyna.simulate(cfg, speed_kmh=200.0, wavelength_m=1.0, amplitude_mm=0.5, progress=False)
    path = write_netcdf(ds, tmp_path_factory.mktemp("case") / "case.nc")
    return ds, path


def checker_messages(path: Path, out: Path) -> set[str]:
    """Every message of the IOOS compliance-checker (cf:1.10) on ``path``, any priority."""
    runner = pytest.importorskip("compliance_checker.runner", reason="dev extra")
    runner.CheckSuite().load_all_available_checkers()
    runner.ComplianceChecker.run_checker(
        str(path), ["cf:1.10"], 0, "normal", output_filename=str(out), output_format="json"
    )
    report = json.loads(out.read_text())["cf:1.10"]
    return {
        msg
        for level in ("high_priorities", "medium_priorities", "low_priorities")
        for item in report[level]
        for msg in item["msgs"]
    }


def test_case_file_passes_cf_checker_but_the_accepted_message(case, tmp_path):
    _, path = case
    messages = checker_messages(path, tmp_path / "report.json")
    assert messages == ACCEPTED, sorted(messages - ACCEPTED)


def test_checker_would_catch_a_fill_value_on_a_coordinate(case, tmp_path):
    ds, _ = case
    bad = tmp_path / "bad.nc"
    ds.to_netcdf(bad, encoding={"x_rel": {"_FillValue": np.nan}})
    messages = checker_messages(bad, tmp_path / "report.json")
    assert "The coordinate variable 'x_rel' must not have the _FillValue attribute." in messages


def test_case_file_reads_back_with_the_same_values_and_dtypes(case):
    ds, path = case
    with xr.open_dataset(path) as back:
        for name in ds.variables:
            assert back[name].dtype == ds[name].dtype, name
            assert np.array_equal(back[name].values, ds[name].values, equal_nan=True), name
        for name in ds.coords:
            assert "_FillValue" not in back[name].encoding, name
        assert back.attrs["hertz_constant_N_per_m1_5"] == ds.attrs["hertz_constant_N_per_m1_5"]


def test_contact_loss_is_a_cf_flag_variable(case):
    ds, path = case
    with xr.open_dataset(path) as back:
        flag = back["contact_loss"]
        assert flag.dtype == np.int8 and "dtype" not in flag.attrs
        assert list(flag.attrs["flag_values"]) == [0, 1]
        assert flag.attrs["flag_meanings"].split() == list(CONTACT_LOSS_FLAGS)
        lost = ds["min_contact_force"].values <= 0.0
        assert np.array_equal(flag.values.astype(bool), lost)


def test_attribute_names_are_valid_cf_names(case):
    ds, _ = case
    valid = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
    names = list(ds.attrs) + [a for v in ds.variables.values() for a in v.attrs]
    assert [n for n in names if not valid.match(n)] == []


def test_history_names_the_case_and_no_date(case):
    ds, _ = case
    history = ds.attrs["history"]
    assert history.startswith(f"hsrdyna {hsrdyna.__version__}: hsrdyna.simulate(")
    assert "speed_kmh=200.0" in history and "amplitude_mm=0.5" in history
    assert not re.search(r"\d{4}-\d{2}-\d{2}", history)  # reruns stay bitwise identical


def test_time_is_model_time_in_seconds(case):
    ds, _ = case
    assert ds["time"].attrs == {"units": "s", "long_name": "time since the start of the run"}
    assert ds["time"].dtype == np.float64 and float(ds["time"][0]) == 0.0


def test_train_case_with_observation_points_passes_cf_checker(tmp_path):
    cfg = hsrdyna.load_config(
        TINY, overrides={"train.cars": 2, "output.observation_points": [20.0, 30.0]}
    )
    ds = hsrdyna.simulate(cfg, speed_kmh=200.0, wavelength_m=1.0, amplitude_mm=0.5, progress=False)
    path = write_netcdf(ds, tmp_path / "train.nc")
    messages = checker_messages(path, tmp_path / "report.json")
    assert messages == ACCEPTED, sorted(messages - ACCEPTED)
    back = xr.open_dataset(path)
    assert back.ground_force.attrs["units"] == "N" and back.sizes["wheel"] == 8
    back.close()
