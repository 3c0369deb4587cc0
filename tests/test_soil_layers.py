"""soil.layers: validation layer by layer, defaults, complex moduli, Poisson's ratio."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hsrdyna.soil import Layer, Soil
from hsrdyna.soil.layers import poisson_ratio

GOOD = {
    "thickness": 2.0,
    "shear_wave_speed": 150.0,
    "compression_wave_speed": 300.0,
    "density": 1800.0,
    "damping_ratio": 0.02,
}
HALF = dict(GOOD, thickness=None, shear_wave_speed=300.0, compression_wave_speed=600.0)


def test_default_soil():
    soil = Soil.from_config(None)
    assert soil == Soil()
    (layer,) = soil.layers
    assert layer == Layer(None, 250.0, 500.0, 1900.0, 0.03)
    assert soil.is_homogeneous


def test_from_config_round_trip():
    soil = Soil.from_config([GOOD, HALF])
    assert Soil.from_config(soil) is soil
    assert Soil.from_config(soil.as_config()) == soil
    assert soil.thicknesses == (2.0,)


def test_poisson_ratio():
    # nu = 0.25 <=> C_p = sqrt(3) C_s; nu = 0 <=> C_p = sqrt(2) C_s; nu = 1/3 <=> C_p = 2 C_s
    assert poisson_ratio(1.0, math.sqrt(3.0)) == pytest.approx(0.25, abs=1e-15)
    assert poisson_ratio(1.0, math.sqrt(2.0)) == pytest.approx(0.0, abs=1e-15)
    assert Layer(None, 250.0, 500.0, 1900.0, 0.03).poisson_ratio == pytest.approx(1.0 / 3.0)


@pytest.mark.parametrize(
    ("layers", "where", "words"),
    [
        ([GOOD, dict(HALF, stiffness=1.0)], "soil.layers[1].stiffness", "unknown key"),
        (
            [{k: v for k, v in GOOD.items() if k != "density"}, HALF],
            "soil.layers[0].density",
            "missing",
        ),
        ([GOOD, dict(HALF, shear_wave_speed=-1.0)], "soil.layers[1].shear_wave_speed", "> 0"),
        ([GOOD, dict(HALF, density=0.0)], "soil.layers[1].density", "> 0"),
        ([dict(GOOD, thickness=float("nan")), HALF], "soil.layers[0].thickness", "finite"),
        ([dict(GOOD, damping_ratio=-0.01), HALF], "soil.layers[0].damping_ratio", ">= 0"),
        ([dict(GOOD, damping_ratio=True), HALF], "soil.layers[0].damping_ratio", "number"),
        (
            [GOOD, dict(HALF, compression_wave_speed=400.0)],
            "soil.layers[1].compression_wave_speed",
            "Poisson",
        ),
        (
            [GOOD, dict(HALF, compression_wave_speed=250.0)],
            "soil.layers[1].compression_wave_speed",
            "Poisson",
        ),
        ([HALF, GOOD], "soil.layers[0].thickness", "half-space"),
        ([GOOD, dict(GOOD)], "soil.layers[1].thickness", "half-space"),
        ([], "soil.layers", "at least one"),
    ],
)
def test_bad_layers_are_refused_naming_the_layer(layers, where, words):
    with pytest.raises(ValueError) as err:
        Soil.from_config(layers)
    msg = str(err.value)
    assert where in msg
    assert words in msg


def test_poisson_message_names_value_and_allowed():
    with pytest.raises(ValueError) as err:
        Soil.from_config([GOOD, dict(HALF, compression_wave_speed=400.0)])
    msg = str(err.value)
    assert "400.0" in msg and "[0, 0.5)" in msg and "424.264" in msg  # sqrt(2) * 300


def test_not_a_list_is_refused():
    with pytest.raises(ValueError, match="soil.layers"):
        Soil.from_config(GOOD)  # a mapping, not a list


def test_complex_moduli_sign_convention():
    layer = Layer(None, 200.0, 400.0, 2000.0, 0.05)
    mu0 = 2000.0 * 200.0**2
    m0 = 2000.0 * 400.0**2
    w = np.array([-3.0, 0.0, 3.0])
    mu = layer.shear_modulus(w)
    m = layer.constrained_modulus(w)
    np.testing.assert_allclose(mu, mu0 * np.array([1 - 0.1j, 1.0, 1 + 0.1j]), rtol=1e-15)
    np.testing.assert_allclose(m, m0 * np.array([1 - 0.1j, 1.0, 1 + 0.1j]), rtol=1e-15)
    # e^{+i omega t}: dissipation needs Im(mu) sgn(omega) > 0 -> positive work per cycle
    assert np.all(mu.imag * np.sign(w) >= 0.0)
