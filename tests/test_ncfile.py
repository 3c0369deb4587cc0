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


def _both_paths(monkeypatch, write, tmp_path: Path) -> tuple[Path, Path]:
    """The file ``write(path)`` writes through netCDF-C's calls directly (hsrdyna.outputs.
    nclib) and through netCDF4-python."""
    from hsrdyna.outputs import nclib

    assert nclib.library() is not None  # the direct calls are what the study uses here
    direct = write(tmp_path / "direct.nc")
    monkeypatch.setattr(nclib, "library", lambda: None)
    via_python = write(tmp_path / "netcdf4.nc")
    monkeypatch.undo()
    return direct, via_python


def test_direct_calls_write_netcdf4_pythons_file_byte_for_byte(monkeypatch, tmp_path):
    """The same netCDF-C calls in the same order: the same bytes, for a study case."""
    from hsrdyna.model.build import build_model
    from hsrdyna.outputs.dataset import write_case
    from hsrdyna.solver.batch import integrate_batch

    model = build_model(
        hsrdyna.load_config(TINY), speed_kmh=300.0, wavelength_m=0.5, amplitude_mm=1
    )
    (run,) = integrate_batch([model])
    direct, via_python = _both_paths(
        monkeypatch, lambda p: (write_case(model, run, p), p)[1], tmp_path
    )
    assert direct.read_bytes() == via_python.read_bytes()
    assert _describe(direct) == _describe(via_python)


def test_direct_calls_attribute_types(monkeypatch, tmp_path):
    """Attributes of every kind netCDF4-python writes its own way: ASCII text (NC_CHAR), other
    text (NC_STRING), an empty text (one NUL), Python and numpy numbers, 1-D arrays; integer
    and float32 variables; the same file both ways, and what xarray writes."""
    from hsrdyna.outputs.ncfile import NcContents, NcVar, contents_reason, write_contents

    attrs = {
        "ascii": "plain text",
        "unicode": "λ = 1 m, 300 km/h → ok",
        "empty": "",
        "int": 7,
        "float": 0.25,
        "i4": np.int32(-3),
        "f4": np.float32(1.5),
        "u1_array": np.array([0, 1], dtype=np.uint8),
        "f8_array": np.array([1.0, 2.5]),
    }
    contents = NcContents(
        data_vars={
            "a": NcVar(("t", "k"), np.arange(6.0).reshape(3, 2), dict(attrs)),
            "b": NcVar(("k",), np.array([1, 2], dtype=np.int16), {"units": "1"}),
            "c": NcVar(("t",), np.linspace(0, 1, 3, dtype=np.float32), {}),
        },
        coords={
            "t": NcVar(("t",), np.arange(3.0), {"units": "s"}),
            "k_label": NcVar(("k",), np.array([10, 20]), {"long_name": "k"}),
        },
        attrs=dict(attrs),
    )
    assert contents_reason(contents) is None
    direct, via_python = _both_paths(
        monkeypatch, lambda p: (write_contents(contents, p), p)[1], tmp_path
    )
    assert direct.read_bytes() == via_python.read_bytes()
    described = _describe(direct)
    assert described == _describe(via_python)
    assert described == _describe(_xarray_file(contents.to_dataset(), tmp_path / "xr.nc"))
    with netCDF4.Dataset(direct) as nc:
        assert nc.getncattr("unicode") == attrs["unicode"]
        assert nc["a"].getncattr("coordinates") == "k_label"
        assert nc["c"].dtype == np.float32 and np.isnan(nc["c"].getncattr("_FillValue"))


def test_direct_calls_leave_to_netcdf4_python_what_they_do_not_encode(monkeypatch, tmp_path):
    """A 0-d or empty variable, or text with a NUL: written by netCDF4-python (the direct
    calls are not made), the file as before."""
    from hsrdyna.outputs import nclib
    from hsrdyna.outputs.ncfile import NcContents, NcVar, write_contents

    def no_direct(*args):
        raise AssertionError("the direct calls were used")

    monkeypatch.setattr(nclib, "write_file", no_direct)
    for k, (var, attrs) in enumerate(
        [
            (NcVar((), np.array(1.0), {}), {}),
            (NcVar(("e",), np.zeros(0), {}), {}),
            (NcVar(("x",), np.ones(2), {"note": "a\x00b"}), {}),
        ]
    ):
        path = tmp_path / f"f{k}.nc"
        write_contents(NcContents({"v": var}, {}, attrs), path)
        with netCDF4.Dataset(path) as nc:
            assert nc["v"].shape == var.data.shape
    # a type netCDF4-python refuses is refused as before
    with pytest.raises(TypeError, match="illegal data type for attribute"):
        write_contents(
            NcContents({"v": NcVar(("x",), np.ones(2), {})}, {}, {"f": np.float16(1)}),
            tmp_path / "f16.nc",
        )


def test_direct_calls_fail_cleanly(monkeypatch, tmp_path):
    """A failed netCDF-C call names itself and the variable; the atomic write leaves no file."""
    from hsrdyna.model.build import build_model
    from hsrdyna.outputs import nclib
    from hsrdyna.outputs.dataset import write_case
    from hsrdyna.solver.batch import integrate_batch

    lib = nclib.library()

    class Failing:
        def __getattr__(self, name):
            return getattr(lib, name)

        @staticmethod
        def nc_put_vara(ncid, varid, start, count, data):
            return -33  # NC_EBADID

    monkeypatch.setattr(nclib, "library", lambda: Failing())
    model = build_model(
        hsrdyna.load_config(TINY), speed_kmh=300.0, wavelength_m=0.5, amplitude_mm=1
    )
    (run,) = integrate_batch([model])
    with pytest.raises(nclib.NcLibError, match=r"nc_put_vara\(contact_force\) failed .*error -33"):
        write_case(model, run, tmp_path / "case.nc")
    assert list(tmp_path.iterdir()) == []
