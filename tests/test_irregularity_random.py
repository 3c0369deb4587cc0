"""The random profile generator of the contract: variance, PSD shape, seeds, accuracy, input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import welch

from hsrdyna.errors import ConfigError
from hsrdyna.physics.irregularity import (
    FRASpectrum,
    GermanSpectrum,
    RandomProfile,
    check_wavelength_resolved,
    estimate_psd,
    random_profile_from_mapping,
)

GERMAN_HIGH = GermanSpectrum("high")


def beat_length(p: RandomProfile) -> float:
    """2 pi / dOmega [m]: over it the harmonics' difference frequencies are orthogonal."""
    return 2 * np.pi / p.wavenumber_step


def contract_eta(spectrum, seed, start, length, taper, lmin, lmax, n, x):
    """The generator written out literally from the contract (independent of the module)."""
    om_min, om_max = 2 * np.pi / lmax, 2 * np.pi / lmin
    d_om = (om_max - om_min) / n
    om = om_min + (np.arange(1, n + 1) - 0.5) * d_om
    amp = np.sqrt(2 * spectrum(om) * d_om)
    phi = np.random.default_rng(seed).uniform(0, 2 * np.pi, n)
    s = x - start
    total = np.array([np.sum(amp * np.cos(om * si + phi)) for si in s])
    d = np.minimum(s, length - s)
    w = np.where(d < taper, (1 - np.cos(np.pi * np.clip(d, 0, taper) / taper)) / 2, 1.0)
    return np.where((s >= 0) & (s <= length), w * total, 0.0)


def test_profile_is_the_contract_sum_with_taper_and_zero_outside():
    p = RandomProfile(FRASpectrum(5), seed=11, start=20.0, length=60.0, taper=5.0, harmonics=300)
    x = np.array([10.0, 20.0, 21.0, 24.9, 25.0, 50.0, 77.5, 80.0, 80.1, 95.0])
    want = contract_eta(FRASpectrum(5), 11, 20.0, 60.0, 5.0, 1.0, 50.0, 300, x)
    np.testing.assert_allclose(p.exact(x), want, rtol=0, atol=1e-15)
    # the fast (interpolated) evaluation within its stated bound
    assert np.max(np.abs(p(x) - want)) <= p.interpolation_error_bound
    assert p(np.array([20.0, 80.0])).tolist() == [0.0, 0.0]  # the taper starts and ends at 0
    assert p.extent == (20.0, 80.0)


def test_seed_zero_german_low_gives_the_recorded_track():
    # golden numbers of the default generator (seed 0, German low, 1-50 m, N = 2000, starting
    # at 20 m, 100 m long, 5 m taper): the same in any implementation of the contract
    p = RandomProfile(GermanSpectrum("low"), seed=0)
    x = np.array([25.0, 50.0, 73.3, 117.0])
    recorded = [
        0.0012613794569419309,
        -0.002066933496200381,
        -0.0005990034336373185,
        0.0007733661776683497,
    ]
    np.testing.assert_allclose(p.exact(x), recorded, rtol=1e-11, atol=0)


@pytest.mark.parametrize("spectrum", [GermanSpectrum("low"), FRASpectrum(4)], ids=str)
def test_ensemble_variance_sum_of_a_k_squared_over_2_is_the_band_integral(spectrum):
    # the variance over the random phases at any x is exactly sum A_k^2 / 2, the midpoint rule
    # of integral G dOmega; its error is O(dOmega^2): measured 6.1e-5 (German) and 6.4e-5 (FRA)
    # relative at N = 2000, far inside the 1 % required
    p = RandomProfile(spectrum)
    assert p.harmonic_variance == pytest.approx(p.band_variance, rel=1e-2)
    assert p.harmonic_variance == pytest.approx(p.band_variance, rel=2e-4)


