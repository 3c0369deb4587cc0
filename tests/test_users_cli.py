"""Issue 23, a new user's first hour: several ``--config`` files combine in order, global
options anywhere, ``| head`` without a traceback, the run header names the train and support."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from hsrdyna.cli import main
from hsrdyna.config.loader import load_config

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "tiny.yaml"
#: a quick case: a short run on the continuous track
QUICK = [
    "--set",
    "scenario.run_out=1.0",
    "--set",
    "irregularity.rough_length=2.0",
    "--set",
    "solver.time_step=2e-4",
]


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT / "src")}


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@pytest.fixture
def two_files(tmp_path):
    first = _write(
        tmp_path / "first.yaml",
        "train: {cars: 2}\ntrack: {foundation: {stiffness: 8.0e+7, damping: 1.0e+5}}\n",
    )
    second = _write(tmp_path / "second.yaml", "track: {foundation: {stiffness: 9.0e+7}}\n")
    return first, second


def test_load_config_combines_files_in_order_later_keys_winning(two_files):
    first, second = two_files
    cfg = load_config([first, second])
    assert cfg.train.cars == 2  # only in the first file: kept
    assert cfg.track.foundation.stiffness == 9.0e7  # in both: the later wins
    assert cfg.track.foundation.damping == 1.0e5  # nested sections merged key by key
    assert load_config([second, first]).track.foundation.stiffness == 8.0e7
    assert load_config([first]) == load_config(first)


def test_cli_two_configs_both_count(two_files, capsys):
    first, second = two_files
    code = main(
        ["run", "--config", str(first), "--config", str(second), "--speed-kmh", "200"]
        + ["--wavelength-m", "1", "--amplitude-mm", "0.5", *QUICK]
    )
    out = capsys.readouterr().out
    assert code == 0
    header = out.splitlines()[1]
    assert "train of 2 cars" in header and "support continuous" in header, out
    wheel_lines = [x for x in out.splitlines() if x.strip()[:1].isdigit() and len(x.split()) == 6]
    assert len(wheel_lines) == 8


def test_run_header_names_vehicle_support_and_cars(capsys):
    code = main(
        ["run", "--speed-kmh", "200", "--wavelength-m", "1", "--amplitude-mm", "0.5", *QUICK]
        + ["--set", "vehicle.car_body_mass=30000"]
    )
    header = capsys.readouterr().out.splitlines()[1]
    assert code == 0
    assert header.startswith("train of 1 car: car body 30 t"), header
    assert "support continuous" in header


def test_repeated_configfile_on_a_snakemake_command_line():
    from hsrdyna.study.configfiles import all_cli_configfiles, configfiles_in_argv

    argv = ["snakemake", "-n", "--configfile", "a.yaml", "b.yaml", "--configfile=c.yaml", "-p"]
    assert configfiles_in_argv(argv) == [Path("a.yaml"), Path("b.yaml"), Path("c.yaml")]
    start = Path("/somewhere")
    kept = [start / "c.yaml"]
    assert all_cli_configfiles(kept, ["snakemake", "--configfile", "c.yaml"]) == kept


def test_snakemake_repeated_configfile_combines_in_order(tmp_path):
    named = _write(tmp_path / "named.yaml", "study: {name: multi_cfg, speeds_kmh: [150]}\n")
    speed = _write(tmp_path / "speed.yaml", "study: {speeds_kmh: [250]}\n")
    cmd = [sys.executable, "-m", "snakemake", "-n", "-s", str(ROOT / "Snakefile")]
    cmd += ["-d", str(tmp_path / "wd")]
    for f in (TINY, named, speed):
        cmd += ["--configfile", str(f)]
    proc = subprocess.run(
        cmd, capture_output=True, text=True, cwd=ROOT, env=_env(), timeout=300, check=False
    )
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, text
    assert "results/multi_cfg/cases/speed_kmh~250" in text  # both the name and the speed
    assert "speed_kmh~150" not in text  # the later file won


@pytest.mark.parametrize(
    "argv",
    [
        ["-q", "run"],
        ["run", "-q"],
        ["run", "--quiet"],
    ],
)
def test_quiet_before_or_after_the_subcommand(argv, tmp_path, capsys):
    out = tmp_path / "case.nc"
    code = main(
        [*argv, "--speed-kmh", "200", "--wavelength-m", "1", "--amplitude-mm", "0.5", *QUICK]
        + ["--output", str(out)]
    )
    assert code == 0 and out.is_file()
    assert "wrote" not in capsys.readouterr().err


def test_verbose_after_the_subcommand(capsys):
    from hsrdyna.cli import build_parser

    assert build_parser().parse_args(["critical-speed", "-v"]).verbosity == 1
    assert build_parser().parse_args(["-v", "critical-speed"]).verbosity == 1
    assert build_parser().parse_args(["critical-speed"]).verbosity == 0


@pytest.mark.parametrize("option", ["--config", "--set", "--json", "--output=x.nc"])
def test_subcommand_option_before_the_subcommand_says_where_it_belongs(option, capsys):
    code = main([option, "value", "run", "--speed-kmh", "200"])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1
    name = option.split("=")[0]
    assert f"{name} belongs after the subcommand (hsrdyna run {name} ...)" in err, err


@pytest.mark.parametrize(
    "args",
    [["critical-speed", "--json"], ["config-reference"], ["-q", "critical-speed", "--json"]],
)
@pytest.mark.parametrize("n", [0, 10])
def test_head_closing_the_pipe_prints_no_traceback(args, n):
    cmd = [sys.executable, "-m", "hsrdyna.cli", *args]
    shell = " ".join(cmd) + f" | head -c {n}"
    proc = subprocess.run(
        ["bash", "-c", shell + "; exit ${PIPESTATUS[0]}"],
        capture_output=True,
        text=True,
        env=_env(),
        timeout=120,
        check=False,
    )
    assert len(proc.stdout) == n
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr, proc.stderr
    assert proc.returncode in (0, 141)


# ---- item 1: --set track.support=discrete alone runs ---------------------------------------
@pytest.mark.parametrize(
    ("spacing", "fine", "reinjection"),
    [(0.6, 0.2, 1.2), (0.65, 0.65 / 3, 1.3), (0.5, 0.25, 1.0), (0.2, 0.2, 1.0)],
)
def test_discrete_support_alone_chooses_the_mesh(spacing, fine, reinjection, caplog):
    import logging

    with caplog.at_level(logging.INFO, logger="hsrdyna"):
        cfg = load_config(
            None, {"track.support": "discrete", "track.sleepers.spacing": str(spacing)}
        )
    assert cfg.track.mesh.fine_element_size == pytest.approx(fine, rel=1e-12)
    assert cfg.track.mesh.fine_element_size <= 0.25
    assert cfg.solver.reinjection_interval == pytest.approx(reinjection, rel=1e-12)
    if fine != 0.25 or reinjection != 1.0:
        assert "unset keys follow the support" in caplog.text


def test_discrete_support_explicit_values_are_still_checked():
    from hsrdyna.errors import ConfigError

    with pytest.raises(ConfigError, match="track.mesh.fine_element_size' = 0.25"):
        load_config(None, {"track.support": "discrete", "track.mesh.fine_element_size": 0.25})
    with pytest.raises(ConfigError, match="solver.reinjection_interval' = 1 m"):
        load_config(None, {"track.support": "discrete", "solver.reinjection_interval": 1.0})
    # explicit values that fit are kept as given
    cfg = load_config(
        None,
        {
            "track.support": "discrete",
            "track.mesh.fine_element_size": 0.3,
            "solver.reinjection_interval": 0.6,
        },
    )
    assert (cfg.track.mesh.fine_element_size, cfg.solver.reinjection_interval) == (0.3, 0.6)
    # the continuous track keeps its defaults
    cfg = load_config(None, {})
    assert (cfg.track.mesh.fine_element_size, cfg.solver.reinjection_interval) == (0.25, 1.0)


def test_discrete_support_from_a_config_file(tmp_path):
    f = _write(tmp_path / "d.yaml", "track:\n  support: discrete\n")
    cfg = load_config(f)
    assert cfg.track.mesh.fine_element_size == pytest.approx(0.2)


def test_cli_discrete_alone_with_random_track_runs_and_says_what_was_chosen(capsys):
    code = main(
        ["run", "--set", "track.support=discrete", "--set", "irregularity.kind=random"]
        + ["--set", "scenario.run_out=1", "--set", "solver.time_step=2e-4", "--speed-kmh", "300"]
    )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "track.mesh.fine_element_size = 0.2 m" in captured.err
    assert "solver.reinjection_interval = 1.2 m" in captured.err
    assert "support discrete" in captured.out


def test_snakemake_discrete_alone(tmp_path):
    disc = _write(tmp_path / "disc.yaml", "track: {support: discrete}\nstudy: {name: d_only}\n")
    cmd = [sys.executable, "-m", "snakemake", "-n", "-s", str(ROOT / "Snakefile")]
    cmd += ["-d", str(tmp_path / "wd"), "--configfile", str(TINY), str(disc)]
    proc = subprocess.run(
        cmd, capture_output=True, text=True, cwd=ROOT, env=_env(), timeout=300, check=False
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "results/d_only/cases/" in proc.stdout + proc.stderr
    # a value the user's file gives is checked there too
    bad = _write(
        tmp_path / "bad.yaml", "track: {support: discrete, mesh: {fine_element_size: 0.25}}\n"
    )
    proc = subprocess.run(
        [*cmd, str(bad)], capture_output=True, text=True, cwd=ROOT, env=_env(), timeout=300
    )
    assert proc.returncode != 0
    assert "track.mesh.fine_element_size" in proc.stdout + proc.stderr


# ---- item 11: physically impossible input refused with the reason -------------------------
@pytest.mark.parametrize(
    ("overrides", "fragment"),
    [
        (
            {"irregularity.wheel_flats": "[{wheel: 1, length: 0.95, first_contact: 30}]"},
            "wheel_flats[0].length' = 0.95 m: a flat is a chord",
        ),
        (
            {
                "vehicle.wheel_radius": "0.3",
                "irregularity.wheel_flats": "[{wheel: 2, length: 0.6, first_contact: 30}]",
            },
            "diameter 2R = 0.6 m",
        ),
        (
            {"track.support": "discrete", "track.sleepers.pad_stiffness": "0"},
            "'track.sleepers.pad_stiffness' = 0: the rail rests on nothing",
        ),
        (
            {"track.support": "discrete", "track.sleepers.ballast_stiffness": "0"},
            "'track.sleepers.ballast_stiffness' = 0: the sleepers rest on nothing",
        ),
        (
            {"track.support": "discrete", "track.sleepers.subgrade_stiffness": "0"},
            "subgrade_stiffness' = 0: the ballast masses rest on nothing",
        ),
        (
            {"irregularity.kind": "random", "irregularity.random.taper": "0"},
            "'irregularity.random.taper' = 0: the random zone would start and end with a step",
        ),
        (
            {"train.cars": "2", "train.car_length": "21.7"},
            "not longer than the wheelbase span",
        ),
    ],
)
def test_impossible_input_is_refused_with_the_reason(overrides, fragment, capsys):
    from hsrdyna.errors import ConfigError

    with pytest.raises(ConfigError, match=re.escape(fragment)):
        load_config(None, overrides)
    sets = [a for k, v in overrides.items() for a in ("--set", f"{k}={v}")]
    code = main(["run", *sets, "--speed-kmh", "200", "--wavelength-m", "1", "--amplitude-mm", "1"])
    err = capsys.readouterr().err
    assert code == 2 and fragment in " ".join(err.split()), err
    assert "Traceback" not in err


def test_a_section_without_support_is_refused():
    from hsrdyna.errors import ConfigError

    with pytest.raises(ConfigError, match=r"sections\[0\].sleepers.pad_stiffness' = 0"):
        load_config(
            None,
            {
                "track.support": "discrete",
                "track.sections": "[{start: 40, end: 60, sleepers: {pad_stiffness: 0}}]",
            },
        )


def test_flat_within_the_chord_still_runs():
    cfg = load_config(
        None, {"irregularity.wheel_flats": "[{wheel: 1, length: 0.05, first_contact: 30}]"}
    )
    assert cfg.irregularity.wheel_flats[0].length == 0.05


def test_implausible_daf_is_warned_in_the_output(capsys):
    import warnings

    from hsrdyna import simulate
    from hsrdyna.errors import ImplausibleResultWarning

    args = ["--speed-kmh", "200", "--wavelength-m", "1", "--amplitude-mm", "30", *QUICK]
    code = main(["run", *args])
    captured = capsys.readouterr()
    assert code == 0
    line = [x for x in captured.err.splitlines() if "implausible" in x]
    assert len(line) == 1 and line[0].startswith("hsrdyna: warning: implausible result: DAF =")
    quick = {"scenario.run_out": 1.0, "irregularity.rough_length": 2.0, "solver.time_step": 2e-4}
    cfg = load_config(None, quick)
    with pytest.warns(ImplausibleResultWarning, match=r"DAF = .* \(> 20\)"):
        simulate(cfg, speed_kmh=200, wavelength_m=1.0, amplitude_mm=30.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleResultWarning)
        simulate(cfg, speed_kmh=200, wavelength_m=1.0, amplitude_mm=0.5)  # no warning


# ---- item 14: seeds are integers -----------------------------------------------------------
@pytest.mark.parametrize("value", ["3.0", "1e30", "1.0e+2", 7.0])
def test_float_seeds_are_refused(value, capsys):
    from hsrdyna.errors import ConfigError

    with pytest.raises(ConfigError, match="irregularity.random.seed' = .*: a seed is"):
        load_config(None, {"irregularity.random.seed": value})
    code = main(
        ["run", "--set", "irregularity.kind=random", "--set", f"irregularity.random.seed={value}"]
        + ["--speed-kmh", "300"]
    )
    assert code == 2 and "a seed is a non-negative integer" in capsys.readouterr().err


def test_float_seed_in_a_config_file_and_a_study_axis(tmp_path):
    from hsrdyna.errors import ConfigError

    f = _write(tmp_path / "s.yaml", "irregularity: {kind: random, random: {seed: 2.0}}\n")
    with pytest.raises(ConfigError, match="a seed is"):
        load_config(f)
    assert load_config(None, {"irregularity.random.seed": "12345678901234567890"})


@pytest.mark.parametrize(
    ("overrides", "fragment"),
    [
        (
            {"irregularity.kind": "random", "irregularity.random.length": "5000"},
            "the random zone to irregularity.random.start + length = 5020 m",
        ),
        (
            {"track.sections": "[{start: 40, end: 9000, foundation: {stiffness: 1.0e+8}}]"},
            "track.sections[0] to 9000 m",
        ),
        (
            {"irregularity.defects": "[{kind: dip, position: 7000, depth: 0.001, length: 2}]"},
            "irregularity.defects[0] (dip) to 7001 m",
        ),
        ({"irregularity.rough_length": "6000"}, "the sinusoidal zone to"),
    ],
)
def test_run_length_refusal_names_what_set_it(overrides, fragment):
    from hsrdyna import simulate
    from hsrdyna.errors import ConfigError

    cfg = load_config(None, overrides)
    sinus = cfg.irregularity.kind == "sinusoidal"
    with pytest.raises(ConfigError, match="solver.max_steps") as info:
        simulate(
            cfg,
            speed_kmh=10,
            wavelength_m=1.0 if sinus else None,
            amplitude_mm=0.5 if sinus else None,
        )
    assert fragment in str(info.value)
    if "sinusoidal" not in fragment:
        assert "rough_length" not in str(info.value)


# ---- item 12: never lose a finished run ---------------------------------------------------
CASE = ["--speed-kmh", "200", "--wavelength-m", "1", "--amplitude-mm", "0.5", *QUICK]


@pytest.mark.parametrize(
    ("target", "fragment"),
    [
        ("/proc/self/case.nc", "/proc"),
        ("/proc/self/status", "/proc"),
        ("/sys/kernel/case.nc", "/sys"),
        ("/dev/shm_not_there/x/case.nc", "/dev"),
    ],
)
def test_output_on_a_pseudo_filesystem_is_refused_before_the_run(target, fragment, capsys):
    from hsrdyna.errors import ConfigError
    from hsrdyna.fileio import check_output_path

    with pytest.raises(ConfigError, match=re.escape(fragment)):
        check_output_path(target, "--output")
    code = main(["run", *CASE, "--output", target])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and fragment in err, err


def test_output_that_is_an_input_is_refused(tmp_path, capsys):
    cfg_file = _write(tmp_path / "in.yaml", "scenario: {run_out: 1.0}\n")
    before = cfg_file.read_bytes()
    code = main(["run", *CASE, "--config", str(cfg_file), "--output", str(cfg_file)])
    err = capsys.readouterr().err
    assert code == 2 and "is the input file" in err
    assert cfg_file.read_bytes() == before
    # the measured profile itself, through another spelling of its path
    prof = tmp_path / "p.csv"
    prof.write_text("x_m,eta_m\n" + "".join(f"{20 + i * 0.1:.1f},0.0\n" for i in range(200)))
    before = prof.read_bytes()
    sets = ["--set", "irregularity.kind=profile", "--set", f"irregularity.profile.file={prof}"]
    code = main(["profile", *sets, "--output", str(tmp_path / "." / "p.csv")])
    err = capsys.readouterr().err
    assert code == 2 and "is the input file" in err, err
    assert prof.read_bytes() == before


def test_a_failed_write_after_the_run_says_so_in_one_line(tmp_path, monkeypatch, capsys):
    import errno

    import xarray as xr

    def full(self, path, *a, **k):
        with open(path, "wb") as fh:
            fh.write(b"partial")
        raise OSError(errno.ENOSPC, "No space left on device")

    def full_direct(variables, coords, attrs, path):  # hsrdyna.outputs.ncfile's writer
        full(None, path)

    def full_streamed(contents, placeholders, scratch, time, path):  # hsrdyna run --output's
        full(None, path)

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full)
    monkeypatch.setattr("hsrdyna.outputs.ncfile._write", full_direct)
    monkeypatch.setattr("hsrdyna.outputs.streamed.write_streamed", full_streamed)
    code = main(["run", *CASE, "--output", str(tmp_path / "case.nc")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert err.splitlines()[-1].startswith("hsrdyna: error: could not write")
    assert "No space left on device" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", ["study-summary", "figures"])
def test_summary_and_figures_without_results_give_one_line(command, tmp_path, capsys):
    code = main([command, "--results", str(tmp_path / "none")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "no results to read" in err and "daf.parquet does not exist" in err


@pytest.mark.parametrize(("spacing", "fragment"), [("1000", "fewer than"), ("1e-9", "more than")])
def test_profile_sample_count_refused_before_writing(spacing, fragment, tmp_path, capsys):
    out = tmp_path / "p.csv"
    code = main(
        ["profile", "--set", "irregularity.kind=random", "--output", str(out)]
        + ["--spacing", spacing]
    )
    err = capsys.readouterr().err
    assert code == 2 and fragment in err, err
    assert not out.exists()


# ---- item 10: a study notices changed inputs; Python strings are strings --------------------
def _profile_study(tmp_path: Path) -> tuple[Path, Path]:
    import numpy as np

    x = np.arange(20.0, 32.0001, 0.05)
    eta = 1e-4 * np.sin(2 * np.pi * x / 1.5)
    prof = tmp_path / "prof.csv"
    prof.write_text(
        "x_m,eta_m\n" + "".join(f"{a:.17g},{b:.17g}\n" for a, b in zip(x, eta, strict=True))
    )
    cfg = _write(
        tmp_path / "cfg.yaml",
        f"irregularity: {{kind: profile, profile: {{file: {prof}}}}}\n"
        "scenario: {run_out: 1.0}\nsolver: {time_step: 2.0e-4}\n"
        "output: {sample_interval: 1.0e-3, snapshot_times: []}\nstudy: {speeds_kmh: [300]}\n",
    )
    return prof, cfg


def test_a_study_notices_a_changed_profile_file(tmp_path, capsys):
    from hsrdyna.study.membership import StaleCaseFileError, check_case_file

    prof, cfg_file = _profile_study(tmp_path)
    res = tmp_path / "res"
    base = ["study-solve", "--config", str(cfg_file), "--results", str(res)]
    assert main(base) == 0
    case_file = res / "cases" / "speed_kmh~300.nc"
    assert case_file.is_file()
    assert main([*base, "--missing"]) == 0  # unchanged: kept
    capsys.readouterr()
    lines = prof.read_text().splitlines()
    lines[50] = lines[50].split(",")[0] + ",0.0002"
    prof.write_text("\n".join(lines) + "\n")
    # the Python API
    with pytest.raises(StaleCaseFileError, match="has changed"):
        check_case_file(case_file, load_config(cfg_file))
    # the CLI: --missing refuses the stale file in one line; a plain solve reruns it
    assert main([*base, "--missing"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "was solved with the profile file" in err
    assert main(base) == 0
    check_case_file(case_file, load_config(cfg_file))  # current again
    prof.unlink()
    with pytest.raises(StaleCaseFileError, match="is gone"):
        check_case_file(case_file, load_config(cfg_file))


def test_the_workflow_refuses_a_stale_case_file(tmp_path):
    prof, cfg_file = _profile_study(tmp_path)
    res = tmp_path / "wd" / "results"
    assert main(["study-solve", "--config", str(cfg_file), "--results", str(res)]) == 0
    lines = prof.read_text().splitlines()
    lines[10] = lines[10].split(",")[0] + ",0.0003"
    prof.write_text("\n".join(lines) + "\n")
    cmd = [sys.executable, "-m", "snakemake", "-n", "-s", str(ROOT / "Snakefile")]
    cmd += ["-d", str(tmp_path / "wd"), "--configfile", str(cfg_file)]
    proc = subprocess.run(
        cmd, capture_output=True, text=True, cwd=ROOT, env=_env(), timeout=300, check=False
    )
    assert proc.returncode != 0
    assert "was solved with the profile file" in proc.stdout + proc.stderr


@pytest.mark.parametrize("name", ["null", "2024", "true", "1e3"])
def test_python_strings_are_strings_where_a_string_is_expected(name, tmp_path, monkeypatch):
    from hsrdyna.errors import ConfigError

    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match=f"'{re.escape(name)}'") as info:
        from hsrdyna import simulate

        simulate(
            load_config(None, {"irregularity.kind": "profile", "irregularity.profile.file": name}),
            speed_kmh=300,
        )
    assert (
        "cannot be read" in str(info.value)
        or "No such file" in str(info.value)
        or ("not found" in str(info.value) or "does not exist" in str(info.value))
    ), str(info.value)
    prof, _ = _profile_study(tmp_path)
    prof.rename(tmp_path / name)
    cfg = load_config(None, {"irregularity.kind": "profile", "irregularity.profile.file": name})
    assert cfg.irregularity.profile.file == name
    assert load_config(None, {"study.name": name}).study.name == name
    # on the command line the value is YAML: null there is None
    from hsrdyna.cli.common import parse_set

    assert load_config(None, parse_set(["study.name=null"])).study.name is None


# ---- item 9: run size counts everything, bounded allocations ------------------------------
def _actual(cfg) -> tuple[int, int]:
    from hsrdyna.model.build import build_model

    model = build_model(cfg, 300.0, 1.0, 0.5)
    dofs = model.layout.n_dof if model.layout is not None else model.mesh.n_dof
    return dofs, model.n_steps


@pytest.mark.parametrize(
    "overrides",
    [
        {},
        {"train.cars": 3},
        {"track.support": "discrete"},
        {"train.cars": 2, "track.support": "discrete"},
        {"solver.mode": "fixed", "track.support": "discrete"},
    ],
)
def test_run_size_counts_the_train_window_and_discrete_dofs(overrides):
    import numpy as np

    from hsrdyna.model.limits import bytes_per_sample, estimate_run_size
    from hsrdyna.physics.train import train_layout
    from hsrdyna.physics.vehicle import half_vehicle

    cfg = load_config(None, {**overrides, "scenario.run_out": 1.0})
    d = np.asarray(train_layout(cfg, half_vehicle(cfg.vehicle, 9.81)).wheel_offsets)
    actual, n_steps = _actual(cfg)
    size = estimate_run_size(cfg, 300.0, d, n_steps)
    assert abs(size.rail_dofs - actual) <= 0.02 * actual, (size.rail_dofs, actual)
    cars = int(cfg.train.cars)
    assert bytes_per_sample(cfg) == 8 * (1 + 16 * cars + 3 * cars)


def test_history_bytes_count_every_wheel_and_observation_point():
    from hsrdyna import simulate
    from hsrdyna.model.limits import bytes_per_sample

    cfg = load_config(
        None,
        {
            "train.cars": 2,
            "output.observation_points": "[30.0, 31.0]",
            "scenario.run_out": 1.0,
            "irregularity.rough_length": 2.0,
            "solver.time_step": 2e-4,
            "output.sample_interval": 1e-3,
        },
    )
    ds = simulate(cfg, speed_kmh=300, wavelength_m=1.0, amplitude_mm=0.5)
    per_sample = sum(
        ds[v].size // ds.sizes["time"] for v in ds.data_vars if ds[v].dims[:1] == ("time",)
    )
    per_sample += 1  # the time coordinate
    assert bytes_per_sample(cfg) == 8 * per_sample


def test_a_train_over_the_memory_limit_is_refused_before_the_run():
    from hsrdyna import simulate
    from hsrdyna.errors import ConfigError

    # one car fits in 3 MiB, two cars do not (6 MiB): the wheels of every car count
    base = {"output.sample_interval": "null", "scenario.run_out": 1.0}
    one = load_config(None, {**base, "output.max_memory_mb": 3})
    from hsrdyna.model.build import check_model

    check_model(one, 300.0, 1.0, 0.5)
    with pytest.raises(ConfigError, match="output.max_memory_mb"):
        simulate(
            load_config(None, {**base, "output.max_memory_mb": 3, "train.cars": 2}),
            speed_kmh=300,
            wavelength_m=1.0,
            amplitude_mm=0.5,
        )


def test_a_million_case_grid_is_refused_in_seconds(tmp_path, capsys):
    import time

    speeds = list(range(100, 1100))
    lams = [round(0.1 + i * 0.001, 4) for i in range(1000)]
    f = _write(
        tmp_path / "big.yaml",
        f"study:\n  speeds_kmh: {speeds}\n  wavelengths_m: {lams}\n  amplitudes_mm: [0.5]\n",
    )
    axes = _write(
        tmp_path / "axes.yaml",
        "study:\n  speeds_kmh: [100, 200]\n  axes:\n"
        f"    track.foundation.stiffness: {[1e7 + i * 1e4 for i in range(1000)]}\n"
        f"    vehicle.wheel_radius: {[round(0.4 + i * 1e-4, 5) for i in range(500)]}\n",
    )
    for cfg_file, n in ((f, "1,000,000"), (axes, "16,000,000")):
        t0 = time.perf_counter()
        code = main(["study-grid", "--config", str(cfg_file)])
        elapsed = time.perf_counter() - t0
        err = capsys.readouterr().err
        assert code == 2 and f"the study grid has {n} cases" in err, err
        assert elapsed < 15, elapsed


def test_harmonics_bounded_before_allocation(capsys):
    from hsrdyna.errors import ConfigError

    with pytest.raises(ConfigError, match="irregularity.random.harmonics' = 100,000,000"):
        load_config(None, {"irregularity.kind": "random", "irregularity.random.harmonics": 10**8})
    code = main(
        ["profile", "--set", "irregularity.kind=random"]
        + ["--set", "irregularity.random.harmonics=1000000000"]
    )
    assert code == 2 and "terms, more than" in capsys.readouterr().err


def test_huge_profile_file_refused_before_reading(tmp_path):
    from hsrdyna.errors import ConfigError
    from hsrdyna.physics.irregularity.measured import read_profile_csv

    f = tmp_path / "huge.csv"
    with open(f, "wb") as fh:
        fh.write(b"x_m,eta_m\n")
        fh.truncate(300 * 2**20)  # sparse: no disk space used
    with pytest.raises(ConfigError, match="300 MiB, more than 256 MiB"):
        read_profile_csv(f)


# ---- item 4: every example config runs as its header says ---------------------------------
EXAMPLES = sorted((ROOT / "config" / "examples").glob("*.yaml"))


def _header(path: Path) -> str:
    lines = []
    for line in path.read_text().splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("# "))
    return "\n".join(lines)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_header_has_no_merge_note_and_names_its_study(path):
    text = path.read_text()
    assert "at the merge" not in text and "Integrator" not in text
    if "snakemake" in _header(path):
        cfg = load_config(path)
        assert cfg.study.name == path.stem or cfg.study.name, path


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_cases_pass_every_check(path):
    from hsrdyna.model.build import check_model
    from hsrdyna.study import study_grid

    header = _header(path)
    cfg = load_config(path)
    if "snakemake" in header:
        grid = study_grid(cfg)
        for case in (grid[0], grid[-1]):
            check_model(case.config(cfg), case.speed_kmh, case.wavelength_m, case.amplitude_mm)
    for match in re.finditer(r"hsrdyna run --config (\S+) --speed-kmh (\S+)", header):
        assert (ROOT / match.group(1)).resolve() == path.resolve()
        sinus = cfg.irregularity.kind == "sinusoidal"
        check_model(cfg, float(match.group(2)), 1.0 if sinus else None, 0.5 if sinus else None)


@pytest.mark.slow
@pytest.mark.parametrize(
    "path", [p for p in EXAMPLES if "snakemake" in _header(p)], ids=lambda p: p.stem
)
def test_example_study_plans_with_snakemake(path, tmp_path):
    cmd = [sys.executable, "-m", "snakemake", "-n", "--cores", "2", "-s", str(ROOT / "Snakefile")]
    cmd += ["-d", str(tmp_path), "--configfile", str(path)]
    proc = subprocess.run(
        cmd, capture_output=True, text=True, cwd=ROOT, env=_env(), timeout=300, check=False
    )
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]


# ---- item 13: study names checked the same way everywhere, too long refused ---------------
@pytest.mark.parametrize("name", ["a" * 101, "x" * 300, "bad name", "-x", "cases"])
def test_study_name_refused_alike_from_config_and_set(name, tmp_path, capsys):
    f = _write(tmp_path / "n.yaml", f"study: {{name: '{name}'}}\n")
    code_file = main(["study-grid", "--config", str(f)])
    err_file = capsys.readouterr().err
    code_set = main(["study-grid", "--set", f"study.name={name}"])
    err_set = capsys.readouterr().err
    assert code_file == code_set == 2
    assert "config key 'study.name'" in err_file and "config key 'study.name'" in err_set
    assert err_file == err_set


def test_study_name_of_100_characters_is_fine():
    assert load_config(None, {"study.name": "n" * 100}).study.name == "n" * 100


def test_snakemake_refuses_a_too_long_study_name(tmp_path):
    f = _write(tmp_path / "n.yaml", f"study: {{name: {'z' * 200}}}\n")
    cmd = [sys.executable, "-m", "snakemake", "-n", "-s", str(ROOT / "Snakefile")]
    cmd += ["-d", str(tmp_path / "wd"), "--configfile", str(TINY), str(f)]
    proc = subprocess.run(
        cmd, capture_output=True, text=True, cwd=ROOT, env=_env(), timeout=300, check=False
    )
    assert proc.returncode != 0
    assert "study.name" in proc.stdout + proc.stderr


# ---- item 7: what a case has, in the CLI summary; Config's repr; progress in Jupyter --------
def test_summary_shows_cars_and_observation_points(capsys):
    code = main(
        ["run", *CASE, "--set", "train.cars=2", "--set", "output.observation_points=[30, 35.5]"]
    )
    out = capsys.readouterr().out
    assert code == 0
    lines = out.splitlines()
    car = lines.index(next(x for x in lines if x.split()[:2] == ["car", "wheels"]))
    assert lines[car + 1].split()[:2] == ["1", "1-4"] and lines[car + 2].split()[:2] == ["2", "5-8"]
    pts = next(i for i, x in enumerate(lines) if "peak ground force" in x)
    assert [x.split()[0] for x in lines[pts + 1 : pts + 3]] == ["30.00", "35.50"]
    assert all(float(v) > 0 for x in lines[pts + 1 : pts + 3] for v in x.split()[1:])


def test_config_repr_is_one_readable_line():
    text = repr(load_config(None, {"track.support": "discrete", "train.cars": 3}))
    assert "\n" not in text and len(text) < 300
    assert "train of 3 car(s)" in text and "track discrete (sleepers 0.6 m)" in text
    assert "irregularity sinusoidal" in repr(load_config())


def test_progress_bar_draws_in_a_notebook(monkeypatch):
    import io
    import types

    from hsrdyna.solver.progress import ProgressBar

    OutStream = type("OutStream", (io.StringIO,), {"__module__": "ipykernel.iostream"})
    monkeypatch.setitem(sys.modules, "ipykernel", types.ModuleType("ipykernel"))
    stream = OutStream()
    bar = ProgressBar(1e-4, 80.0, stream=stream, delay=0.0)
    assert bar.enabled
    bar(50, 100)
    bar(100, 100)
    assert "100.0%" in stream.getvalue()
    assert not ProgressBar(1e-4, 80.0, stream=io.StringIO()).enabled


def test_pass_figure_is_a_subcommand():
    from hsrdyna.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert "pass-figure" in sub.choices


# ---- item 6: output.variables chooses what is stored ---------------------------------------
QUICK_CFG = {"scenario.run_out": 1.0, "irregularity.rough_length": 2.0, "solver.time_step": 2e-4}
KEPT = {"static_wheel_load", "daf", "max_contact_force", "min_contact_force", "contact_loss"}


def test_output_variables_default_stores_todays_set_and_records_nothing_new():
    from hsrdyna import simulate

    cfg = load_config(None, QUICK_CFG)
    assert cfg.output.variables is None
    ds = simulate(cfg, speed_kmh=300, wavelength_m=1.0, amplitude_mm=0.5)
    assert {"contact_force", "wheel_displacement", "rail_deflection_snapshot"} <= set(ds)
    assert "variables" not in ds.attrs["config"]  # existing studies' case files stay current


@pytest.mark.parametrize("keep", [[], ["contact_force"], ["ground_force", "bogie_acceleration"]])
def test_output_variables_keeps_only_those_and_always_the_daf(keep):
    from hsrdyna import simulate

    cfg = load_config(
        None, {**QUICK_CFG, "output.variables": keep, "output.observation_points": [30.0]}
    )
    ds = simulate(cfg, speed_kmh=300, wavelength_m=1.0, amplitude_mm=0.5)
    assert set(ds.data_vars) == KEPT | {"contact_loss_fraction"} | set(keep)
    full = simulate(load_config(None, QUICK_CFG), speed_kmh=300, wavelength_m=1.0, amplitude_mm=0.5)
    assert ds["daf"].values.tobytes() == full["daf"].values.tobytes()


def test_output_variables_on_the_command_line_makes_a_small_file(tmp_path, capsys):
    small, big = tmp_path / "small.nc", tmp_path / "big.nc"
    assert main(["run", *CASE, "--set", "output.variables=[]", "--output", str(small)]) == 0
    assert main(["run", *CASE, "--output", str(big)]) == 0
    assert small.stat().st_size < big.stat().st_size / 2
    from hsrdyna.errors import ConfigError

    with pytest.raises(ConfigError, match="output.variables"):
        load_config(None, {"output.variables": ["daf_typo"]})


def test_a_study_without_histories_still_makes_its_table(tmp_path):
    import pandas as pd

    f = _write(
        tmp_path / "s.yaml",
        "scenario: {run_out: 1.0}\nirregularity: {rough_length: 2.0}\n"
        "solver: {time_step: 2.0e-4}\noutput: {variables: []}\n"
        "study: {speeds_kmh: [300], wavelengths_m: [1.0], amplitudes_mm: [0.5, 1.0]}\n",
    )
    res = tmp_path / "res"
    assert main(["study-solve", "--config", str(f), "--results", str(res)]) == 0
    assert main(["study-table", "--config", str(f), "--results", str(res)]) == 0
    table = pd.read_parquet(res / "daf.parquet")
    assert len(table) == 2 and table["daf_max"].notna().all() if "daf_max" in table else True


# ---- item 5: a named study's report describes that study -----------------------------------
def _render_report(config: dict) -> str:
    import jinja2
    from docutils.core import publish_parts

    class Snakemake:
        pass

    Snakemake.config = config
    text = (ROOT / "workflow" / "report" / "workflow.rst").read_text()
    rendered = jinja2.Environment().from_string(text).render(snakemake=Snakemake)
    publish_parts(rendered, writer_name="html")  # valid reStructuredText, as the report needs
    return " ".join(rendered.split())


def test_report_describes_the_default_study():
    from hsrdyna.study.configfiles import read_config_files

    text = _render_report(read_config_files([ROOT / "config" / "config.yaml"]))
    assert "(the default study)" in text
    assert "31 speeds x 4 wavelengths x 4 amplitudes" in text
    assert "results/daf.parquet" in text and "results/summary.md" in text


def test_report_describes_a_named_axis_study_on_random_track():
    from hsrdyna.study.configfiles import read_config_files

    cfg = read_config_files(
        [ROOT / "config" / "config.yaml", ROOT / "config" / "examples" / "random_track.yaml"]
    )
    text = _render_report(cfg)
    name = cfg["study"]["name"]
    assert f"hsrdyna study {name}:" in text
    assert f"results/{name}/daf.parquet" in text and f"results/{name}/summary.md" in text
    assert "irregularity.kind = random" in text and "wavelengths" not in text
    assert "values of irregularity.random.seed" in text
    assert f"results/{name}/daf_stats.parquet" in text and "Eisenmann" in text
    # the level is an axis of names: no figure against it; the seed's is the statistics
    assert "DAF statistics against speed" in text and "against irregularity.random" not in text
    assert "Figures 3-6" not in text


def test_report_describes_a_named_axis_study_over_numbers():
    from hsrdyna.study.configfiles import read_config_files

    cfg = read_config_files(
        [ROOT / "config" / "config.yaml", ROOT / "config" / "examples" / "unsprung_mass.yaml"]
    )
    text = _render_report(cfg)
    name = cfg["study"]["name"]
    (key,) = [k for k in cfg["study"]["axes"]]
    assert f"hsrdyna study {name}:" in text
    assert f"results/{name}/summary.md" in text and "largest DAF of each combination" in text
    assert f"the DAF against {key}" in text and "Figures 3-6" not in text


@pytest.mark.parametrize("cars", [1, 3])
def test_figure_captions_name_the_rear_wheel_of_car_1(cars):
    import jinja2

    class Snakemake:
        config = {"train": {"cars": cars}}
        params = type("P", (), {"options": {"amplitude_mm": 0.5, "wavelength_m": 1.0}})()

    for fig in ("fig5", "fig6"):
        text = (ROOT / "workflow" / "report" / f"{fig}.rst").read_text()
        out = " ".join(jinja2.Environment().from_string(text).render(snakemake=Snakemake).split())
        assert ("of car 1 (the leading car of the train of 3)" in out) == (cars == 3), out


def _caption(name: str, config: dict, params: dict | None = None, **io) -> str:
    import jinja2

    snake = type(
        "Snakemake",
        (),
        {
            "config": config,
            "params": type("P", (), params or {})(),
            "input": type("I", (), io.get("input", {}))(),
            "output": type("O", (), io.get("output", {}))(),
        },
    )
    text = (ROOT / "workflow" / "report" / f"{name}.rst").read_text()
    rendered = jinja2.Environment(undefined=jinja2.StrictUndefined).from_string(text)
    return " ".join(rendered.render(snakemake=snake).split())


def test_each_study_figure_and_table_has_its_own_caption():
    """Named studies' report entries: the stats figure and table, the axis and speed
    figures each have a caption of their own (not the DAF table's), naming their axes."""
    seeds = {"study": {"axes": {"irregularity.random.seed": [0, 1, 2]}}}
    text = _caption("stats_figure", seeds)
    assert "3 random tracks" in text and "Eisenmann" in text
    text = _caption("daf_stats", seeds, output={"parquet": "x/daf_stats.parquet"})
    assert "3 seeds" in text and "x/daf_stats.parquet" in text
    mass = {"study": {"axes": {"vehicle.wheelset_mass": [1500, 2500]}}}
    assert "against vehicle.wheelset_mass" in _caption(
        "axis_figure", mass, {"key": "vehicle.wheelset_mass"}
    )
    assert "(vehicle.wheelset_mass)" in _caption("speed_figure", mass)
    table = _caption(
        "daf",
        {**mass, "irregularity": {"kind": "random"}},
        input={"cases": [1, 2]},
        output={"parquet": "t.parquet"},
    )
    assert "vehicle.wheelset_mass (an axis of the study)" in table
    assert "wavelength_m" not in table and "2 cases" in table
    paper = _caption("daf", {}, input={"cases": [1]}, output={"parquet": "t.parquet"})
    assert "wavelength_m [m], amplitude_mm [mm]" in paper
