"""Verification of the real-track kinds: convergence in dt and h, the dipped joint against the
British Rail P2 formula, the wheel flat against speed, and the report section."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hsrdyna
from hsrdyna.verification import tables
from hsrdyna.verification.beam_checks import fe_static_deflection
from hsrdyna.verification.report import tracks_section
from hsrdyna.verification.track_checks import p2_formula, track_point_model, tracks_check
from hsrdyna.verification.track_studies import (
    LONG_DIPPED_JOINT,
    TRACKS_CONVERGENCE_TOLERANCE,
    dipped_joint_study,
    tracks_convergence,
    wheel_flat_study,
)


@pytest.fixture(scope="module")
def cfg():
    return hsrdyna.load_config()


def test_track_stiffness_is_the_fe_point_stiffness(cfg):
    tm = track_point_model(cfg)
    w0 = fe_static_deflection(cfg, 1e5, 0.0, 0.25, np.array([0.0]))[0]
    assert tm.stiffness == pytest.approx(1e5 / -w0, rel=1e-3)


def test_track_mass_and_damping_are_the_receptance_to_first_order(cfg):
    # D(omega) = 8 EI lambda^3, lambda^4 = (k + i omega c - m omega^2) / (4 EI)
    rail, fd = cfg.track.rail, cfg.track.foundation
    ei = rail.bending_stiffness

    def dyn(omega: float) -> complex:
        lam4 = (fd.stiffness + 1j * omega * fd.damping - rail.mass_per_length * omega**2) / (4 * ei)
        return 8 * ei * lam4**0.75

    tm = track_point_model(cfg)
    omega = 2.0  # rad/s, well below every resonance
    d = dyn(omega)
    assert d.imag / omega == pytest.approx(tm.damping, rel=1e-2)
    # the real part: Kt - omega^2 (Mt - (3/32) Kt c^2 / k^2), the damping's second-order term
    apparent = tm.mass - 3 / 32 * tm.stiffness * (fd.damping / fd.stiffness) ** 2
    assert (tm.stiffness - d.real) / omega**2 == pytest.approx(apparent, rel=1e-2)


def test_p2_formula_by_hand(cfg):
    tm = track_point_model(cfg)
    mu, mt, kt, ct = tm.unsprung_mass, tm.mass, tm.stiffness, tm.damping
    hand = 46e3 + 0.004 * 50.0 * math.sqrt(mu / (mu + mt)) * (
        1 - math.pi * ct / (4 * math.sqrt(kt * (mu + mt)))
    ) * math.sqrt(kt * mu)
    assert p2_formula(46e3, 0.004, 50.0, tm) == pytest.approx(hand, rel=1e-14)


def test_new_kinds_converge_in_time_step_and_mesh(cfg):
    """dt/4 and h/2 change no DAF by more than 1 % (measured: at most 0.56 %, the flat)."""
    table = tracks_convergence(cfg)
    assert set(table.case) == {"random German high, 30 m", "dipped joint", "wheel flat"}
    assert (table.rel_diff <= TRACKS_CONVERGENCE_TOLERANCE).all(), table
    assert tracks_check(cfg, table).passed


def test_long_dipped_joint_follows_the_p2_formula(cfg):
    """With 6 m ramps the peak is within 1 to 2.5 % of P2 at every speed (measured); 4 %."""
    table = dipped_joint_study(cfg, speeds_kmh=(100.0, 300.0), joints=(LONG_DIPPED_JOINT,))
    assert (np.abs(table.ratio - 1) < 0.04).all(), table[["speed_kmh", "ratio"]]
    assert not table.contact_loss.any()


def test_wheel_flat_impact_peaks_between_low_and_high_speed(cfg):
    """Measured 20-300 km/h: the largest impact at 160 km/h (229 kN)."""
    table = wheel_flat_study(cfg, speeds_kmh=(40.0, 160.0, 300.0))
    peak = dict(zip(table.speed_kmh, table.peak_N, strict=True))
    assert peak[160.0] > 1.2 * peak[300.0] and peak[160.0] > 2 * peak[40.0]
    assert table.set_index("speed_kmh").contact_loss.to_dict() == {
        40.0: False,
        160.0: True,
        300.0: True,
    }


def test_tracks_section_reports_pass_fail_and_the_information(cfg):
    import pandas as pd

    conv = pd.DataFrame(
        [
            {
                "speed_kmh": 300.0,
                "wavelength_m": np.nan,
                "amplitude_mm": np.nan,
                "wheel": 1,
                "daf_default": 2.0,
                "daf_refined": 2.1,
                "rel_diff": 0.0476,
                "tolerance": 0.01,
                "case": "random",
            },
        ]
    )
    flat = pd.DataFrame(
        [
            {
                "speed_kmh": v,
                "flat_length_m": 0.05,
                "flat_depth_m": 3.4e-4,
                "P0_N": 46710.0,
                "peak_N": p,
                "min_N": 0.0,
                "daf": p / 46710.0,
                "contact_loss": True,
                "contact_loss_fraction": 0.01,
            }
            for v, p in ((100.0, 1.5e5), (160.0, 2.0e5))
        ]
    )
    check = tracks_check(cfg, conv, None, flat)
    assert not check.passed
    paths = {name: name for name in tables.DATA_FILES}
    figs = {"tracks_p2": "p2.png", "tracks_flat": "flat.png"}
    section = tracks_section(check, paths, figs)
    assert section.passed is False and "**FAIL**" in section.body
    assert "200.0 kN at 160 km/h" in section.body
    assert "Not yet produced" in section.body  # the dipped-joint table is absent
    assert tracks_section(None, paths, figs).passed is None