@pytest.mark.parametrize("seed", [0, 3, 8])
def test_variance_of_one_realisation_before_the_taper_is_the_band_integral(seed):
    # the spatial mean square of one untapered realisation over m whole beat lengths
    # 2 pi / dOmega (sampled uniformly, 32768 points per beat): the cross terms of the
    # difference frequencies vanish exactly there, only the sum-frequency terms remain, of
    # order 1 / (2 Omega_min m L_beat): measured max 0.85 % over seeds 0-9 at m = 1, 0.21 % at m = 4
    # (8.2 km, used here); tolerance 1 % as required
    p0 = RandomProfile(GERMAN_HIGH, seed=seed, start=0.0, length=100.0, taper=0.0)
    length = 4 * beat_length(p0)
    p = RandomProfile(GERMAN_HIGH, seed=seed, start=0.0, length=length, taper=0.0)
    x = np.arange(4 * 32768) * (length / (4 * 32768))
    eta = p(x)
    assert np.var(eta) == pytest.approx(p.band_variance, rel=1e-2)


@pytest.mark.parametrize("spectrum", [GERMAN_HIGH, FRASpectrum(5)], ids=str)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_welch_estimate_follows_g_in_every_octave_of_the_mid_band(spectrum, seed):
    # Welch (scipy.signal.welch, scaling='density') returns a one-sided PSD S(f) in
    # m^2/(cycle/m) of f [cycle/m]; G(Omega) = S(f) / (2 pi) at Omega = 2 pi f, since
    # G dOmega = S df. Mid band: the four octaves lambda = 2-4, 4-8, 8-16, 16-32 m (a factor
    # 2 and 1.56 inside the band edges 1 m and 50 m, so the window's leakage across the edges,
    # where G drops to 0, stays outside). Per octave, the power sum_bins G_welch vs sum_bins G.
    # Realisation: 2 beat lengths (4.1 km) at 1/16 m, Hann segments of 512 m (bins of
    # 0.0123 rad/m: 16 in the lowest octave). Measured worst deviation over 20 seeds: 11 %
    # (20 % with one beat length), so the required +-25 % holds with margin; a slip of 2 pi
    # (a factor 6.3) or of the slope fails.
    p0 = RandomProfile(spectrum, seed=seed, start=0.0, length=100.0, taper=0.0)
    p = RandomProfile(spectrum, seed=seed, start=0.0, length=2 * beat_length(p0), taper=0.0)
    h = 1 / 16
    eta = p(np.arange(0.0, p.length, h))
    f, s_f = welch(eta, fs=1 / h, nperseg=8192)
    omega, g_welch = 2 * np.pi * f, s_f / (2 * np.pi)
    for lam_long in (32.0, 16.0, 8.0, 4.0):
        band = (omega >= 2 * np.pi / lam_long) & (omega < 2 * np.pi / (lam_long / 2))
        ratio = g_welch[band].sum() / spectrum(omega[band]).sum()
        assert abs(ratio - 1) <= 0.25, f"octave {lam_long / 2:g}-{lam_long:g} m: {ratio:.3f}"


def test_same_seed_gives_a_bitwise_identical_profile():
    x = np.linspace(15.0, 130.0, 5001)
    a = RandomProfile(GERMAN_HIGH, seed=42)
    b = RandomProfile(GERMAN_HIGH, seed=42)
    assert a(x).tobytes() == b(x).tobytes()
    assert a.exact(x).tobytes() == b.exact(x).tobytes()
    assert a == b
    assert RandomProfile(GERMAN_HIGH, seed=43)(x).tobytes() != a(x).tobytes()


