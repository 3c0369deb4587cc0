"""Tests of the verification references and of time domain vs frequency domain."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

import hsrdyna
from hsrdyna import cli, steady, verification
from hsrdyna.vehicle import eigenfrequencies_rigid_rail

CFG = hsrdyna.load_config()


def test_hand_eigenfrequencies_match_code():
    # independent hand derivation (bounce 2x2, pitch 2x2, bogie pitch 2 k1 Lt^2 / Jt');
    # both are exact eigenvalues, so 1e-6 only absorbs rounding
    hand = verification.hand_eigenfrequencies(CFG.vehicle)
    f_hand = np.sort(np.concatenate(list(hand.values())))
    f_code = eigenfrequencies_rigid_rail(CFG.vehicle)
    assert np.allclose(f_code, f_hand, rtol=1e-6, atol=0)
    # bogie pitch by hand: omega^2 = 2 (Ks1/2) Lt^2 / (Jt/2)
    p = CFG.vehicle
    fb = math.sqrt(
        2 * (p.primary_stiffness / 2) * p.wheelbase_half**2 / (p.bogie_pitch_inertia / 2)
    ) / (2 * math.pi)
    assert hand["bogie_pitch"][0] == pytest.approx(fb, rel=1e-12)
    # a different vehicle splits differently: the check is not tuned to the defaults
    other = CFG.replace({"vehicle.bogie_half_distance": 6.0, "vehicle.secondary_stiffness": 9e5})
    f_hand = np.sort(
        np.concatenate(list(verification.hand_eigenfrequencies(other.vehicle).values()))
    )
    assert np.allclose(eigenfrequencies_rigid_rail(other.vehicle), f_hand, rtol=1e-6, atol=0)


def test_fe_static_deflection_converges_to_winkler():
    # Hermite cubics, load at a node: error 4.8e-5 at h = 0.25 m and fourth order (measured
    # 3.96); the tolerances leave a factor 2 margin
    x = np.linspace(-6.0, 6.0, 121)
    EI, k = CFG.track.rail.bending_stiffness, CFG.track.foundation.stiffness
    ref = steady.winkler_deflection(x, 1e5, EI, k)
    errs = []
    for h in (0.25, 0.125):
        w = verification.fe_static_deflection(CFG, 1e5, 0.0, h, x)
        errs.append(np.abs(w - ref).max() / np.abs(ref).max())
    assert errs[0] < 1e-4
    assert 3.5 < math.log2(errs[0] / errs[1]) < 4.5


def test_fit_harmonic_recovers_amplitude_and_phase():
    t = np.linspace(0.0, 1.0, 5001)
    omega = 2 * np.pi * 37.0
    F = 12.0 * np.exp(1j * 0.7)
    signal = 3.0 + np.imag(F * np.exp(1j * omega * t)) + 0.5 * np.sin(2 * omega * t)
    c0, amp = verification.fit_harmonic(t, signal, omega)
    assert c0 == pytest.approx(3.0, abs=1e-9)
    assert amp == pytest.approx(F, rel=1e-9)


def test_csv_sections(tmp_path):
    missing = verification._section_csv(tmp_path / "nope.csv", "t", "w")
    assert missing.passed is None and "Not yet produced" in missing.body
    rows = pd.DataFrame(
        {
            "speed_kmh": [200.0, 300.0],
            "wavelength_m": [1.0, 1.0],
            "amplitude_mm": [0.5, 0.5],
            "wheel": [1, 4],
            "daf_default": [1.5, 1.6],
            "daf_refined": [1.5001, 1.7],
            "rel_diff": [6.7e-5, -0.06],
            "tolerance": [1e-3, 1e-3],
        }
    )
    rows.to_csv(tmp_path / "c.csv", index=False)
    sec = verification._section_csv(tmp_path / "c.csv", "t", "w")
    assert sec.passed is False
    assert sec.body.count("PASS") == 1 and sec.body.count("**FAIL**") == 1
    rows.iloc[:1].to_csv(tmp_path / "c.csv", index=False)
    assert verification._section_csv(tmp_path / "c.csv", "t", "w").passed is True
    # an extra "<p>_tolerance" column bounds the "<p>_..." columns too
    extra = rows.iloc[:1].assign(rms_force_diff=[0.02], rms_tolerance=[0.01])
    extra.to_csv(tmp_path / "c.csv", index=False)
    sec = verification._section_csv(tmp_path / "c.csv", "t", "w")
    assert sec.passed is False and "|rms_force_diff| ≤ rms_tolerance" in sec.body


def test_verify_subcommand_registered(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["verify", "--help"])
    assert exc.value.code == 0
    assert "--outdir" in capsys.readouterr().out


@pytest.mark.parametrize(("speed_kmh", "wavelength_m"), [(400.0, 0.5), (400.0, 2.0), (300.0, 1.0)])
def test_time_domain_matches_frequency_domain(speed_kmh, wavelength_m):
    # a = 0.01 mm: linear regime; 80 m rough zone (38 m fitted with all wheels 20 m inside,
    # >= 19 periods) keeps the runs short. The tolerance is 1 % on the amplitude
    # (measured with the 150 m zone: <= 0.1 %). Wheels 1 and 4 differ by 20 % at 400 km/h,
    # 0.5 m, so a swapped wheel order or phase sign fails; the phase must agree within 1 deg.
    cfg = CFG.replace({"irregularity.rough_length": 80.0})
    ds = hsrdyna.simulate(cfg, speed_kmh=speed_kmh, wavelength_m=wavelength_m, amplitude_mm=0.01)
    td, n_periods = verification.time_domain_amplitudes(ds, cfg, speed_kmh, wavelength_m)
    fd = steady.linear_steady_state(cfg, speed_kmh, wavelength_m, 0.01).force
    assert n_periods >= 19
    for i in (0, 3):
        assert abs(td[i]) == pytest.approx(abs(fd[i]), rel=0.01)
        assert abs(np.degrees(np.angle(td[i] / fd[i]))) < 1.0


def test_extra_csv_tables(tmp_path):
    base = verification._Section("t", "body\n", True)
    table = pd.DataFrame(
        {"variant": ["a x2", "a x0.5"], "max_rel": [1e-4, 5e-3], "tol": [2e-3] * 2}
    )
    table.to_csv(tmp_path / "p.csv", index=False)
    info = verification._with_extra(base, tmp_path / "p.csv", "i", ("max_rel", "tol"), counts=False)
    assert info.passed is True and "**no**" in info.body and "Information only" in info.body
    strict = verification._with_extra(base, tmp_path / "p.csv", "i", ("max_rel", "tol"))
    assert strict.passed is False and "**FAIL**" in strict.body
    assert verification._with_extra(base, tmp_path / "none.csv", "i") is base
