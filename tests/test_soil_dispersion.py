"""soil.dispersion: c_R against closed forms, c_min against the flexibility's own poles."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from hsrdyna.soil import lowest_wave_speed, rayleigh_wave_speed
from hsrdyna.soil.dispersion import fundamental_phase_velocity
from test_soil_green import SOFT, STIFF, THREE, layer, pole_speed


def test_rayleigh_closed_forms():
    # nu = 0.25 (C_p = sqrt(3) C_s): xi^2 = 2 - 2/sqrt(3) (Rayleigh 1885)
    assert rayleigh_wave_speed(1.0, math.sqrt(3.0)) == pytest.approx(
        math.sqrt(2 - 2 / math.sqrt(3)), rel=1e-14
    )
    # nu = 0 (C_p = sqrt(2) C_s): xi^2 = 4 - ... root of xi^6 - 8 xi^4 + 16 xi^2 - 8 = 0
    xi2 = np.roots([1.0, -8.0, 16.0, -8.0])
    xi2 = min(x.real for x in xi2 if abs(x.imag) < 1e-12 and 0 < x.real < 1)
    assert rayleigh_wave_speed(1.0, math.sqrt(2.0)) == pytest.approx(math.sqrt(xi2), rel=1e-13)
    # nu -> 0.5: xi^6 - 8 xi^4 + 24 xi^2 - 16 = 0
    xi2 = np.roots([1.0, -8.0, 24.0, -16.0])
    xi2 = min(x.real for x in xi2 if abs(x.imag) < 1e-12 and 0 < x.real < 1)
    assert rayleigh_wave_speed(1.0, 1e6) == pytest.approx(math.sqrt(xi2), rel=1e-10)


def test_homogeneous_c_min_is_c_r_without_disba():
    code = (
        "import sys; from hsrdyna.soil import lowest_wave_speed as f; "
        "c = f(None); assert 'disba' not in sys.modules; print(repr(c))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert float(out.stdout) == pytest.approx(rayleigh_wave_speed(250.0, 500.0), rel=1e-15)


@pytest.mark.parametrize("soil", [THREE, SOFT, STIFF], ids=["three", "soft", "stiff"])
def test_c_min_against_flexibility_poles(soil):
    """c_min (disba) against the minimum over the band of the flexibility's pole speeds."""
    c_min = lowest_wave_speed(soil)
    f = np.geomspace(1.0, 100.0, 100)
    i = int(np.argmin(fundamental_phase_velocity(soil, f)))
    f_near = f[max(i - 1, 0) : i + 2]
    c_poles = min(pole_speed(soil, x) for x in f_near)
    assert abs(c_min / c_poles - 1) < 1e-3


def test_low_velocity_layer_minimum_inside_band():
    """A soft layer under a stiff crust: the minimum is refined between samples."""
    soil = [
        layer(2.0, 300.0, 600.0, 1900.0, 0.02),
        layer(3.0, 150.0, 400.0, 1800.0, 0.02),
        layer(None, 400.0, 800.0, 2000.0, 0.02),
    ]
    c_min = lowest_wave_speed(soil)
    f = np.geomspace(1.0, 100.0, 400)
    assert c_min <= fundamental_phase_velocity(soil, f).min() * (1 + 1e-9)
    assert c_min > 0.87 * 150.0


def test_half_space_slower_than_the_layers():
    """Stiff crust on a slower half-space: where disba's Dunkin algorithm finds no root the fast
    delta matrix is tried, roots above the half-space's C_s (not trapped) are discarded, and
    with no trapped mode in the band the smallest layer Rayleigh speed is returned."""
    crust = [layer(3.1, 738.0, 1500.0, 2000.0, 0.02), layer(None, 93.0, 200.0, 1800.0, 0.02)]
    c = fundamental_phase_velocity(crust, np.geomspace(1.0, 100.0, 20))
    assert np.all(np.isnan(c) | (c < 93.0))
    expected = min(rayleigh_wave_speed(738.0, 1500.0), rayleigh_wave_speed(93.0, 200.0))
    if np.all(np.isnan(c)):
        assert lowest_wave_speed(crust) == pytest.approx(expected, rel=1e-15)
    else:
        assert 0.5 * 93.0 < lowest_wave_speed(crust) < 93.0


def test_stiff_crust_with_a_trapped_mode_at_low_frequency():
    soil = [layer(2.2, 841.0, 1700.0, 2000.0, 0.02), layer(None, 134.0, 280.0, 1800.0, 0.02)]
    f = np.geomspace(1.0, 100.0, 100)
    c = fundamental_phase_velocity(soil, f)
    assert np.isfinite(c[0]) and np.isnan(c[-1])  # trapped at 1 Hz only
    c_min = lowest_wave_speed(soil)
    assert 0.99 * np.nanmin(c) < c_min <= np.nanmin(c)  # refined between the samples
