"""The case file written while the run goes (hsrdyna.outputs.streamed): ``hsrdyna run --output``
and ``simulate(..., output=path)`` write the held path's file bit for bit (every variable,
its bytes and storage, every attribute with its on-disk type, in order), print the same table
and JSON, leave no file when the run fails or is interrupted, and hold no more memory on a
longer track."""

from __future__ import annotations

import json
import tracemalloc
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr

import hsrdyna
import hsrdyna.solver.newmark as newmark
from hsrdyna.cli import main
from hsrdyna.errors import NonFiniteError
from hsrdyna.model.build import build_model
from hsrdyna.outputs import streamed
from hsrdyna.outputs.dataset import to_dataset, write_netcdf
from hsrdyna.outputs.streamed import run_to_file
from hsrdyna.solver.newmark import integrate

ROOT = Path(__file__).resolve().parents[1]
ICE3 = ROOT / "config" / "examples" / "ice3_pass.yaml"
#: a two-car ICE3 on discrete track over 30 m of German-low random track, an observation
#: point and a snapshot: every kind of variable a train's case file has
TRAIN = {
    "train.cars": 2,
    "irregularity.random.length": 30.0,
    "output.observation_points": [40.0],
    "output.snapshot_times": [0.3],
}
TRAIN_SET = [x for k, v in TRAIN.items() for x in ("--set", f"{k}={v}")]
SINGLE = {"speed_kmh": 200.0, "wavelength_m": 1.0, "amplitude_mm": 0.5}


def _attrs(obj) -> list:
    """Attributes in their order, with their on-disk type (netCDF4 reports text as str)."""
    out = []
    for key in obj.ncattrs():
        value = obj.getncattr(key)
        arr = np.asarray(value)
        out.append((key, type(value).__name__, arr.dtype.str, arr.tobytes()))
    return out


def describe(path: Path) -> dict:
    """Everything of a case file but the byte offsets: format, dimensions, global attributes
    and per variable (in order) its dimensions, dtype, storage, filters, attributes, bytes."""
    with netCDF4.Dataset(path) as nc:
        nc.set_auto_maskandscale(False)
        return {
            "format": nc.data_model,
            "groups": list(nc.groups),
            "dims": [(d, len(v), v.isunlimited()) for d, v in nc.dimensions.items()],
            "global": _attrs(nc),
            "variables": [
                (
                    name,
                    var.dimensions,
                    var.dtype.str,
                    var.chunking(),
                    var.filters(),
                    var.endian(),
                    _attrs(var),
                    np.asarray(var[...]).tobytes(),
                )
                for name, var in nc.variables.items()
            ],
        }


def assert_same_file(held: Path, new: Path) -> None:
    a, b = describe(held), describe(new)
    assert [v[0] for v in a["variables"]] == [v[0] for v in b["variables"]]
    for va, vb in zip(a["variables"], b["variables"], strict=True):
        assert va == vb, va[0]
    assert a["global"] == b["global"]
    assert a == b


def _single():
    return hsrdyna.load_config(), SINGLE


def _train(**over):
    return hsrdyna.load_config(ICE3, overrides={**TRAIN, **over}), {"speed_kmh": 300.0}


@pytest.mark.parametrize("case", [_single, _train], ids=["single car", "train"])
def test_simulate_output_writes_the_held_file_and_returns_the_same_dataset(case, tmp_path):
    cfg, args = case()
    held = hsrdyna.simulate(cfg, **args, progress=False)
    write_netcdf(held, tmp_path / "held.nc")
    with hsrdyna.simulate(cfg, **args, progress=False, output=tmp_path / "new.nc") as ds:
        assert ds["contact_force"].variable._in_memory is False  # opened lazily
        xr.testing.assert_identical(ds.load(), held)
    assert_same_file(tmp_path / "held.nc", tmp_path / "new.nc")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["held.nc", "new.nc"]
    if case is _train:
        assert {"ground_force", "rail_displacement_at_point", "bogie_acceleration"} <= set(held)
        assert held.sizes["snapshot_time"] == 1 and held.sizes["wheel"] == 8


