"""Local defects, wheel flats, the composite rail profile and where a run ends."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hsrdyna.errors import ConfigError
from hsrdyna.model.build import build_model
from hsrdyna.physics.irregularity import (
    CompositeProfile,
    Dip,
    DippedJoint,
    FRASpectrum,
    NoIrregularity,
    RandomProfile,
    SinusoidalRoughZone,
    WheelFlat,
    WheelProfiles,
    check_within_run,
    compose,
    defects_from_list,
    flat_run_end_position,
    from_params,
    profile_attributes,
    read_profile_csv,
    run_end_position,
    wheel_flats_from_list,
    write_profile_csv,
)

OFFSETS = np.array([10.85, 7.85, -7.85, -10.85])  # default wheel offsets [m]


def test_dipped_joint_is_a_v_of_depth_alpha_b():
    j = DippedJoint(position=40.0, half_angle=0.004, half_length=0.5)
    x = np.array([39.4, 39.5, 39.75, 40.0, 40.25, 40.5, 40.6])
    a, b = 0.004, 0.5
    want = [0.0, 0.0, -a * 0.25, -a * b, -a * 0.25, 0.0, 0.0]
    np.testing.assert_allclose(j(x), want, rtol=1e-12, atol=1e-18)
    assert j(np.array([40.0]))[0] == -0.004 * 0.5
    assert j.depth == 0.004 * 0.5
    assert j.extent == (39.5, 40.5)


def test_dip_is_a_cosine_of_depth_d_and_length_l():
    d = Dip(position=30.0, depth=2e-3, length=4.0)
    assert d(np.array([30.0]))[0] == -2e-3  # exactly -d at the centre
    x = np.array([27.9, 28.0, 29.0, 31.0, 32.0, 32.1])
    np.testing.assert_allclose(d(x), [0, 0, -1e-3, -1e-3, 0, 0], rtol=1e-12, atol=1e-18)
    assert d.extent == (28.0, 32.0)


def test_wheel_flat_has_depth_lf2_over_16r_and_period_2_pi_r():
    flat = WheelFlat(wheel=2, length=0.05, first_contact=30.0, wheel_radius=0.46)
    depth = 0.05**2 / (16 * 0.46)
    assert flat.depth == depth
    assert flat.period == 2 * math.pi * 0.46
    assert flat(np.array([30.025]))[0] == pytest.approx(-depth, rel=1e-12)  # s = L_f / 2
    assert flat(np.array([29.99, 30.0, 30.05, 30.1]))[:2].tolist() == [0.0, 0.0]
    assert flat(np.array([30.05]))[0] == 0.0  # s = L_f is outside [0, L_f)
    # the same impact every turn, and nothing in between
    x = 30.0 + np.linspace(0, 0.05, 11)[:-1]
    for turn in range(1, 5):
        np.testing.assert_allclose(
            flat(x + turn * flat.period), flat(x), rtol=0, atol=1e-12 * depth
        )
    assert np.all(flat(30.0 + np.linspace(0.06, flat.period - 0.01, 50)) == 0.0)


def test_a_flat_is_felt_only_by_its_own_wheel():
    rail = SinusoidalRoughZone(amplitude=1e-4, wavelength=1.0, start=0.0, length=200.0)
    flat = WheelFlat(wheel=3, length=0.05, first_contact=30.0, wheel_radius=0.46)
    wp = WheelProfiles(rail=rail, flats=(flat,), n_wheels=4)
    pos = 30.025 + np.arange(3)[:, None] * flat.period + np.zeros(4)
    eta = wp(pos)
    np.testing.assert_array_equal(eta[:, [0, 1, 3]], rail(pos[:, [0, 1, 3]]))
    np.testing.assert_allclose(eta[:, 2], rail(pos[:, 2]) - flat.depth, rtol=1e-9)
    # without flats the rail profile is returned as it is (bitwise)
    assert WheelProfiles(rail, (), 4)(pos).tobytes() == rail(pos).tobytes()
    with pytest.raises(ConfigError, match=r"irregularity.wheel_flats\[\].wheel = 5"):
        WheelProfiles(rail, (WheelFlat(5, 0.05, 30.0, 0.46),), 4)


def test_composite_profile_is_the_sum_with_the_combined_extent():
    base = SinusoidalRoughZone(amplitude=5e-4, wavelength=1.0, start=20.0, length=25.0)
    defects = defects_from_list(
        [
            {"kind": "dipped_joint", "position": 60.0, "half_angle": 0.003, "half_length": 0.4},
            {"kind": "dip", "position": 10.0, "depth": 1e-3, "length": 2.0},
        ]
    )
    prof = compose(base, defects)
    assert isinstance(prof, CompositeProfile)
    assert prof.extent == (9.0, 60.4)
    x = np.linspace(0.0, 70.0, 7001)
    np.testing.assert_allclose(prof(x), base(x) + defects[0](x) + defects[1](x), rtol=0, atol=0)
    assert compose(base, ()) is base  # no defect: the base itself, bitwise
    assert compose(NoIrregularity(), defects[:1]).extent == (59.6, 60.4)
    assert CompositeProfile((NoIrregularity(),)).extent is None


def test_run_end_is_bitwise_what_the_model_uses_for_the_sinusoid(cfg):
    for lam in (0.5, 1.5, 2.0):
        model = build_model(cfg, 200, lam, 0.5)
        irr = from_params(cfg.irregularity, lam, 0.5)
        end = run_end_position(
            [irr.extent],
            cfg.scenario.run_out,
            model.vehicle.wheel_offsets,
            cfg.irregularity.rough_start,
            cfg.irregularity.rough_length,
        )
        assert end == model.end_position


def test_run_end_follows_the_last_excitation_or_the_rough_zone_or_four_turns():
    run_out = 5.0
    # the trailing wheel (offset -10.85 m) run_out past the last of the extents
    ends = [(20.0, 45.0), (59.6, 60.4), None, (30.0, 50.0)]
    assert run_end_position(ends, run_out, OFFSETS, 20.0, 25.0) == 60.4 + 5.0 + 10.85
    # no excitation at all: past rough_start + rough_length
    assert run_end_position([None], run_out, OFFSETS, 20.0, 25.0) == 45.0 + 5.0 + 10.85
    assert run_end_position([], run_out, OFFSETS, 20.0, 25.0) == 45.0 + 5.0 + 10.85
    # a flat alone: until wheel 4 (offset -10.85) has turned 4 times past x_f = 30 m
    flat = WheelFlat(wheel=4, length=0.05, first_contact=30.0, wheel_radius=0.46)
    end = run_end_position([None], run_out, OFFSETS, 20.0, 25.0, flats=[flat])
    assert end == pytest.approx(30.0 + 4 * 2 * math.pi * 0.46 + 10.85, rel=1e-15)
    assert end == flat_run_end_position([flat], OFFSETS)
    # a flat with other excitations: the later of the two ends
    late = [(20.0, 100.0)]
    assert run_end_position(late, run_out, OFFSETS, 20.0, 25.0, flats=[flat]) == 115.85


def test_defect_or_flat_outside_the_run_is_refused():
    check_within_run("irregularity.defects[0]", (39.5, 40.5), 10.85, 200.0)
    with pytest.raises(ConfigError, match=r"irregularity.defects\[1\]: acts from x = 5 m"):
        check_within_run("irregularity.defects[1]", (5.0, 6.0), 10.85, 200.0)
    with pytest.raises(ConfigError, match=r"wheel_flats\[0\]: acts from x = 300 m, outside"):
        check_within_run("irregularity.wheel_flats[0]", (300.0, 300.0), 10.85, 200.0)


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"kind": "crack", "position": 1.0}, r"irregularity.defects\[0\].kind = 'crack'"),
        ({"position": 1.0}, r"irregularity.defects\[0\].kind = None"),
        ({"kind": "dip", "position": 1.0, "depth": 1e-3}, "missing length"),
        (
            {"kind": "dip", "position": 1.0, "depth": 1e-3, "length": 1.0, "width": 2},
            "unknown field",
        ),
        (
            {"kind": "dip", "position": 1.0, "depth": -1e-3, "length": 1.0},
            r"irregularity.defects\[0\].depth = -0.001 m: must be a finite number > 0",
        ),
        (
            {"kind": "dip", "position": float("nan"), "depth": 1e-3, "length": 1.0},
            r"irregularity.defects\[0\].position = nan m",
        ),
        (
            {"kind": "dipped_joint", "position": 1.0, "half_angle": 0.0, "half_length": 0.5},
            r"irregularity.defects\[0\].half_angle = 0.0 rad",
        ),
        (
            {"kind": "dipped_joint", "position": 1.0, "half_angle": 0.003, "half_length": "1"},
            r"irregularity.defects\[0\].half_length = '1' m",
        ),
        ("dip", r"irregularity.defects\[0\] = 'dip': must be a mapping"),
    ],
)
def test_bad_defect_is_refused_naming_the_key(entry, message):
    with pytest.raises(ConfigError, match=message):
        defects_from_list([entry])


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"wheel": 5, "length": 0.05, "first_contact": 30.0}, r"\[0\].wheel = 5: the train"),
        ({"wheel": 0, "length": 0.05, "first_contact": 30.0}, r"\[0\].wheel = 0: must be"),
        ({"wheel": 1.0, "length": 0.05, "first_contact": 30.0}, r"\[0\].wheel = 1.0: must be"),
        ({"wheel": 1, "length": 0.0, "first_contact": 30.0}, r"\[0\].length = 0.0 m"),
        ({"wheel": 1, "length": 3.0, "first_contact": 30.0}, "shorter than the wheel's"),
        ({"wheel": 1, "length": 0.05, "first_contact": None}, r"\[0\].first_contact = None"),
        ({"wheel": 1, "length": 0.05}, "missing first_contact"),
        ({"wheel": 1, "length": 0.05, "first_contact": 1.0, "depth": 1}, "unknown depth"),
    ],
)
def test_bad_wheel_flat_is_refused_naming_the_key(entry, message):
    with pytest.raises(ConfigError, match=message):
        wheel_flats_from_list([entry], wheel_radius=0.46, n_wheels=4)


def test_wheel_flats_from_list_builds_the_flats():
    (flat,) = wheel_flats_from_list(
        [{"wheel": 1, "length": 0.04, "first_contact": 25.0}], wheel_radius=0.46, n_wheels=4
    )
    assert flat == WheelFlat(wheel=1, length=0.04, first_contact=25.0, wheel_radius=0.46)
    with pytest.raises(ConfigError, match="vehicle.wheel_radius"):
        WheelFlat(wheel=1, length=0.04, first_contact=25.0, wheel_radius=0.0)


def test_profile_attributes_say_which_track_made_the_case(tmp_path):
    rp = RandomProfile(FRASpectrum(5), seed=7, length=50.0)
    joint = DippedJoint(position=60.0, half_angle=0.003, half_length=0.4)
    flat = WheelFlat(wheel=2, length=0.05, first_contact=30.0, wheel_radius=0.46)
    attrs = profile_attributes(WheelProfiles(compose(rp, (joint,)), (flat,), 4))
    assert attrs["irregularity_kind"] == "random"
    assert (attrs["irregularity_spectrum"], attrs["irregularity_track_class"]) == ("fra", 5)
    assert attrs["irregularity_seed"] == 7
    assert json.loads(attrs["irregularity_defects"])[0]["half_angle"] == 0.003
    assert json.loads(attrs["irregularity_wheel_flats"])[0]["wheel"] == 2
    assert all(isinstance(v, str | int | float) for v in attrs.values())
    f = tmp_path / "p.csv"
    write_profile_csv(f, np.array([0.0, 1.0]), np.array([0.0, 1e-3]))
    measured = profile_attributes(read_profile_csv(f))
    assert measured["irregularity_file_sha256"] == read_profile_csv(f).sha256
    assert profile_attributes(NoIrregularity())["irregularity_kind"] == "none"
    sine = profile_attributes(SinusoidalRoughZone(5e-4, 1.0, 20.0, 25.0))
    assert sine["irregularity_defects"] == "[]"