def test_different_seeds_give_uncorrelated_profiles():
    # Statistic: the Pearson correlation of two untapered realisations over one beat length
    # (2.04 km; beyond it the harmonic sum nearly repeats, so a longer track adds nothing).
    # For independent phases it has mean 0 and standard deviation 1 / sqrt(2 N_eff) with
    # N_eff = (sum A_k^2)^2 / sum A_k^4 = 85 harmonics' worth for these spectra (the long
    # waves dominate): 0.077 per pair. No generator following the contract can keep every
    # single pair below 0.05 (seeds 0-19 reach 0.22); what independence implies, and is
    # tested, is that the mean over the 190 pairs of seeds 0-19 is within 0.05 of 0 (its own
    # standard error is about 0.006) and that the spread is the independent-track value
    # within 20 %. A generator reusing phases across seeds fails both.
    ps = [
        RandomProfile(GERMAN_HIGH, seed=s, start=0.0, length=2040.0, taper=0.0, grid_spacing=0.25)
        for s in range(20)
    ]
    x = np.arange(0.0, 2040.0, 0.25)  # the grid nodes: exact values
    corr = np.corrcoef(np.array([p(x) for p in ps]))[np.triu_indices(20, 1)]
    a2 = ps[0].amplitudes ** 2
    expected_rms = np.sqrt(np.sum(a2**2) / 2) / np.sum(a2)
    assert abs(corr.mean()) < 0.05
    assert np.sqrt(np.mean(corr**2)) == pytest.approx(expected_rms, rel=0.2)
    # and the phases themselves (the generator's random numbers) are uncorrelated pair by pair
    ph = np.array([p.phases for p in ps])
    phase_corr = np.corrcoef(ph)[np.triu_indices(20, 1)]
    assert np.max(np.abs(phase_corr)) < 0.1  # 1/sqrt(2000) = 0.022 per pair: 4.5 sigma


def test_interpolation_error_is_within_its_bound_and_tiny():
    # cubic Hermite on the exact grid (h = lambda_min / 32): |error| <= h^4/384 sum A_k Omega_k^4,
    # 1.5e-8 m for FRA 4 (sigma 9.2 mm); measured 10x below the bound
    p = RandomProfile(FRASpectrum(4), seed=5, start=0.0, length=1000.0, taper=0.0)
    x = np.random.default_rng(0).uniform(0.0, 1000.0, 4000)
    err = np.max(np.abs(p(x) - p.exact(x)))
    assert err <= p.interpolation_error_bound
    assert p.interpolation_error_bound < 2e-6 * np.sqrt(p.harmonic_variance)
    # on the grid nodes the stored values are the exact sum
    nodes = np.arange(0, 64) * p.spacing
    np.testing.assert_allclose(p(nodes), p.exact(nodes), rtol=0, atol=1e-15)


def test_grid_of_a_1_km_zone_is_small_and_evaluation_handles_any_shape():
    p = RandomProfile(GERMAN_HIGH, seed=1, start=20.0, length=1000.0)
    values, slopes = p.grid
    assert values.nbytes + slopes.nbytes < 600_000  # 16 bytes per node, 32 001 nodes
    pos = 20.0 + np.arange(300)[:, None] * 0.1 + np.array([0.0, -3.0, -18.7, -21.7])
    out = p(pos)
    assert out.shape == pos.shape
    np.testing.assert_array_equal(out[:, 1], p(pos[:, 1]))


def test_random_profile_from_the_config_mapping():
    p = random_profile_from_mapping(
        {"spectrum": "fra", "level": "low", "track_class": 5, "seed": 3, "length": 200.0}
    )
    assert p.spectrum == FRASpectrum(5)
    assert (p.seed, p.length, p.harmonics, p.taper) == (3, 200.0, 2000, 5.0)
    with pytest.raises(ConfigError, match="unknown key"):
        random_profile_from_mapping({"spectrum": "german", "sed": 3})


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"seed": -1}, "irregularity.random.seed"),
        ({"seed": 1.0}, "irregularity.random.seed"),
        ({"seed": True}, "irregularity.random.seed"),
        ({"seed": "3"}, "irregularity.random.seed"),
        ({"wavelength_min": 50.0}, "irregularity.random.wavelength_min"),
        ({"wavelength_min": 60.0}, "irregularity.random.wavelength_min"),
        ({"wavelength_min": 0.0}, "irregularity.random.wavelength_min"),
        ({"wavelength_max": float("inf")}, "irregularity.random.wavelength_max"),
        ({"harmonics": 0}, "irregularity.random.harmonics"),
        ({"harmonics": 20.5}, "irregularity.random.harmonics"),
        ({"harmonics": False}, "irregularity.random.harmonics"),
        ({"taper": -1.0}, "irregularity.random.taper"),
        ({"taper": 50.1}, "irregularity.random.taper"),
        ({"length": 0.0}, "irregularity.random.length"),
        ({"length": float("nan")}, "irregularity.random.length"),
        ({"start": float("nan")}, "irregularity.random.start"),
        ({"grid_spacing": 0.5}, "grid_spacing"),
    ],
)
def test_bad_generator_input_is_refused_naming_the_key(kwargs, key):
    with pytest.raises(ConfigError) as err:
        RandomProfile(GERMAN_HIGH, **kwargs)
    assert str(err.value).startswith(key + " = ")


