"""One error policy for every ``hsrdyna`` subcommand: exit 2 on bad input, 3 on a solver
failure, 130 on Ctrl-C; one line on stderr, and no file left behind."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from hsrdyna.cli import build_parser, main

SRC = Path(__file__).resolve().parents[1] / "src" / "hsrdyna"

#: Every subcommand with the arguments it needs to get past argparse.
SUBCOMMANDS: dict[str, list[str]] = {
    "run": ["--speed-kmh", "300", "--wavelength-m", "1.5", "--amplitude-mm", "0.5"],
    "steady": ["--speed-kmh", "300", "--wavelength-m", "1.5", "--amplitude-mm", "0.5"],
    "study-grid": [],
    "study-solve": [],
    "study-table": [],
    "study-stats": [],
    "study-summary": [],
    "figures": [],
    "repro-check": [],
    "verify": ["--no-time-domain"],
    "profile": ["--set", "irregularity.kind=random", "--output", "p.csv"],
    "soil": ["--distance-m", "10", "--frequency-hz", "5"],
    "critical-speed": ["--speeds-kmh", "100:200:50", "--figure", "cs.png"],
}
#: The subcommands that regenerate documentation and take no configuration (hsrdyna.cli.docs).
DOC_SUBCOMMANDS: dict[str, list[str]] = {
    "config-reference": [],
    "pass-figure": ["case.nc", "--point", "150", "--output", "pass"],
    "receivers-figure": ["case.nc", "--output", "receivers"],
    "verify-trains": [],
    "build-kernels": [],  # the install step: no configuration
}

#: A one-case study on a short rough zone whose Newton iteration cannot converge.
FAILING = (
    "irregularity: {rough_length: 3.0, rough_start: 12.0}\n"
    "solver: {max_iterations: 1, tolerance: 1.0e-12}\n"
    "study: {speeds_kmh: [300], wavelengths_m: [1.5], amplitudes_mm: [0.5], repro_sample: 1}\n"
)


def _one_line_error(err: str, prefix: str = "hsrdyna: error: ") -> str:
    """The error line: exactly one, the last on stderr (status lines may come before it)."""
    lines = [line for line in err.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("hsrdyna: ") and "error: " in line]
    assert len(errors) == 1 and lines[-1] == errors[0], err
    assert errors[0].startswith(prefix), err
    return errors[0]


def test_every_subcommand_is_registered():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert set(sub.choices) == set(SUBCOMMANDS) | set(DOC_SUBCOMMANDS)


@pytest.mark.parametrize("command", sorted(SUBCOMMANDS))
def test_bad_config_key_exits_2_with_one_line_and_no_file(command, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = [command, *SUBCOMMANDS[command], "--set", "vehicle.car_body_mas=1"]
    assert main(argv) == 2
    line = _one_line_error(capsys.readouterr().err)
    assert "vehicle.car_body_mas" in line
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", sorted(SUBCOMMANDS | DOC_SUBCOMMANDS))
def test_unknown_option_exits_2_with_one_line(command, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    args = (SUBCOMMANDS | DOC_SUBCOMMANDS)[command]
    assert main([command, *args, "--no-such-option"]) == 2
    assert "--no-such-option" in _one_line_error(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


def test_missing_subcommand_exits_2(capsys):
    assert main([]) == 2
    _one_line_error(capsys.readouterr().err)


NUMBER_OPTIONS = [
    ("run", "--speed-kmh"),
    ("run", "--wavelength-m"),
    ("run", "--amplitude-mm"),
    ("steady", "--speed-kmh"),
    ("steady", "--wavelength-m"),
    ("steady", "--amplitude-mm"),
    ("study-solve", "--speed-kmh"),
]


@pytest.mark.parametrize(("command", "option"), NUMBER_OPTIONS)
@pytest.mark.parametrize("value", ["abc", "nan", "inf", "-inf", "-1", ""])
def test_bad_number_exits_2_naming_the_option(
    command, option, value, tmp_path, monkeypatch, capsys
):
    monkeypatch.chdir(tmp_path)
    args = dict(zip(SUBCOMMANDS[command][0::2], SUBCOMMANDS[command][1::2], strict=True))
    args.pop(option, None)
    argv = [command, *[x for kv in args.items() for x in kv], f"{option}={value}"]
    assert main(argv) == 2
    line = _one_line_error(capsys.readouterr().err)
    assert option in line and repr(value) in line, line
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("value", ["abc", "0", "-3", "1.5"])
def test_bad_sample_size_exits_2(value, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["repro-check", f"--sample={value}"]) == 2
    assert "--sample" in _one_line_error(capsys.readouterr().err)


@pytest.mark.parametrize("command", ["run", "study-solve", "repro-check"])
def test_solver_failure_exits_3_with_one_line_and_no_file(command, tmp_path, monkeypatch, capsys):
    cfg = tmp_path / "failing.yaml"
    cfg.write_text(FAILING)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    argv = [command, *SUBCOMMANDS[command], "--config", str(cfg)]
    if command == "run":
        argv += ["--output", "case.nc"]
    assert main(argv) == 3
    line = _one_line_error(capsys.readouterr().err, "hsrdyna: solver error: ")
    assert "did not converge" in line
    assert list(work.iterdir()) == []


def test_keyboard_interrupt_exits_130(monkeypatch, capsys):
    import hsrdyna.simulation

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(hsrdyna.simulation, "simulate", interrupted)
    assert main(["run", *SUBCOMMANDS["run"]]) == 130
    assert "interrupted" in capsys.readouterr().err


def test_domain_modules_never_import_the_cli():
    offenders = []
    for path in SRC.rglob("*.py"):
        if "cli" in path.relative_to(SRC).parts:
            continue
        text = path.read_text()
        if re.search(r"(from\s+\.+cli\b|import\s+hsrdyna\.cli|from\s+hsrdyna\.cli)", text):
            offenders.append(str(path.relative_to(SRC)))
    assert offenders == []


def test_help_imports_no_numerics():
    code = (
        "import sys\n"
        "from hsrdyna.cli import main\n"
        "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('numpy', 'xarray', 'pandas', 'numba', 'matplotlib') "
        "if m in sys.modules]\n"
        "print(','.join(heavy), file=sys.stderr)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stderr.strip() == ""
    assert "study-solve" in proc.stdout


def test_help_of_every_subcommand_names_the_units(capsys):
    for command in ("run", "steady", "study-solve"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        assert "train speed [km/h]" in text, command
        if command != "study-solve":
            assert "irregularity wavelength [m]" in text
            assert "irregularity amplitude [mm]" in text
