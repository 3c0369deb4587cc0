"""Measured profile from CSV: reading, checksum, interpolation, the round trip, bad files."""

from __future__ import annotations

import hashlib

import numpy as np
import pytest

from hsrdyna.errors import ConfigError
from hsrdyna.physics.irregularity import (
    GermanSpectrum,
    MeasuredProfile,
    RandomProfile,
    read_profile_csv,
    sample,
    write_profile_csv,
)


def second_derivative_bound(p: RandomProfile) -> float:
    """max |(w eta)''| [1/m] <= sum A W^2 + 2 max|w'| sum A W + max|w''| sum A."""
    a, om, t = p.amplitudes, p.wavenumbers, p.taper
    return float(
        np.sum(a * om**2)
        + 2 * (np.pi / (2 * t)) * np.sum(a * om)
        + np.pi**2 / (2 * t**2) * np.sum(a)
    )


def test_profile_is_linear_between_points_and_zero_outside(tmp_path):
    f = tmp_path / "p.csv"
    f.write_text("x_m,eta_m\n10.0,0.0\n11.0,-2e-3\n13.0,2e-3\n")
    p = read_profile_csv(f)
    x = np.array([9.0, 10.0, 10.5, 11.0, 12.0, 13.0, 13.5])
    np.testing.assert_allclose(p(x), [0, 0, -1e-3, -2e-3, 0, 2e-3, 0], rtol=0, atol=1e-18)
    assert p.extent == (10.0, 13.0)
    assert p.sha256 == hashlib.sha256(f.read_bytes()).hexdigest()
    assert p.file == str(f)


def test_random_to_csv_to_profile_round_trip_is_within_the_interpolation_error(tmp_path):
    # linear interpolation of a profile sampled at spacing h: |error| <= h^2/8 max|eta''|,
    # with max|eta''| bounded from the harmonics and the taper (second_derivative_bound).
    # The file itself is exact (17 digits): at the points the profile comes back bitwise, and
    # halving h divides the error by 4 (measured 3.9-4.0), so the rest is interpolation.
    # Measured: 27, 6.8, 1.7 um at h = 0.2, 0.1, 0.05 m (the bound is ~30x pessimistic).
    rp = RandomProfile(GermanSpectrum("high"), seed=4, start=20.0, length=100.0)
    probe = np.random.default_rng(2).uniform(15.0, 125.0, 20000)
    errors = []
    for h in (0.2, 0.1, 0.05):
        x = sample(rp, 15.0, 125.0, h)
        f = tmp_path / f"profile_{h}.csv"
        write_profile_csv(f, x, rp(x))
        mp = read_profile_csv(f)
        assert mp(x).tobytes() == rp(x).tobytes()
        err = float(np.max(np.abs(mp(probe) - rp(probe))))
        assert err <= h**2 / 8 * second_derivative_bound(rp)
        errors.append(err)
    assert 3.0 < errors[0] / errors[1] < 5.0
    assert 3.0 < errors[1] / errors[2] < 5.0
    # 5 cm spacing: 0.07 % of sigma (2.6 mm) for the German high spectrum down to 1 m
    assert errors[2] < 2e-3 * np.sqrt(rp.harmonic_variance)


def test_checksum_changes_with_the_file(tmp_path):
    f = tmp_path / "p.csv"
    write_profile_csv(f, np.array([0.0, 1.0]), np.array([0.0, 1e-3]))
    first = read_profile_csv(f).sha256
    write_profile_csv(f, np.array([0.0, 1.0]), np.array([0.0, 2e-3]))
    assert read_profile_csv(f).sha256 != first


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "is empty"),
        ("x,eta\n0,0\n1,0\n", "line 1 has the columns 'x,eta'"),
        ("x_m,eta_m,z\n0,0,0\n1,0,0\n", "line 1 has the columns"),
        ("eta_m,x_m\n0,0\n1,0\n", "line 1 has the columns"),
        ("x_m,eta_m\n0,0\n1\n", "line 3 has 1 fields"),
        ("x_m,eta_m\n0,0\n1,abc\n", "line 3, column eta_m: 'abc' is not a number"),
        ("x_m,eta_m\n0,0\nnan,1e-3\n", "line 3, column x_m: 'nan' is not a finite number"),
        ("x_m,eta_m\n0,0\n1,NaN\n", "line 3, column eta_m: 'NaN' is not a finite number"),
        ("x_m,eta_m\n0,0\n1,inf\n", "line 3, column eta_m"),
        ("x_m,eta_m\n0,0\n2,0\n1,0\n", "line 4, column x_m: 1.0 m does not increase"),
        ("x_m,eta_m\n0,0\n0,0\n", "line 3, column x_m: 0.0 m does not increase"),
        ("x_m,eta_m\n0,0\n", "has 1 data line"),
    ],
)
def test_bad_profile_file_is_refused_naming_the_file_and_the_place(tmp_path, text, message):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ConfigError) as err:
        read_profile_csv(f)
    assert f"irregularity.profile.file = '{f}'" in str(err.value)
    assert message in str(err.value)


def test_missing_or_unreadable_profile_file_is_refused(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        read_profile_csv(tmp_path / "nope.csv")
    with pytest.raises(ConfigError, match="cannot be read"):
        read_profile_csv(tmp_path)  # a directory
    binary = tmp_path / "b.csv"
    binary.write_bytes(b"\xff\xfe\x00x")
    with pytest.raises(ConfigError, match="not a UTF-8 text"):
        read_profile_csv(binary)


def test_writer_refuses_a_profile_that_could_not_be_read_back(tmp_path):
    with pytest.raises(ConfigError, match="strictly increasing"):
        write_profile_csv(tmp_path / "p.csv", np.array([0.0, 0.0]), np.array([0.0, 0.0]))
    with pytest.raises(ConfigError, match="finite"):
        MeasuredProfile(x=np.array([0.0, 1.0]), eta=np.array([0.0, np.nan]))
    assert not (tmp_path / "p.csv").exists()