def test_a_spectrum_name_instead_of_a_spectrum_is_refused():
    with pytest.raises(ConfigError, match=r"irregularity.random.spectrum = 'german': must be"):
        RandomProfile("german")


def test_taper_of_exactly_half_the_length_is_allowed():
    p = RandomProfile(GERMAN_HIGH, length=10.0, taper=5.0)
    assert p(np.array([25.0])) != 0.0


def test_wavelength_shorter_than_4_fine_elements_is_refused_with_the_limit():
    check_wavelength_resolved(1.0, 0.25)
    with pytest.raises(ConfigError, match=r"wavelength_min = 0.9 m.*>= 1 m"):
        check_wavelength_resolved(0.9, 0.25)


def test_estimate_psd_is_welch_converted_to_rad_per_m():
    p = RandomProfile(GERMAN_HIGH, seed=9, start=0.0, length=1500.0, taper=0.0)
    h = 1 / 16
    eta = p(np.arange(0.0, 1500.0, h))
    omega, g = estimate_psd(eta, h, segment_length=256.0)
    f, s_f = welch(eta, fs=16.0, nperseg=4096)
    np.testing.assert_array_equal(omega, 2 * np.pi * f)
    np.testing.assert_allclose(g, s_f / (2 * np.pi), rtol=1e-15)
    # Parseval: the estimate integrates (d Omega) to the sample variance (Hann, density)
    assert np.sum(g) * (omega[1] - omega[0]) == pytest.approx(np.var(eta), rel=0.05)


@pytest.mark.parametrize("taper", [5.0, 0.0])
def test_compiled_evaluation_is_the_numpy_one_bitwise(taper):
    """The time stepping's compiled loop (kernels.profile.hermite_profile, through
    solver.chunks.irregularity_chunk) gives numpy's element-wise formula bit for bit: inside,
    on the tapers, at the zone's ends and grid points, and outside on both sides."""
    from hsrdyna.kernels import loader

    p = RandomProfile(GERMAN_HIGH, seed=7, start=20.0, length=400.0, taper=taper)
    rng = np.random.default_rng(11)
    x = np.concatenate(
        [
            rng.uniform(-30.0, 450.0, 40000),
            np.linspace(19.0, 27.0, 8001),  # the first taper and the start
            np.linspace(413.0, 421.0, 8001),  # the last taper and the end
            20.0 + p.spacing * np.arange(0, 3000, 7),  # grid points
            [20.0, 420.0, np.nextafter(20.0, 0.0), np.nextafter(420.0, 1e3), -1e9, 1e9],
        ]
    )
    by_numpy = p.untapered(x) * p.taper_weight(x - 20.0)
    values, slopes = p.grid
    out = np.full(x.size, np.nan)
    k = loader.load_kernels()
    k.hermite_profile(*p.hermite_arguments(), x, out)
    assert out.tobytes() == by_numpy.tobytes()
    assert p(x).tobytes() == by_numpy.tobytes()  # __call__ (in blocks)
    nan = np.array([np.nan])
    k.hermite_profile(values, slopes, p.spacing, 20.0, 400.0, taper, nan, out[:1])
    assert np.isnan(out[0])  # not a number in, not a number out (the caller refuses it)
