"""``hsrdyna verify``: regenerate the verification report."""

from __future__ import annotations

import argparse
from pathlib import Path

from hsrdyna.cli.common import add_config_arguments, config_from_args, output_path, status

__all__ = ["register"]


def _cmd_verify(args: argparse.Namespace) -> int:
    from hsrdyna.verification import write_report

    output_path(Path(args.outdir) / "verification.md", "--outdir")
    cfg = config_from_args(args)
    path = write_report(args.outdir, cfg, time_domain=not args.no_time_domain)
    status(f"wrote {path}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``hsrdyna verify``."""
    p = subparsers.add_parser(
        "verify",
        help="regenerate the verification report (docs/verification.md and figures)",
        description=(
            "Check the solver against independent references (Winkler, Frýba, vehicle "
            "eigenfrequencies, frequency-domain steady state) and write the report."
        ),
    )
    p.add_argument("--outdir", default="docs", help="documentation directory (default: docs)")
    p.add_argument(
        "--no-time-domain", action="store_true", help="skip the time-domain runs (section 5)"
    )
    add_config_arguments(p)
    p.set_defaults(func=_cmd_verify)
