"""The real-track kinds in the model, the case files and the command line: what is built from
``irregularity.*``, where the run ends, what the case file says, the round trip random -> CSV
-> profile, and ``hsrdyna run`` / ``hsrdyna profile`` for the new kinds."""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np
import pytest
import xarray as xr

import hsrdyna
from hsrdyna.cli import main
from hsrdyna.config.params import DippedJointParams, WheelFlatParams
from hsrdyna.model.build import build_model, check_model, run_length
from hsrdyna.model.excitation import case_excitation, rail_profile
from hsrdyna.physics.irregularity import (
    CompositeProfile,
    NoIrregularity,
    RandomProfile,
    SinusoidalRoughZone,
    WheelProfiles,
    from_params,
    read_profile_csv,
    sample,
    write_profile_csv,
)

JOINT = {"kind": "dipped_joint", "position": 30.0, "half_angle": 0.002, "half_length": 1.0}
FLAT = {"wheel": 4, "length": 0.05, "first_contact": 0.0}


@pytest.fixture(scope="module")
def cfg():
    return hsrdyna.load_config()


def test_defects_and_flats_are_frozen_dataclasses_in_the_config(cfg):
    c = cfg.replace({"irregularity.defects": [JOINT], "irregularity.wheel_flats": [FLAT]})
    assert c.irregularity.defects == (DippedJointParams(**JOINT),)
    assert c.irregularity.wheel_flats == (WheelFlatParams(wheel=4, length=0.05, first_contact=0.0),)
    assert hash(c) == hash(c.replace({}))  # hashable and round-trips through to_dict
    assert c.to_dict()["irregularity"]["defects"] == [JOINT]


def test_sinusoid_without_defects_is_exactly_the_paper_zone(cfg):
    model = build_model(cfg, 200, 1.0, 0.5)
    assert type(model.irregularity) is SinusoidalRoughZone
    assert model.irregularity == from_params(cfg.irregularity, 1.0, 0.5)
    assert model.end_position == model.irregularity.extent[1] + 5.0 + 10.85


def test_sinusoid_with_a_defect_composes_and_runs_past_it(cfg):
    c = cfg.replace({"irregularity.defects": [{**JOINT, "position": 60.0}]})
    case = check_model(c, 200, 1.0, 0.5)
    assert isinstance(case.irregularity, CompositeProfile)
    assert case.end_position == pytest.approx(61.0 + 5.0 + 10.85)


@pytest.mark.parametrize(
    ("overrides", "base", "end"),
    [
        ({"irregularity.kind": "random"}, RandomProfile, 20.0 + 100.0 + 5.0 + 10.85),
        ({"irregularity.kind": "none"}, NoIrregularity, 20.0 + 25.0 + 5.0 + 10.85),
        (
            {"irregularity.kind": "none", "irregularity.defects": [JOINT]},
            CompositeProfile,
            31.0 + 5.0 + 10.85,
        ),
    ],
)
def test_run_end_follows_the_last_excitation(cfg, overrides, base, end):
    c = cfg.replace(overrides)
    case = check_model(c, 250)
    assert isinstance(case.irregularity, base)
    assert case.end_position == pytest.approx(end)
    assert run_length(c, 250) == (case.end_position, case.n_steps)


def test_a_flat_alone_runs_four_turns_of_its_wheel(cfg):
    c = cfg.replace({"irregularity.kind": "none", "irregularity.wheel_flats": [FLAT]})
    case = check_model(c, 100)
    assert isinstance(case.irregularity, WheelProfiles)
    # wheel 4 is at -10.85 m at t = 0; it must reach x_f + 4 * 2 pi R
    assert case.end_position == pytest.approx(0.0 + 4 * 2 * math.pi * 0.46 + 10.85)


def test_flat_is_felt_by_its_own_wheel_only(cfg):
    c = cfg.replace({"irregularity.kind": "none", "irregularity.wheel_flats": [FLAT]})
    ds = hsrdyna.simulate(c, speed_kmh=60, progress=False)
    eta = ds.irregularity_at_wheel
    assert float(eta.sel(wheel=4).min()) == pytest.approx(-(0.05**2) / (16 * 0.46), rel=0.05)
    assert float(np.abs(eta.sel(wheel=[1, 2, 3])).max()) == 0.0
    assert float(ds.daf.sel(wheel=4)) > 1.5 > float(ds.daf.sel(wheel=1))


def test_random_case_file_names_its_track(cfg, tmp_path):
    c = cfg.replace(
        {
            "irregularity.kind": "random",
            "irregularity.random.seed": 7,
            "irregularity.random.length": 30.0,
        }
    )
    ds = hsrdyna.simulate(c, speed_kmh=300, progress=False)
    path = tmp_path / "case.nc"
    hsrdyna.outputs.dataset.write_netcdf(ds, path)
    with xr.open_dataset(path) as back:
        a = back.attrs
        assert a["irregularity_kind"] == "random"
        assert a["irregularity_seed"] == 7
        assert a["irregularity_spectrum"] == "german" and a["irregularity_level"] == "low"
        assert "m^2/(rad/m)" in a["irregularity_psd_units"]
        assert "wavelength_m" not in a and "amplitude_mm" not in a
        assert json.loads(a["irregularity_defects"]) == []