@pytest.mark.parametrize("variables", [["contact_force", "ground_force"], []])
def test_many_calls_small_blocks_and_a_selection_of_variables(variables, tmp_path, monkeypatch):
    """Many kernel calls, copy blocks of a few rows (so that blocks and column selections of
    the observation block are exercised), output.variables choosing histories."""
    monkeypatch.setattr(streamed, "BLOCK_BYTES", 1000)
    cfg, args = _train(**{"output.variables": variables})
    model = build_model(cfg, **args)
    write_netcdf(to_dataset(model, integrate(model, chunk_steps=700)), tmp_path / "held.nc")
    run = run_to_file(build_model(cfg, **args), tmp_path / "new.nc", chunk_steps=700)
    assert run.contact_force.shape[0] == 0  # nothing held
    assert_same_file(tmp_path / "held.nc", tmp_path / "new.nc")


def test_cli_prints_the_same_table_and_json_and_writes_the_held_file(tmp_path, capsys):
    from hsrdyna.cli.run import case_summary, format_table

    cfg, args = _train()
    held = hsrdyna.simulate(cfg, **args, progress=False)  # what `hsrdyna run` prints without -o
    write_netcdf(held, tmp_path / "held.nc")  # and what it wrote with -o before streaming
    base = ["run", "--config", str(ICE3), *TRAIN_SET, "--speed-kmh", "300"]
    assert main([*base, "--output", str(tmp_path / "c.nc")]) == 0
    out = capsys.readouterr()
    assert out.out == format_table(held) + "\n" and "peak ground force" in out.out
    assert f"wrote {tmp_path / 'c.nc'}" in out.err
    assert main([*base, "--json", "-o", str(tmp_path / "d.nc")]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data.pop("output") == str(tmp_path / "d.nc")
    assert data == json.loads(json.dumps(case_summary(held)))
    assert_same_file(tmp_path / "held.nc", tmp_path / "c.nc")
    assert_same_file(tmp_path / "held.nc", tmp_path / "d.nc")


def test_peak_of_a_column_is_the_whole_columns_by_blocks(monkeypatch):
    from hsrdyna.cli import run as cli_run

    monkeypatch.setattr(cli_run, "PEAK_BLOCK", 3)
    col = np.array([np.nan, 1.0, -4.0, np.nan, np.nan, np.nan, 2.0, -np.inf])
    for values in (col, col[:-1], np.full(7, np.nan), np.array([np.nan, np.inf, np.nan, 1.0])):
        var = xr.DataArray(values[:, None], dims=("time", "point"))
        peak = cli_run._peak_abs(var, 0)
        ref = np.nanmax(np.abs(values)) if np.isfinite(values).any() else np.nan
        assert peak == ref or (np.isnan(peak) and np.isnan(ref)), values


def _fail_on_call(monkeypatch, n: int, exc: BaseException) -> list[int]:
    """Make the run's ``n``-th kernel call fail (the earlier calls' samples are streamed)."""
    calls = []
    real = newmark.irregularity_chunk

    def chunk(model, step, m, x0):
        calls.append(step)
        if len(calls) == n:
            raise exc
        return real(model, step, m, x0)

    monkeypatch.setattr(newmark, "irregularity_chunk", chunk)
    return calls


@pytest.mark.parametrize(
    "exc", [NonFiniteError("the irregularity is NaN"), KeyboardInterrupt()], ids=["error", "^C"]
)
def test_a_run_stopped_midway_leaves_no_file(exc, tmp_path, monkeypatch):
    cfg, args = _train()
    model = build_model(cfg, **args)
    calls = _fail_on_call(monkeypatch, 4, exc)
    with pytest.raises(type(exc)):
        run_to_file(model, tmp_path / "c.nc", chunk_steps=2000)
    assert len(calls) == 4 and list(tmp_path.iterdir()) == []


def test_cli_run_that_fails_midway_keeps_the_old_file_and_leaves_nothing_else(
    tmp_path, monkeypatch, capsys
):
    old = tmp_path / "c.nc"
    old.write_bytes(b"the previous result")
    # the train's run takes two calls of the kernel: the second one fails
    calls = _fail_on_call(monkeypatch, 2, NonFiniteError("the irregularity is NaN at t = 1 s"))
    argv = ["run", "--config", str(ICE3), *TRAIN_SET, "--speed-kmh", "300", "-o", str(old)]
    assert main(argv) == 3
    assert "the irregularity is NaN" in capsys.readouterr().err
    assert len(calls) == 2
    assert list(tmp_path.iterdir()) == [old] and old.read_bytes() == b"the previous result"


def test_a_failed_write_leaves_no_file(tmp_path, monkeypatch):
    def boom(contents, placeholders, scratch, time, path):
        Path(path).write_bytes(b"partial")
        raise OSError("disk full")

    monkeypatch.setattr(streamed, "write_streamed", boom)
    cfg, args = _single()
    with pytest.raises(OSError, match="disk full"):
        hsrdyna.simulate(cfg, **args, progress=False, output=tmp_path / "c.nc")
    assert list(tmp_path.iterdir()) == []


def _peak_traced(write, model, path: Path) -> int:
    """Peak of the memory numpy and Python allocate [B] while ``write`` runs ``model`` and
    writes its file (the kernel itself allocates nothing)."""
    tracemalloc.start()
    try:
        write(model, path)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_memory_does_not_grow_with_the_track(tmp_path, monkeypatch):
    """A track three times longer: the held path's peak grows by its histories, the streamed
    path's by less than a kB (one kernel call's samples and one copy block are all it
    holds, whatever the length)."""
    monkeypatch.setattr(streamed, "BLOCK_BYTES", 1 << 16)

    def held(model, path):
        write_netcdf(to_dataset(model, integrate(model, chunk_steps=1000)), path)

    def stream(model, path):
        run_to_file(model, path, chunk_steps=1000)

    models = {
        x: build_model(cfg, **args)
        for x, (cfg, args) in (
            (x, _train(**{"irregularity.random.length": x})) for x in (20.0, 60.0)
        )
    }
    stream(models[20.0], tmp_path / "warm.nc")  # kernels loaded, caches filled
    peaks = {
        (name, x): _peak_traced(f, models[x], tmp_path / f"{name}{x:g}.nc")
        for name, f in (("held", held), ("stream", stream))
        for x in models
    }
    with netCDF4.Dataset(tmp_path / "held20.nc") as a, netCDF4.Dataset(tmp_path / "held60.nc") as b:
        samples = len(b.dimensions["time"]) - len(a.dimensions["time"])
    assert samples > 1500
    # the held histories: 4 x 8 wheels, 3 + 6 observation columns, time
    assert peaks[("held", 60.0)] - peaks[("held", 20.0)] > samples * 8 * 40, peaks
    assert peaks[("stream", 60.0)] - peaks[("stream", 20.0)] < 4096, peaks


def test_output_that_is_an_input_is_refused_before_the_run(tmp_path):
    from hsrdyna.errors import ConfigError

    cfg_file = tmp_path / "case.yaml"
    cfg_file.write_text("irregularity: {rough_length: 2.0}\n")
    with pytest.raises(ConfigError, match="is the input file"):
        hsrdyna.simulate(cfg_file, **SINGLE, progress=False, output=cfg_file)
    assert cfg_file.read_text() == "irregularity: {rough_length: 2.0}\n"
    assert list(tmp_path.iterdir()) == [cfg_file]


def test_a_case_with_receivers_writes_the_held_file(tmp_path):
    """Receivers need every source's whole force history: that case keeps the held path, and
    ``output=`` still writes the same file and returns the same Dataset."""
    from hsrdyna.config.loader import config_from_dict

    cfg = config_from_dict(
        {
            "irregularity": {"rough_length": 100.0},
            "output": {"sample_interval": 1e-3, "observation_points": [34.5]},
            "ground": {"receivers": [{"x": 68.0, "y": 8.0}, {"x": 68.0, "y": 16.0}]},
        }
    )
    case = {"speed_kmh": 200.0, "wavelength_m": 2.0, "amplitude_mm": 0.5, "progress": False}
    held = hsrdyna.simulate(cfg, **case)
    write_netcdf(held, tmp_path / "held.nc")
    with hsrdyna.simulate(cfg, **case, output=tmp_path / "new.nc") as ds:
        assert "receiver_vdb" in ds and ds.sizes["receiver"] == 2
        xr.testing.assert_identical(ds.load(), held)
    assert_same_file(tmp_path / "held.nc", tmp_path / "new.nc")


def test_a_full_disk_during_the_run_says_so_in_one_line(tmp_path, monkeypatch, capsys):
    import errno

    def full(self, offset, block):
        if self.n > 0:  # the first call's samples went out: the disk fills up mid-run
            raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(streamed.ScratchHistories, "_write", full)
    argv = ["run", "--config", str(ICE3), *TRAIN_SET, "--speed-kmh", "300"]
    assert main([*argv, "-o", str(tmp_path / "c.nc")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.splitlines()[-1].startswith(f"hsrdyna: error: could not write {tmp_path}")
    assert "No space left on device" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []
