"""Subcommands that regenerate documentation and its figures: ``hsrdyna config-reference``
(config/README.md from the schema), ``hsrdyna pass-figure`` (a train passing an observation
point, from a case file) and ``hsrdyna verify-trains`` (the verification of trains and
observation outputs, docs/verification_trains.md)."""

from __future__ import annotations

import argparse
from pathlib import Path

from hsrdyna.cli.common import output_path, status

__all__ = ["register"]


def _config_reference(args: argparse.Namespace) -> int:
    from hsrdyna.config.loader import schema
    from hsrdyna.config.reference import config_reference
    from hsrdyna.fileio import atomic_write

    out = output_path(args.output, "--output")
    text = config_reference(schema())
    if out is None:
        print(text, end="")
    else:
        atomic_write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        status(f"wrote {out}")
    return 0


def _pass_figure(args: argparse.Namespace) -> int:
    from hsrdyna.plot.ground_pass import write_pass_figure

    for path in write_pass_figure(Path(args.case), args.point, Path(args.output)):
        status(f"wrote {path}")
    return 0


def _receivers_figure(args: argparse.Namespace) -> int:
    from hsrdyna.plot.receivers import write_receivers_figure

    for path in write_receivers_figure(args.case, args.study, Path(args.output)):
        status(f"wrote {path}")
    return 0


def _verify_trains(args: argparse.Namespace) -> int:
    from hsrdyna.verification.trains import trains_section, write_trains_docs

    table = write_trains_docs(Path(args.docs))
    print(trains_section(table))
    return 0 if all(x in (True, None) for x in table.passed) else 1


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``hsrdyna config-reference``, ``pass-figure``, ``receivers-figure`` and
    ``verify-trains``."""
    p = subparsers.add_parser(
        "config-reference",
        help="print (or write) the reference of every config key (config/README.md)",
        description="The reference of every config key, generated from the schema.",
    )
    p.add_argument("--output", help="write to this file (atomically) instead of stdout")
    p.set_defaults(func=_config_reference)

    p = subparsers.add_parser(
        "pass-figure",
        help="draw a train passing an observation point (ground force and its band levels)",
        description=(
            "Draw the ground force history at an observation point of a case file and its "
            "one-third-octave band levels (re 1 N); write STEM.png, STEM.pdf and "
            "STEM_bands.csv."
        ),
    )
    p.add_argument("case", help="case file (NetCDF) with observation points")
    p.add_argument("--point", type=float, required=True, help="observation point x [m]")
    p.add_argument("--output", required=True, help="output stem (no suffix)")
    p.set_defaults(func=_pass_figure)

    p = subparsers.add_parser(
        "receivers-figure",
        help="draw the receivers of a case file, or a study's receivers table",
        description=(
            "A case file with receivers: velocity histories, band levels and receiver_vdb "
            "against distance with the criterion. --study TABLE: receiver_vdb against distance, "
            "one line per speed. Writes STEM.png and STEM.pdf."
        ),
    )
    p.add_argument("case", nargs="?", help="case file (NetCDF) with receivers")
    p.add_argument("--study", help="a study's receivers.csv or receivers.parquet instead")
    p.add_argument("--output", required=True, help="output stem (no suffix)")
    p.set_defaults(func=_receivers_figure)

    p = subparsers.add_parser(
        "verify-trains",
        help="verify trains and observation outputs (docs/verification_trains.md)",
        description=(
            "Run the verification studies of trains and observation outputs (about a minute) "
            "and write docs/data/verification_trains.csv and docs/verification_trains.md; "
            "exit 1 if a check fails."
        ),
    )
    p.add_argument("--docs", default="docs", help="documentation directory (default: docs)")
    p.set_defaults(func=_verify_trains)
