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

import logging
import sys
from collections.abc import Sequence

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
    loud = parser.add_mutually_exclusive_group()
    loud.add_argument(
        "-q",
        "--quiet",
        action="store_const",
        const=-1,
        dest="verbosity",
        default=0,
        help="no status lines on stderr (warnings and errors only)",
    )
    loud.add_argument(
        "-v",
        "--verbose",
        action="store_const",
        const=1,
        dest="verbosity",
        help="debug messages on stderr",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for group in _GROUPS:
        group.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``hsrdyna`` command; returns the exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default ``sys.argv[1:]``).
    """
    from hsrdyna.errors import ConfigError, SolverError

    handler: logging.Handler | None = None
    try:
        args = build_parser().parse_args(argv)
        handler = common.configure_logging(args.verbosity)
        return int(args.func(args) or 0)
    except (UsageError, ConfigError) as exc:
        print(f"hsrdyna: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except SolverError as exc:
        print(f"hsrdyna: solver error: {_one_line(exc)}", file=sys.stderr)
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


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())
