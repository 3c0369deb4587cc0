"""The direct NetCDF writer (hsrdyna.outputs.ncfile) writes what xarray's writer writes.

Every variable (order, dimensions, dtype, bytes of the values, storage: contiguous and
uncompressed), every attribute (value and on-disk type, the ``coordinates`` and ``_FillValue``
attributes xarray derives) and every global attribute of a tiny case is compared with the file
``Dataset.to_netcdf(engine="netcdf4")`` writes, and the file reads back identical.
"""

from __future__ import annotations

from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr

import hsrdyna
from hsrdyna.outputs.dataset import write_netcdf
from hsrdyna.outputs.ncfile import fast_path_reason, write_dataset

TINY = Path(__file__).parent / "data" / "tiny.yaml"


@pytest.fixture(scope="module")
def case() -> xr.Dataset:
    cfg = hsrdyna.load_config(TINY)
    return hsrdyna.simulate(
        cfg, speed_kmh=200.0, wavelength_m=1.0, amplitude_mm=0.5, progress=False
    )


def _xarray_file(ds: xr.Dataset, path: Path) -> Path:
    """The file as xarray writes it (write_netcdf before hsrdyna.outputs.ncfile)."""
    encoding = {n: {"_FillValue": None} for n in ds.coords if ds.variables[n].dtype.kind == "f"}
    ds.to_netcdf(path, engine="netcdf4", encoding=encoding)
    return path


def _attrs(obj) -> dict:
    """Attributes with their on-disk type (netCDF4 reports NC_CHAR text as str)."""
    out = {}
    for key in obj.ncattrs():
        value = obj.getncattr(key)
        out[key] = (type(value).__name__, np.asarray(value).dtype.str, np.asarray(value).tobytes())
    return out


def _describe(path: Path) -> dict:
    with netCDF4.Dataset(path) as nc:
        return {
            "format": nc.data_model,
            "dims": {d: len(v) for d, v in nc.dimensions.items()},
            "global": _attrs(nc),
            "variables": [
                (
                    name,
                    var.dimensions,
                    var.dtype.str,
                    var.chunking(),
                    var.filters(),
                    _attrs(var),
                    np.asarray(var[...].data if np.ma.isMA(var[...]) else var[...]).tobytes(),
                )
                for name, var in nc.variables.items()
            ],
        }


def test_case_file_is_what_xarray_writes(case, tmp_path):
    assert fast_path_reason(case) is None
    new = write_netcdf(case, tmp_path / "new.nc")
    old = _xarray_file(case, tmp_path / "old.nc")
    a, b = _describe(old), _describe(new)
    assert [v[0] for v in a["variables"]] == [v[0] for v in b["variables"]]
    for va, vb in zip(a["variables"], b["variables"], strict=True):
        assert va == vb, va[0]
    assert a["global"] == b["global"]
    assert a == b


def test_case_file_round_trip(case, tmp_path):
    path = write_netcdf(case, tmp_path / "case.nc")
    with xr.open_dataset(path) as back:
        xr.testing.assert_identical(back.load(), case)
        assert back["contact_force"].attrs["units"] == "N"
        assert back.attrs["config"] == case.attrs["config"]
        assert back.attrs["hsrdyna_version"] == hsrdyna.__version__
    with netCDF4.Dataset(path) as nc:
        assert "_FillValue" not in nc["time"].ncattrs()  # CF: none on coordinates
        assert np.isnan(nc["contact_force"].getncattr("_FillValue"))
        assert nc["contact_force"].getncattr("coordinates") == "wheel_car wheel_offset"
        assert nc["contact_force"].chunking() == "contiguous"


def test_what_the_direct_writer_leaves_to_xarray(case, tmp_path):
    compressed = case.copy()
    compressed["daf"].encoding["zlib"] = True
    assert "encoding" in fast_path_reason(compressed)
    text = case.assign(label=("wheel", np.array(["a", "b", "c", "d"])))
    assert "dtype" in fast_path_reason(text)
    loose = case.assign_coords(extra=("x_extra", np.arange(3.0)))
    assert "coordinate no variable names" in fast_path_reason(loose)
    # those are written by xarray, and read back the same
    for k, ds in enumerate((compressed, text, loose)):
        path = tmp_path / f"other{k}.nc"
        write_dataset(ds, path)
        with xr.open_dataset(path) as back:
            xr.testing.assert_identical(back.load(), ds)


def test_study_path_writes_the_same_file_without_xarray(tmp_path):
    """write_case (the study's solver jobs: no Dataset built) writes write_netcdf's file."""
    from hsrdyna.model.build import build_model
    from hsrdyna.outputs.dataset import to_dataset, write_case
    from hsrdyna.solver.batch import integrate_batch

    cfg = hsrdyna.load_config(TINY)
    for variables in (None, ("contact_force",)):
        c = cfg.replace({"output.variables": variables}) if variables else cfg
        model = build_model(c, speed_kmh=300.0, wavelength_m=0.5, amplitude_mm=1.0)
        (run,) = integrate_batch([model])
        ds = to_dataset(model, run)
        daf = write_case(model, run, tmp_path / "direct.nc")
        old = _xarray_file(ds, tmp_path / f"old{len(variables or ())}.nc")
        assert _describe(tmp_path / "direct.nc") == _describe(old)
        assert daf.tobytes() == ds["daf"].values.tobytes()


def test_study_path_other_irregularity_kinds_and_fallback(tmp_path):
    """A random track's case (other profile attributes) through write_case is write_netcdf's
    file too; contents with an attribute only xarray encodes go through xarray."""
    from hsrdyna.model.build import build_model
    from hsrdyna.outputs.dataset import case_contents, to_dataset, write_case
    from hsrdyna.outputs.ncfile import contents_reason
    from hsrdyna.solver.batch import integrate_batch

    cfg = hsrdyna.load_config(TINY).replace({"irregularity.kind": "random"})
    model = build_model(cfg, speed_kmh=300.0)
    (run,) = integrate_batch([model])
    ds = to_dataset(model, run)
    write_case(model, run, tmp_path / "direct.nc")
    assert _describe(tmp_path / "direct.nc") == _describe(_xarray_file(ds, tmp_path / "old.nc"))
    contents = case_contents(model, run)
    assert contents_reason(contents) is None
    contents.attrs["flag"] = True
    assert "global attribute" in contents_reason(contents)
