"""Track spectra: one-sided G(Omega) [m^2/(rad/m)], their band variances and the stated sigmas."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from hsrdyna.errors import ConfigError
from hsrdyna.physics.irregularity import (
    FRASpectrum,
    GermanSpectrum,
    RandomProfile,
    spectrum_from_key,
)

BAND = (2 * np.pi / 50.0, 2 * np.pi / 1.0)  # lambda = 1-50 m [rad/m]

# sigma [mm] over lambda = 1-50 m as the model states them, with the number of decimals given
STATED = [
    (GermanSpectrum("low"), 1.58, 2),
    (GermanSpectrum("high"), 2.58, 2),
    (FRASpectrum(5), 5.7, 1),
    (FRASpectrum(4), 9.2, 1),
]


@pytest.mark.parametrize(("spectrum", "sigma_mm", "decimals"), STATED, ids=lambda v: str(v))
def test_standard_deviation_over_1_to_50_m_is_the_stated_one(spectrum, sigma_mm, decimals):
    # tolerance: half a unit of the last stated digit (the stated value is the rounded one);
    # both the closed-form integral and the generator's sum_k A_k^2 / 2 (N = 2000) must round
    # to it. A wrong A_v, k, corner or a 2 pi slip changes sigma by far more.
    tol = 0.5 * 10.0**-decimals
    exact = np.sqrt(spectrum.variance(*BAND)) * 1e3
    generated = np.sqrt(RandomProfile(spectrum).harmonic_variance) * 1e3
    assert abs(exact - sigma_mm) <= tol
    assert abs(generated - sigma_mm) <= tol


@pytest.mark.parametrize(
    "spectrum",
    [GermanSpectrum("low"), GermanSpectrum("high")] + [FRASpectrum(c) for c in range(1, 7)],
)
def test_closed_form_variance_equals_the_numerical_integral(spectrum):
    numeric = quad(spectrum, *BAND, limit=200, epsabs=0, epsrel=1e-12)[0]
    assert spectrum.variance(*BAND) == pytest.approx(numeric, rel=1e-9)


def test_formulas_give_the_published_constants_at_one_point():
    om = 0.5  # rad/m
    fra3 = 0.25 * 0.6816e-4 * 0.8245**2 / (om**2 * (om**2 + 0.8245**2))
    german_high = 10.80e-7 * 0.8246**2 / ((om**2 + 0.0206**2) * (om**2 + 0.8246**2))
    assert FRASpectrum(3)(om) == pytest.approx(fra3, rel=1e-14)
    assert GermanSpectrum("high")(om) == pytest.approx(german_high, rel=1e-14)


def test_fra_classes_get_smoother_from_1_to_6_and_1_to_5_are_rougher_than_german():
    # over 1-50 m: FRA 1...6 = 13.7, 12.6, 10.3, 9.15, 5.71, 2.30 mm; German 1.58 / 2.58 mm:
    # classes 1-5 are rougher than the German high-interference line, class 6 lies between
    sig = [np.sqrt(FRASpectrum(c).variance(*BAND)) for c in range(1, 7)]
    assert all(a > b for a, b in zip(sig, sig[1:], strict=False))
    german = [np.sqrt(GermanSpectrum(lv).variance(*BAND)) for lv in ("low", "high")]
    assert min(sig[:5]) > 2 * german[1]
    assert german[0] < sig[5] < german[1]


def test_spectrum_from_key_selects_the_spectrum():
    assert spectrum_from_key("german", "high", None) == GermanSpectrum("high")
    # for FRA the level is ignored (the config's default level stays 'low')
    assert spectrum_from_key("fra", "low", 4) == FRASpectrum(4)


@pytest.mark.parametrize(
    ("args", "key", "allowed"),
    [
        (("gaussian", "low", None), "irregularity.random.spectrum", "'german', 'fra'"),
        (("german", "medium", None), "irregularity.random.level", "'low' or 'high'"),
        (("german", None, None), "irregularity.random.level", "'low' or 'high'"),
        (("german", "low", 3), "irregularity.random.track_class", "must be null"),
        (("fra", "low", None), "irregularity.random.track_class", "1, 2, 3, 4, 5, 6"),
        (("fra", "low", 7), "irregularity.random.track_class", "1, 2, 3, 4, 5, 6"),
        (("fra", "low", 0), "irregularity.random.track_class", "1, 2, 3, 4, 5, 6"),
        (("fra", "low", 4.0), "irregularity.random.track_class", "1, 2, 3, 4, 5, 6"),
        (("fra", "low", True), "irregularity.random.track_class", "1, 2, 3, 4, 5, 6"),
    ],
)
def test_unknown_spectrum_level_or_class_is_refused_naming_the_key(args, key, allowed):
    with pytest.raises(ConfigError) as err:
        spectrum_from_key(*args)
    assert key in str(err.value)
    assert allowed in str(err.value)