def test_measured_profile_case_stores_the_file_checksum(cfg, tmp_path):
    x = np.linspace(15.0, 40.0, 1001)
    path = write_profile_csv(tmp_path / "p.csv", x, 5e-4 * np.sin(2 * np.pi * (x - 15.0) / 3.0))
    c = cfg.replace({"irregularity.kind": "profile", "irregularity.profile.file": str(path)})
    ds = hsrdyna.simulate(c, speed_kmh=200, progress=False)
    assert ds.attrs["irregularity_file_sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    assert ds.attrs["rough_zone_start_m"] == 15.0 and ds.attrs["rough_zone_end_m"] == 40.0


def test_excitation_of_the_default_case_is_the_models(cfg):
    model = build_model(cfg, 200, 1.0, 0.5)
    exc = case_excitation(cfg, model.vehicle.wheel_offsets, 1.0, 0.5)
    assert exc.irregularity == model.irregularity
    assert exc.end_position == model.end_position
    assert exc.shortest_length == 1.0


# --------------------------------------------------------------------------------------------
# round trip random -> CSV -> profile
#: measured (300 km/h, German high, seed 0, a 40 m zone, every step): largest contact-force
#: difference / peak force = 5.2, 1.4, 0.36, 0.082 % and peak difference 1.0, 0.31, 0.070,
#: 0.011 % at a CSV spacing of 10, 5, 2.5, 1.25 cm (second order: linear interpolation)
ROUND_TRIP_FORCE_TOLERANCE = 0.01
ROUND_TRIP_PEAK_TOLERANCE = 0.002


@pytest.fixture(scope="module")
def round_trip(cfg, tmp_path_factory):
    over = {
        "irregularity.kind": "random",
        "irregularity.random.level": "high",
        "irregularity.random.length": 40.0,
        "output.sample_interval": None,
    }
    c = cfg.replace(over)
    ref = hsrdyna.simulate(c, speed_kmh=300, progress=False)
    prof = rail_profile(c)
    out = {}
    for h in (0.05, 0.025):
        path = tmp_path_factory.mktemp("rt") / "profile.csv"
        x = sample(prof, *prof.extent, h)
        write_profile_csv(path, x, prof(x))
        c2 = cfg.replace(
            {
                "irregularity.kind": "profile",
                "irregularity.profile.file": str(path),
                "output.sample_interval": None,
            }
        )
        out[h] = hsrdyna.simulate(c2, speed_kmh=300, progress=False)
    return ref, out


def test_round_trip_random_csv_profile_gives_the_same_forces(round_trip):
    ref, out = round_trip
    ds = out[0.025]
    assert ds.sizes["time"] == ref.sizes["time"]
    f_ref, f = ref.contact_force.values, ds.contact_force.values
    assert np.abs(f - f_ref).max() / f_ref.max() < ROUND_TRIP_FORCE_TOLERANCE
    assert np.abs(ds.daf.values / ref.daf.values - 1).max() < ROUND_TRIP_PEAK_TOLERANCE


def test_round_trip_error_is_the_interpolation_error(round_trip):
    ref, out = round_trip
    err = {
        h: np.abs(ds.contact_force.values - ref.contact_force.values).max() for h, ds in out.items()
    }
    assert err[0.05] / err[0.025] > 2.5  # second order: a factor ~4 per halving


# --------------------------------------------------------------------------------------------
# the command line
def test_run_command_runs_a_random_track_without_wavelength(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = [
        "run",
        "--speed-kmh",
        "300",
        "--set",
        "irregularity.kind=random",
        "--set",
        "irregularity.random.length=30",
        "--json",
        "--output",
        "case.nc",
    ]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["case"] == {"speed_kmh": 300.0, "wavelength_m": None, "amplitude_mm": None}
    assert data["irregularity_kind"] == "random"
    assert (tmp_path / "case.nc").exists()


def test_run_command_table_names_the_kind(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    joint = json.dumps([JOINT])
    argv = [
        "run",
        "--speed-kmh",
        "200",
        "--set",
        "irregularity.kind=none",
        "--set",
        f"irregularity.defects={joint}",
    ]
    assert main(argv) == 0
    assert "irregularity none, defects" in capsys.readouterr().out


def test_profile_command_writes_a_csv_that_reads_back_exactly(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = [
        "profile",
        "--set",
        "irregularity.kind=random",
        "--set",
        "irregularity.random.length=30",
        "--output",
        "p.csv",
        "--figure",
        "p.png",
    ]
    assert main(argv) == 0
    prof = read_profile_csv(tmp_path / "p.csv")
    assert prof.extent == (20.0, 50.0)
    assert np.diff(prof.x).max() == pytest.approx(0.025)
    c = hsrdyna.load_config(
        overrides={"irregularity.kind": "random", "irregularity.random.length": 30.0}
    )
    assert np.array_equal(prof.eta, rail_profile(c)(prof.x))
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
