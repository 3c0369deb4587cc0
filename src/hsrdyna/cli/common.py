"""What every ``hsrdyna`` subcommand shares: the parser class, config options, numbers, output.

Numbers on the command line are parsed here, one way for every subcommand
(:func:`positive_number`, :func:`nonnegative_number`, :func:`positive_int`): a value that is not
a finite number in range is a usage error naming the option, exit 2. Status lines go to stderr
(:func:`status`, silenced by ``-q``), results to stdout. Heavy modules (numpy, xarray, the
solver) are imported by the handlers only, so that ``hsrdyna --help`` stays quick.
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

if TYPE_CHECKING:
    from hsrdyna.config.loader import Config

__all__ = [
    "UsageError",
    "Parser",
    "UNITS",
    "add_config_arguments",
    "add_results_argument",
    "config_from_args",
    "parse_set",
    "positive_number",
    "nonnegative_number",
    "positive_int",
    "output_path",
    "check_outputs_not_inputs",
    "json_safe",
    "dumps_json",
    "status",
    "configure_logging",
]

#: The wording of the case parameters in every ``--help``.
UNITS: dict[str, str] = {
    "speed_kmh": "train speed [km/h]",
    "wavelength_m": "irregularity wavelength [m]",
    "amplitude_mm": "irregularity amplitude [mm]",
}

_log = logging.getLogger("hsrdyna")


class UsageError(Exception):
    """The command line itself is wrong (argparse's errors); ``main`` exits 2."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are raised (one line, exit 2 in ``main``), not printed
    with the usage and exited on the spot."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: {message}")


def _number(text: str) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number")
    return value


def positive_number(text: str) -> float:
    """argparse type: a finite number > 0."""
    value = _number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number > 0")
    return value


def nonnegative_number(text: str) -> float:
    """argparse type: a finite number >= 0."""
    value = _number(text)
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number >= 0")
    return value


def positive_int(text: str) -> int:
    """argparse type: a whole number >= 1."""
    try:
        value = int(text)
    except (TypeError, ValueError):
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: must be a whole number >= 1")
    return value


def parse_set(items: Sequence[str] | None) -> dict[str, str]:
    """``["a.b=1", ...]`` -> ``{"a.b": "1"}`` (values are parsed later, as YAML).

    Raises
    ------
    hsrdyna.ConfigError
        For an item without ``=`` or without a key.
    """
    from hsrdyna.config.loader import YamlText
    from hsrdyna.errors import ConfigError

    out: dict[str, str] = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set expects KEY=VALUE with a dotted config key, got {item!r}")
        out[key.strip()] = YamlText(value.strip())  # YAML, also for a key taking a string
    return out


def add_config_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the shared ``--config FILE`` and ``--set KEY=VALUE`` options."""
    parser.add_argument(
        "--config",
        metavar="FILE",
        action="append",
        default=[],
        help="YAML config (default: built-in); several combine in order, later keys winning",
    )
    parser.add_argument(
        "--set",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help="override a dotted config key, e.g. --set track.foundation.stiffness=8e7",
    )


def add_results_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--results DIR``, the study's results folder (None: the default of
    :class:`hsrdyna.study.StudyLayout`; not imported here, to keep ``--help`` quick)."""
    parser.add_argument("--results", metavar="DIR", help="results folder (default: results)")


