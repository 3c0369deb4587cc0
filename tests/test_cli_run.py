"""``hsrdyna run``: table, NetCDF output contract, and clean refusals leaving no file."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import hsrdyna
from hsrdyna.cli import main
from hsrdyna.outputs.dataset import write_netcdf

SHORT = ["--set", "irregularity.rough_length=3", "--set", "irregularity.rough_start=12"]
CASE = ["--speed-kmh", "300", "--wavelength-m", "1.5", "--amplitude-mm", "0.5"]


def test_run_writes_a_self_describing_netcdf(tmp_path, capsys):
    out = tmp_path / "case.nc"
    assert main(["run", *CASE, *SHORT, "--output", str(out)]) == 0
    captured = capsys.readouterr()
    text = captured.out
    assert "DAF" in text and "wrote" not in text  # results on stdout, status on stderr
    assert f"wrote {out}" in captured.err
    ds = xr.open_dataset(out, engine="netcdf4")
    for name in (
        "contact_force",
        "wheel_displacement",
        "rail_displacement_at_wheel",
        "irregularity_at_wheel",
        "static_wheel_load",
        "daf",
        "rail_deflection_snapshot",
    ):
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
    assert ds.contact_force.dims == ("time", "wheel") and list(ds.wheel.values) == [1, 2, 3, 4]
    assert ds.time.attrs["units"] == "s" and ds.contact_force.attrs["units"] == "N"
    assert ds.attrs["speed_kmh"] == 300 and ds.attrs["wavelength_m"] == 1.5
    assert ds.attrs["amplitude_mm"] == 0.5 and ds.attrs["hsrdyna_version"] == hsrdyna.__version__
    cfg = hsrdyna.config.loader.config_from_dict(
        hsrdyna.config.yamlio.read_yaml(ds.attrs["config"])
    )
    assert cfg.irregularity.rough_length == 3.0  # the full resolved config travels along
    # the DAF table printed is the file's
    for d in ds.daf.values:
        assert f"{d:7.3f}" in text
    ds.close()


def test_results_are_bitwise_reproducible(tmp_path):
    c = hsrdyna.load_config(overrides={"irregularity.rough_length": 2.0})
    a = hsrdyna.simulate(c, speed_kmh=250, wavelength_m=1.0, amplitude_mm=0.75)
    b = hsrdyna.simulate(c, speed_kmh=250, wavelength_m=1.0, amplitude_mm=0.75)
    write_netcdf(a, tmp_path / "a.nc")
    back = xr.open_dataset(tmp_path / "a.nc", engine="netcdf4")
    for name in a.data_vars:
        assert np.array_equal(a[name].values, b[name].values), name
        assert np.array_equal(a[name].values, back[name].values), name
    back.close()


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["--set", "vehicle.car_body_mas=1"], "unknown config key 'vehicle.car_body_mas'"),
        (["--set", "track.foundation.stiffness=-6e7"], "'track.foundation.stiffness' = -6"),
        (["--set", "vehicle.bogie_mass=heavy"], "'vehicle.bogie_mass' = 'heavy'"),
        (["--set", "solver.time_step=.nan"], "'solver.time_step' = nan: must be a finite"),
        (["--set", "track.rail.youngs_modulus=.inf"], "finite"),
        (["--set", "solver.mode"], "KEY=VALUE"),
    ],
)
def test_bad_config_exits_2_and_writes_nothing(tmp_path, capsys, args, fragment):
    out = tmp_path / "case.nc"
    assert main(["run", *CASE, *args, "--output", str(out)]) == 2
    assert fragment in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("option", "value", "name"),
    [
        ("--speed-kmh", "-200", "--speed-kmh"),
        ("--speed-kmh", "nan", "--speed-kmh"),
        ("--wavelength-m", "0", "--wavelength-m"),
        ("--amplitude-mm", "-0.5", "--amplitude-mm"),
        ("--amplitude-mm", "inf", "--amplitude-mm"),
        ("--speed-kmh", "abc", "--speed-kmh"),
        ("--speed-kmh", "4000", "critical speed"),
    ],
)
def test_bad_case_exits_2_and_writes_nothing(tmp_path, capsys, option, value, name):
    args = dict(zip(CASE[0::2], CASE[1::2], strict=True))
    args[option] = value
    argv = ["run", *[x for kv in args.items() for x in kv], "--output", str(tmp_path / "c.nc")]
    assert main(argv) == 2
    assert name in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_solver_failure_exits_3_and_writes_nothing(tmp_path, capsys):
    argv = [
        "run",
        *CASE,
        *SHORT,
        "--set",
        "solver.max_iterations=1",
        "--set",
        "solver.tolerance=1e-12",
        "--output",
        str(tmp_path / "c.nc"),
    ]
    assert main(argv) == 3
    assert "did not converge at t =" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_failed_write_leaves_no_partial_file(tmp_path, monkeypatch):
    ds = hsrdyna.simulate(
        hsrdyna.load_config(overrides={"irregularity.rough_length": 1.0}),
        speed_kmh=400,
        wavelength_m=1.0,
        amplitude_mm=0.1,
    )

    def boom(self, path, *a, **k):
        with open(path, "wb") as fh:
            fh.write(b"partial")
        raise OSError("disk full")

    def boom_direct(variables, coords, attrs, path):  # hsrdyna.outputs.ncfile's writer
        boom(None, path)

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    monkeypatch.setattr("hsrdyna.outputs.ncfile._write", boom_direct)
    with pytest.raises(OSError, match="disk full"):
        write_netcdf(ds, tmp_path / "x.nc")
    assert list(tmp_path.iterdir()) == []
