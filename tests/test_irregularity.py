"""Irregularity: the sinusoidal rough zone of the paper (eq. 10) and where it ends."""

from __future__ import annotations

import numpy as np
import pytest

from hsrdyna.config.loader import load_config
from hsrdyna.errors import ConfigError
from hsrdyna.model.build import build_model
from hsrdyna.physics.irregularity import SinusoidalRoughZone, from_params, rough_zone_length


def test_profile_is_the_sine_inside_and_zero_outside():
    z = SinusoidalRoughZone(amplitude=5e-4, wavelength=1.0, start=20.0, length=25.0)
    x = np.array([19.99, 20.0, 20.25, 20.5, 44.75, 45.0, 45.01])
    expect = [0.0, 0.0, 5e-4, 0.0, -5e-4, 0.0, 0.0]
    assert np.allclose(z(x), expect, atol=1e-15)
    assert z.extent == (20.0, 45.0)


@pytest.mark.parametrize(("lam", "length"), [(0.5, 25.0), (1.0, 25.0), (1.5, 24.75), (2.0, 25.0)])
def test_zone_ends_at_a_zero_of_the_sine(cfg, lam, length):
    # default: a whole number of half wavelengths, so the rail has no step where the zone ends;
    # the study's wavelengths 0.5, 1 and 2 m keep the full 25 m
    assert rough_zone_length(cfg.irregularity, lam) == pytest.approx(length)
    irr = from_params(cfg.irregularity, lam, 0.5)
    end = irr.extent[1]
    assert abs(float(irr(np.array([end - 1e-9]))[0])) < 1e-11
    model = build_model(cfg, 200, lam, 0.5)
    assert model.end_position == pytest.approx(end + 5.0 + 10.85)


def test_literal_model_md_zone_ends_with_a_step():
    # the paper's eq. 10 taken literally: 25 m is 16.67 wavelengths of 1.5 m, so the profile drops
    # by a |sin(2 pi 25 / 1.5)| = 0.433 mm at its end
    cfg = load_config(overrides={"irregularity.end_at_zero_crossing": False})
    irr = from_params(cfg.irregularity, 1.5, 0.5)
    assert irr.extent == (20.0, 45.0)
    step = abs(float(irr(np.array([45.0]))[0]))
    assert step == pytest.approx(0.5e-3 * abs(np.sin(2 * np.pi * 25 / 1.5)), rel=1e-12)
    assert step == pytest.approx(0.433e-3, rel=1e-3)


def test_zone_shorter_than_half_a_wavelength_is_refused(cfg):
    c = cfg.replace({"irregularity.rough_length": 0.4})
    with pytest.raises(ConfigError, match="shorter than half a wavelength"):
        build_model(c, 200, 1.0, 0.5)


def test_bad_amplitude_or_wavelength_is_refused():
    with pytest.raises(ValueError, match="amplitude"):
        SinusoidalRoughZone(amplitude=-1e-3, wavelength=1.0, start=0.0, length=1.0)
    with pytest.raises(ValueError, match="wavelength"):
        SinusoidalRoughZone(amplitude=1e-3, wavelength=float("nan"), start=0.0, length=1.0)
