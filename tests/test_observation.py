"""Observation outputs: band spectra, convergence of ground force and accelerations, the car
body's bounce frequency (numbers measured in docs/verification.md, "Trains and observation
outputs")."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eig
from scipy.signal import periodogram

import hsrdyna
from hsrdyna.model.build import build_model
from hsrdyna.outputs.observation import split_observation
from hsrdyna.outputs.octave import (
    ACCELERATION_REFERENCE,
    FORCE_REFERENCE,
    band_centres,
    spectra_dataset,
    third_octave_levels,
)
from hsrdyna.physics.vehicle import half_vehicle
from hsrdyna.solver.newmark import integrate


def test_band_centres_are_iec_base_10():
    fc = band_centres(0.85, 1200.0)
    assert fc[0] == pytest.approx(1.0) and fc[-1] == pytest.approx(1000.0)
    np.testing.assert_allclose(fc[1:] / fc[:-1], 10**0.1)
    assert 31.6227766 == pytest.approx(fc[np.argmin(np.abs(fc - 31.6))])


def test_band_levels_of_a_tone_put_its_power_in_its_band():
    fs, T = 4000.0, 4.0
    t = np.arange(int(fs * T)) / fs
    y = 2.0 * np.sin(2 * np.pi * 100.0 * t)  # mean square 2 N^2
    sp = third_octave_levels(y, fs, FORCE_REFERENCE)
    k = np.argmin(np.abs(sp.centre - 100.0))
    assert sp.level[k] == pytest.approx(10 * np.log10(2.0), abs=0.01)
    # Parseval: the bands together hold the whole mean square
    assert np.nansum(sp.mean_square) == pytest.approx(2.0, rel=1e-3)
    assert np.nanmax(np.delete(sp.level, k)) < sp.level[k] - 30


def test_unresolved_low_bands_are_nan():
    y = np.random.default_rng(0).standard_normal(1000)
    sp = third_octave_levels(y, 1000.0, ACCELERATION_REFERENCE, f_min=0.5)
    assert np.isnan(sp.level[0]) and np.isfinite(sp.level[-1])


def test_spectra_dataset_states_its_reference():
    ds = hsrdyna.simulate(
        hsrdyna.load_config(overrides={"train.cars": 2, "output.observation_points": [30.0]}),
        speed_kmh=200.0,
        wavelength_m=1.0,
        amplitude_mm=0.5,
        progress=False,
    )
    sp = spectra_dataset(ds)
    assert sp.ground_force_level.attrs["reference_value"] == "1 N"
    assert sp.car_body_acceleration_level.attrs["reference_value"] == "1e-6 m s-2"
    assert sp.ground_force_level.dims == ("band", "point")
    assert np.nanmax(sp.ground_force_level.values) > 60.0


def _peaks(dt, h):
    cfg = hsrdyna.load_config(
        overrides={
            "output.observation_points": [30.0, 35.0],
            "train.cars": 2,
            "solver.time_step": dt,
            "track.mesh.fine_element_size": h,
            "output.sample_interval": None,
        }
    )
    r = integrate(build_model(cfg, 200.0, 1.0, 0.5))
    o = split_observation(r.observation, 2, 2)
    return {
        k: np.abs(getattr(o, k)).max(axis=0)
        for k in (
            "ground_force",
            "rail_acceleration",
            "car_body_acceleration",
            "bogie_acceleration",
        )
    }


def test_ground_force_and_accelerations_converge_in_dt_and_h():
    """Measured (docs/verification.md): dt/4 with h/2 moves the peaks by 0.13 % (ground
    force), 1.5 % (rail acceleration), 0.01 % (car body and bogies)."""
    base, fine = _peaks(5e-5, 0.25), _peaks(1.25e-5, 0.125)
    rel = {k: np.abs(base[k] / fine[k] - 1).max() for k in base}
    assert rel["ground_force"] < 0.01
    assert rel["rail_acceleration"] < 0.02
    assert rel["car_body_acceleration"] < 0.02
    assert rel["bogie_acceleration"] < 0.02


def _damped_bounce_frequency(vehicle) -> float:
    """Damped frequency [Hz] of the car body's bounce mode, wheels held (state space)."""
    idx = np.arange(6)
    M, C, K = (A[np.ix_(idx, idx)] for A in (vehicle.M, vehicle.C, vehicle.K))
    n = idx.size
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam, vec = eig(A)
    up = lam.imag > 0
    lam, vec = lam[up], vec[:n, up]
    share = np.abs(vec[0]) / np.linalg.norm(vec, axis=0)
    return float(np.abs(lam[np.argmax(share)].imag) / (2 * np.pi))


def test_car_body_spectrum_peaks_at_its_bounce_frequency():
    cfg = hsrdyna.load_config(overrides={"scenario.run_out": 400.0, "output.sample_interval": 1e-3})
    m = build_model(cfg, 100.0, 1.0, 0.5)
    r = integrate(m)
    a = split_observation(r.observation, 0, 1).car_body_acceleration[:, 0]
    t = r.time
    free = t > (m.irregularity.extent[1] + 15.0) / m.speed  # after the rough zone
    f, p = periodogram(a[free] - a[free].mean(), fs=1 / (t[1] - t[0]), window="hann")
    low = (f > 0.2) & (f < 5.0)
    peak = f[low][np.argmax(p[low])]
    fb = _damped_bounce_frequency(half_vehicle(cfg.vehicle))
    assert abs(peak - fb) <= 1.5 * f[1], (peak, fb, f[1])
