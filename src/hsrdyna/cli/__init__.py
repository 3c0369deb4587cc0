"""The ``hsrdyna`` command line.

One module per group of subcommands (:mod:`~hsrdyna.cli.run`, :mod:`~hsrdyna.cli.steady`,
:mod:`~hsrdyna.cli.study`, :mod:`~hsrdyna.cli.verify`, :mod:`~hsrdyna.cli.profile`,
:mod:`~hsrdyna.cli.docs`), each with ``register(subparsers)`` adding its parsers with
``set_defaults(func=...)``; ``func(args)`` returns the exit code. To add a subcommand, write
its ``register`` in one of these modules (or a new one, listed in :data:`_GROUPS`).
Every entry point of the package is here: the only other ``__main__`` is the kernel build
(:mod:`hsrdyna.kernels.build`), which the kernel loader runs in a subprocess.
Shared options and number parsing live in :mod:`~hsrdyna.cli.common`.

:func:`main` applies one error policy to every subcommand:

====  ==========================================================================
0     success
1     a check failed (``repro-check`` found a difference)
2     bad input: a usage error or a :class:`~hsrdyna.errors.ConfigError`, one line
      ``hsrdyna: error: ...`` on stderr
3     the solver failed (:class:`~hsrdyna.errors.SolverError`), one line
      ``hsrdyna: solver error: ...`` on stderr
130   interrupted (Ctrl-C)
====  ==========================================================================

The domain modules never import this package.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import warnings
from collections.abc import Sequence
from typing import Any

from hsrdyna.cli import common, docs, ground, profile, run, steady, study, verify
from hsrdyna.cli.common import Parser, UsageError

__all__ = ["main", "build_parser"]

#: The subcommand modules, in the order of ``hsrdyna --help``.
_GROUPS = (run, steady, ground, study, verify, profile, docs)


def build_parser() -> Parser:
    """The ``hsrdyna`` argument parser with every subcommand."""
    from hsrdyna import __version__

    parser = Parser(
        prog="hsrdyna",
        description="Dynamic wheel-rail forces of a high-speed train on an irregular track.",
    )
    parser.add_argument("--version", action="version", version=f"hsrdyna {__version__}")
    _add_verbosity(parser, default=0)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for group in _GROUPS:
        group.register(sub)
    for subparser in set(sub.choices.values()):  # -q and -v after the subcommand too
        _add_verbosity(subparser, default=argparse.SUPPRESS)
    return parser


def _add_verbosity(parser: argparse.ArgumentParser, default: Any) -> None:
    """``-q``/``-v`` (one of them): on the main parser with the default 0, on every subcommand
    with no default, so that the option counts wherever it stands."""
    loud = parser.add_mutually_exclusive_group()
    loud.add_argument(
        "-q",
        "--quiet",
        action="store_const",
        const=-1,
        dest="verbosity",
        default=default,
        help="no status lines on stderr (warnings and errors only)",
    )
    loud.add_argument(
        "-v",
        "--verbose",
        action="store_const",
        const=1,
        dest="verbosity",
        default=default,
        help="debug messages on stderr",
    )


def _check_option_order(argv: Sequence[str], commands: Sequence[str]) -> None:
    """An option of the subcommands given before the subcommand: say where it belongs.

    Raises
    ------
    UsageError
        For e.g. ``hsrdyna --config my.yaml run ...``.
    """
    for i, item in enumerate(argv):
        if item in commands or item == "--":
            return
        name = item.split("=", 1)[0]
        if name.startswith("--") and not any(g.startswith(name) for g in _GLOBAL_OPTIONS):
            following = [c for c in argv[i + 1 :] if c in commands]
            where = f"hsrdyna {following[0]} {name} ..." if following else f"hsrdyna COMMAND {name}"
            raise UsageError(
                f"hsrdyna: {name} belongs after the subcommand ({where}); only -q, -v, "
                "--version and --help come before it"
            )


#: The options of ``hsrdyna`` itself (the others belong to a subcommand).
_GLOBAL_OPTIONS = ("--quiet", "--verbose", "--version", "--help")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``hsrdyna`` command; returns the exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default ``sys.argv[1:]``).
    """
    from hsrdyna.errors import ConfigError, SolverError
    from hsrdyna.fileio import OutputWriteError

    handler: logging.Handler | None = None
    try:
        parser = build_parser()
        argv = list(sys.argv[1:] if argv is None else argv)
        _check_option_order(argv, _commands(parser))
        args = parser.parse_args(argv)
        handler = common.configure_logging(args.verbosity)
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            code = int(args.func(args) or 0)
        sys.stdout.flush()  # a closed pipe (``| head``) shows here, not at exit
        return code
    except BrokenPipeError:
        _silence_stdout()
        return 141  # the reader went away (``| head``): as a shell reports SIGPIPE
    except OutputWriteError as exc:  # the run finished, its file could not be written
        print(f"hsrdyna: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except (UsageError, ConfigError) as exc:
        print(f"hsrdyna: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except SolverError as exc:
        print(f"hsrdyna: solver error: {_one_line(exc)}", file=sys.stderr)
        return 3
    except ValueError as exc:  # numpy's LinAlgError: a singular or indefinite matrix
        if type(exc).__name__ != "LinAlgError":
            raise
        print(
            f"hsrdyna: solver error: the track-vehicle matrix is singular or not positive "
            f"definite ({_one_line(exc)}): a part of the model without support or stiffness",
            file=sys.stderr,
        )
        return 3
    except KeyboardInterrupt:
        print("hsrdyna: interrupted", file=sys.stderr)
        return 130
    finally:
        if handler is not None:
            log = logging.getLogger("hsrdyna")
            log.removeHandler(handler)
            log.setLevel(logging.NOTSET)
            log.propagate = True


def _commands(parser: argparse.ArgumentParser) -> list[str]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return list(action.choices)
    return []


_SHOW_WARNING = warnings.showwarning


def _show_warning(message: Warning | str, category: type[Warning], *args: Any, **kw: Any) -> None:
    """hsrdyna's own warnings as one line ``hsrdyna: warning: ...`` on stderr (the text says
    what to check; where in the code it was raised does not help a user); others as Python
    shows them."""
    if category.__module__.startswith("hsrdyna"):
        print(f"hsrdyna: warning: {_one_line(Exception(message))}", file=sys.stderr)
    else:
        _SHOW_WARNING(message, category, *args, **kw)


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that Python's flush at exit finds no closed pipe (the
    recipe of the Python docs' note on SIGPIPE)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())
