"""Tests of the verification checks, their report and the workflow that produces it."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import hsrdyna
from hsrdyna import steady, verification
from hsrdyna.errors import ConfigError
from hsrdyna.physics.vehicle import eigenfrequencies_rigid_rail
from hsrdyna.verification import checks, report, settings, tables

ROOT = Path(__file__).resolve().parents[1]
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


def _comparison_table(**extra) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "speed_kmh": [200.0, 300.0],
            "wavelength_m": [1.0, 1.0],
            "amplitude_mm": [0.5, 0.5],
            "wheel": [1, 4],
            "daf_default": [1.5, 1.6],
            "daf_refined": [1.5001, 1.7],
            "rel_diff": [6.7e-5, -0.06],
            "tolerance": [1e-3, 1e-3],
            **extra,
        }
    )


def test_comparison_check_fails_the_row_out_of_tolerance():
    check = checks.comparison_check(_comparison_table())
    assert check.row_passed == (True, False) and check.passed is False
    assert checks.comparison_check(_comparison_table().iloc[:1]).passed is True
    # an extra "<p>_tolerance" column bounds the "<p>_..." columns too
    extra = _comparison_table().iloc[:1].assign(rms_force_diff=[0.02], rms_tolerance=[0.01])
    check = checks.comparison_check(extra)
    assert check.passed is False and ("rms_force_diff", "rms_tolerance") in check.bounds
    # a table without the contract's columns cannot pass
    check = checks.comparison_check(_comparison_table().drop(columns=["tolerance"]))
    assert check.passed is False and check.missing_columns == ("tolerance",)


def test_comparison_section_marks_rows_and_missing_tables():
    paths = {name: f"data/{name}" for name in tables.DATA_FILES}
    sec = report.convergence_section(checks.comparison_check(_comparison_table()), None, paths)
    assert sec.passed is False
    assert sec.body.count("| PASS |") == 1 and sec.body.count("**FAIL**") == 1
    missing = report.convergence_section(None, None, paths)
    assert missing.passed is None and "Not yet produced" in missing.body
    extra = _comparison_table().iloc[:1].assign(rms_force_diff=[0.02], rms_tolerance=[0.01])
    sec = report.window_section(checks.comparison_check(extra), None, paths)
    assert sec.passed is False and "|rms_force_diff| ≤ rms_tolerance" in sec.body


def test_window_parameters_inform_but_do_not_decide():
    paths = {name: f"data/{name}" for name in tables.DATA_FILES}
    good = checks.comparison_check(_comparison_table().iloc[:1])
    params = pd.DataFrame(
        {"variant": ["a x2", "a x0.5"], "max_rel": [1e-4, 5e-3], "tol": [2e-3] * 2}
    )
    info = checks.bound_check(params, "max_rel", "tol", decides=False)
    assert info.row_passed == (True, False)
    sec = report.window_section(good, info, paths)
    assert sec.passed is True and "**no**" in sec.body and "Information only" in sec.body
    strict = checks.bound_check(params, "max_rel", "tol")
    sec = report.window_section(good, strict, paths)
    assert sec.passed is False and "**FAIL**" in sec.body
    assert checks.bound_check(params, "max_rel", "absent").passed is None


def test_comparison_rows_follow_the_one_column_contract():
    case = settings.BASE_CASE.kwargs
    row = tables.comparison_row(case, 4, 2.02, 2.0, 0.01, rms=0.5)
    assert list(row)[: len(tables.COMPARISON_COLUMNS)] == list(tables.COMPARISON_COLUMNS)
    assert row["rel_diff"] == pytest.approx(0.01) and row["rms"] == 0.5
    # the published tables carry the contract; the benchmarks take it from the package
    for name in (tables.CONVERGENCE_DAF, tables.WINDOW_VS_FIXED):
        cols = list(pd.read_csv(ROOT / "docs" / "data" / name, nrows=1).columns)
        assert cols[: len(tables.COMPARISON_COLUMNS)] == list(tables.COMPARISON_COLUMNS)
    for script in (ROOT / "benchmarks").glob("*.py"):
        text = script.read_text(encoding="utf-8")
        assert "COLUMNS = " not in text and '"daf_refined",' not in text, script.name


def test_domain_checks_import_neither_renderer_nor_matplotlib():
    code = (
        "import sys\n"
        "import hsrdyna.verification.checks, hsrdyna.verification.studies\n"
        "import hsrdyna.verification.time_domain, hsrdyna.verification.tables\n"
        "bad = [m for m in sys.modules if m.startswith('matplotlib') or m in\n"
        "       ('hsrdyna.verification.report', 'hsrdyna.verification.figures')]\n"
        "assert not bad, bad\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


@pytest.fixture(scope="module")
def closed_form() -> report.VerificationData:
    """The closed-form checks at the defaults, no study tables."""
    return report.gather(CFG, {})


def test_closed_form_checks_pass_at_the_defaults(closed_form):
    d = closed_form
    assert d.winkler.passed and d.moving_load.passed and d.receptance.passed
    assert d.vehicle.passed
    # measured: FE error 4.8e-5 at h = 0.25 m (load at a node), order 3.96
    assert d.winkler.error("node", 0.25) < 1e-4
    assert 3.5 < d.winkler.observed_order < 4.5
    assert d.moving_load.refused.refused.all()


def test_closed_form_checks_fail_when_the_tolerance_is_below_the_error():
    # the verdicts depend on the numbers: tolerances below the measured errors fail
    assert not checks.winkler_check(CFG, tolerance=1e-6).passed
    assert not checks.winkler_check(CFG, order_bounds=(4.5, 5.0)).passed
    # residues vs Fourier integral measured 1.2e-8 to 1.8e-8
    assert not checks.moving_load_check(CFG, damped_tolerance=1e-9).passed
    soft = CFG.replace({"vehicle.primary_stiffness": 2.0e6})
    modes = checks.vehicle_check(soft).modes
    assert not np.allclose(modes.code_Hz, checks.vehicle_check(CFG).modes.code_Hz)


def test_report_builds_each_section_from_its_data(closed_form):
    text = report.build_report(closed_form, "pytest", "0")
    titles = [line for line in text.splitlines() if line.startswith("## ")]
    assert titles[0] == "## Summary" and len(titles) == 10  # 8: tracks, 9: discrete
    assert "| 9. Discrete track: supports, window and sections | PASS |" in text
    assert "| 5. Time domain vs frequency domain, small amplitude | not yet produced |" in text
    assert "| 8. Real-track kinds: random profile, dipped joint, wheel flat | not yet" in text
    assert "| 6. DAF convergence in time step and mesh | not yet produced |" in text
    assert "| 1. Static rail deflection: finite elements vs Winkler | PASS |" in text
    assert "MODEL.md" not in text


def _td_table(rel_diff: float, h: float = 0.25) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "fine_element_size": [h, h],
            "time_step": [CFG.solver.time_step] * 2,
            "speed_kmh": [200.0, 200.0],
            "wavelength_m": [1.0, 1.0],
            "amplitude_mm": [0.01, 0.01],
            "wheel": [1, 4],
            "frequency_Hz": [55.6, 55.6],
            "F_fd_N": [1000.0, 1000.0],
            "F_td_N": [1000.0 * (1 + rel_diff), 1000.0],
            "rel_diff": [rel_diff, 0.0],
            "phase_diff_deg": [0.1, -0.2],
            "n_periods": [100, 100],
            "tolerance": [0.01, 0.01],
            "pass": [rel_diff <= 0.01, True],
        }
    )


def test_td_fd_check_is_decided_by_the_default_setting_only():
    coarse = _td_table(0.05, h=0.5)
    good = checks.td_fd_check(pd.concat([coarse, _td_table(0.001)]), CFG)
    assert good.passed and len(good.default) == 2
    assert list(good.sensitivity().n_within) == [1, 2]
    assert set(good.curve.wheel) == {1, 2, 3, 4} and (good.curve.F_fd_N > 0).all()
    assert not checks.td_fd_check(_td_table(0.02), CFG).passed
    with pytest.raises(ValueError, match="configured fine element size"):
        checks.td_fd_check(coarse, CFG)
    sec = report.td_fd_section(good, "f.png")
    assert sec.passed is True and "0.100 %" in sec.body and "5.000 %" in sec.body


def test_settings_reject_bad_values_naming_the_key(tmp_path):
    assert settings.read_settings(ROOT / "config" / "verification.yaml") == (
        settings.VerificationSettings()
    )
    s = settings.VerificationSettings()
    assert settings.settings_from_dict(s.to_dict()) == s
    with pytest.raises(ConfigError, match=r"verification\.cases\[0\]"):
        settings.settings_from_dict({"cases": [[200, 1.0]]})
    with pytest.raises(ConfigError, match=r"verification\.td_fd_speeds_kmh"):
        settings.settings_from_dict({"td_fd_speeds_kmh": [-100]})
    with pytest.raises(ConfigError, match=r"verification\.speeds: unknown key"):
        settings.settings_from_dict({"speeds": [1]})
    with pytest.raises(ConfigError, match="no such file"):
        settings.read_settings(tmp_path / "absent.yaml")


def _snakemake(workdir: Path, *args: str) -> subprocess.CompletedProcess:
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        *args,
        "--configfile",
        str(ROOT / "tests" / "data" / "tiny.yaml"),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=workdir, timeout=600)
    assert proc.returncode == 0, f"{' '.join(cmd)}:\n{proc.stdout}\n{proc.stderr}"
    return proc


@pytest.mark.slow
def test_workflow_regenerates_the_report_from_nothing(tmp_path):
    # a copy of the workflow without docs/, results/ or logs/; one cheap case and one
    # time-domain case (tests/data/verification_tiny.yaml) at tiny.yaml's coarse time step
    for name in ("Snakefile", "workflow", "config"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, tmp_path / name, symlinks=False)
        else:
            shutil.copy(src, tmp_path / name)
    shutil.copy(
        ROOT / "tests" / "data" / "verification_tiny.yaml",
        tmp_path / "config" / "verification.yaml",
    )
    # the default target does not run the verification
    stats = _snakemake(tmp_path, "-n").stdout.split("Job stats:")[1].split("total")[0]
    assert "solve_0" in stats and "verification" not in stats
    _snakemake(tmp_path, "--cores", "2", "verification")
    docs = tmp_path / "docs"
    text = (docs / "verification.md").read_text(encoding="utf-8")
    assert "not yet produced" not in text and "Generated by `snakemake" in text
    for name in report.FIGURE_FILES.values():
        assert (docs / "figures" / name).stat().st_size > 0
    for name in tables.DATA_FILES:
        assert len(pd.read_csv(docs / "data" / name)) > 0, name
    conv = pd.read_csv(docs / "data" / tables.CONVERGENCE_DAF)
    assert list(conv.columns) == list(tables.COMPARISON_COLUMNS) and list(conv.wheel) == [1, 4]
    assert (tmp_path / "logs" / "verification" / "report.log").is_file()
    assert (tmp_path / "results" / "verification" / "td_vs_fd" / "h0.25_dt1.csv").is_file()
    assert not list(docs.rglob("*.tmp"))
    # rerunning does nothing
    assert "Nothing to be done" in _snakemake(tmp_path, "-n", "verification").stdout