def add_sinusoid_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--wavelength-m`` and ``--amplitude-mm``: the case of ``irregularity.kind:
    sinusoidal`` (checked against the kind by :func:`check_sinusoid_arguments`)."""
    parser.add_argument(
        "--wavelength-m",
        type=positive_number,
        metavar="L",
        help=f"{UNITS['wavelength_m']}, > 0 (irregularity.kind sinusoidal only, needed there)",
    )
    parser.add_argument(
        "--amplitude-mm",
        type=nonnegative_number,
        metavar="A",
        help=f"{UNITS['amplitude_mm']}, >= 0 (irregularity.kind sinusoidal only, needed there)",
    )


def check_sinusoid_arguments(cfg: Config, args: argparse.Namespace) -> None:
    """``--wavelength-m`` and ``--amplitude-mm``: needed for ``irregularity.kind:
    sinusoidal``, refused for the other kinds (their profile is in the configuration).

    Raises
    ------
    hsrdyna.ConfigError
        Naming the options missing or given in vain.
    """
    from hsrdyna.errors import ConfigError

    kind = cfg.irregularity.kind
    given = [
        o
        for o, v in (("--wavelength-m", args.wavelength_m), ("--amplitude-mm", args.amplitude_mm))
        if v is not None
    ]
    if kind == "sinusoidal" and len(given) < 2:
        missing = [o for o in ("--wavelength-m", "--amplitude-mm") if o not in given]
        raise ConfigError(
            f"{' and '.join(missing)} required: irregularity.kind = 'sinusoidal' (the default) "
            "needs the sinusoid's wavelength [m] and amplitude [mm]; or set irregularity.kind "
            "(random, profile, none) with --config or --set"
        )
    if kind != "sinusoidal" and given:
        raise ConfigError(
            f"{' and '.join(given)}: only for irregularity.kind 'sinusoidal'; irregularity.kind "
            f"= {kind!r} takes its profile from the configuration (leave them out)"
        )


def config_from_args(args: argparse.Namespace) -> Config:
    """The validated Config named by ``--config``/``--set``."""
    from hsrdyna.config.loader import load_config

    files = args.config
    if isinstance(files, str):  # a Namespace built by hand, with one file
        files = [files]
    return load_config(list(files) if files else None, parse_set(args.set))


def check_outputs_not_inputs(cfg: Config, args: argparse.Namespace, **outputs: Any) -> None:
    """Refuse an output (``--output``, ``--figure``: keyword = option without dashes) that is
    one of the run's input files: a ``--config`` file or the measured profile file."""
    from hsrdyna.fileio import check_not_an_input

    files = args.config if isinstance(args.config, list) else [args.config]
    inputs = [*files, cfg.irregularity.profile.file]
    for option, path in outputs.items():
        check_not_an_input(path, inputs, f"--{option}")


def output_path(path: str | Path | None, option: str) -> Path | None:
    """Check an output path before any work (:func:`hsrdyna.fileio.check_output_path`).

    Returns None when ``path`` is None (no file asked for).
    """
    from hsrdyna.fileio import check_output_path

    if path is None:
        return None
    return check_output_path(path, option)


def json_safe(obj: Any) -> Any:
    """Plain JSON data of ``obj``: NaN and infinities become ``null``, numpy scalars and arrays
    become numbers and lists, tuples become lists."""
    if isinstance(obj, dict):
        return {str(k): json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v) for v in obj]
    if hasattr(obj, "tolist") and not isinstance(obj, str | bytes):  # numpy array or scalar
        return json_safe(obj.tolist())
    if isinstance(obj, bool) or obj is None or isinstance(obj, str | int):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    raise TypeError(f"cannot write {type(obj).__name__} as JSON")


def dumps_json(obj: Any) -> str:
    """One line of strict JSON (never ``NaN`` or ``Infinity``: those are ``null``)."""
    import json

    return json.dumps(json_safe(obj), allow_nan=False)


def status(message: str) -> None:
    """A status line on stderr (silenced by ``-q``)."""
    _log.info("%s", message)


def configure_logging(verbosity: int) -> logging.Handler:
    """Send hsrdyna's log to stderr: ``-q`` warnings only, default status lines, ``-v`` debug.

    Returns the handler, which ``main`` removes again when the command ends.
    """
    level = {-1: logging.WARNING, 0: logging.INFO}.get(verbosity, logging.DEBUG)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(message)s"))
    _log.addHandler(handler)
    _log.setLevel(level)
    _log.propagate = False
    return handler
