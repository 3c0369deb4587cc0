"""The ``hsrdyna`` command line.

Subcommands are registered by the modules that own them: each provides
``register_cli(subparsers)`` adding its parser with ``set_defaults(func=...)``; ``func(args)``
returns the exit code. Errors the user can fix (bad config, bad numbers) print one clear
message and exit 2; a solver failure exits 3.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from . import __version__
from .config import ConfigError, load_config

__all__ = ["main", "add_config_arguments", "config_from_args", "parse_set"]

# modules that add subcommands (each has register_cli); a missing one is skipped
_SUBCOMMAND_MODULES = ("hsrdyna.run", "hsrdyna.steady", "hsrdyna.study", "hsrdyna.verification")


def parse_set(items: Sequence[str] | None) -> dict[str, str]:
    """``["a.b=1", ...]`` -> ``{"a.b": "1"}`` (values are parsed later, as YAML)."""
    out: dict[str, str] = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ConfigError(f"--set expects KEY=VALUE with a dotted config key, got {item!r}")
        out[key.strip()] = value.strip()
    return out


def add_config_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the shared ``--config FILE`` and ``--set KEY=VALUE`` options."""
    parser.add_argument("--config", metavar="FILE", help="YAML config (default: built-in)")
    parser.add_argument(
        "--set",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help="override a dotted config key, e.g. --set track.foundation.stiffness=8e7",
    )


def config_from_args(args: argparse.Namespace):
    """The validated Config named by ``--config``/``--set``."""
    return load_config(args.config, parse_set(args.set))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hsrdyna",
        description="Dynamic wheel-rail forces of a high-speed train on an irregular track.",
    )
    parser.add_argument("--version", action="version", version=f"hsrdyna {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in _SUBCOMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:
                continue
            raise
        module.register_cli(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``hsrdyna`` command; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ConfigError as exc:
        print(f"hsrdyna: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("hsrdyna: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
