"""``hsrdyna run``: simulate one case, print the wheel table, write the NetCDF file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import xarray as xr

__all__ = ["register_cli", "format_table"]


def format_table(ds: xr.Dataset) -> str:
    """The per-wheel summary printed by ``hsrdyna run``."""
    lines = [
        f"V = {ds.attrs['speed_kmh']:g} km/h, lambda = {ds.attrs['wavelength_m']:g} m, "
        f"a = {ds.attrs['amplitude_mm']:g} mm  (mode {ds.attrs['mode']}, "
        f"dt = {ds.attrs['time_step_s']:g} s)",
        f"{'wheel':>5} {'P0 [kN]':>9} {'max f [kN]':>11} {'min f [kN]':>11} {'DAF':>7} "
        f"{'loss [%]':>9}",
    ]
    for i, w in enumerate(ds.wheel.values):
        lines.append(
            f"{w:>5d} {ds.static_wheel_load.values[i] / 1e3:9.2f} "
            f"{ds.max_contact_force.values[i] / 1e3:11.2f} "
            f"{ds.min_contact_force.values[i] / 1e3:11.2f} {ds.daf.values[i]:7.3f} "
            f"{100 * ds.contact_loss_fraction.values[i]:9.2f}"
        )
    return "\n".join(lines)


def _run(args: argparse.Namespace) -> int:
    from .cli import config_from_args
    from .errors import ConvergenceError, MeshError
    from .results import write_netcdf
    from .simulation import simulate

    cfg = config_from_args(args)
    try:
        ds = simulate(
            cfg,
            speed_kmh=args.speed_kmh,
            wavelength_m=args.wavelength_m,
            amplitude_mm=args.amplitude_mm,
        )
    except (ConvergenceError, MeshError) as exc:
        print(f"hsrdyna: solver error: {exc}", file=sys.stderr)
        return 3
    print(format_table(ds))
    if args.output is not None:
        path = write_netcdf(ds, args.output)
        print(f"wrote {path}")
    return 0


def register_cli(sub: argparse._SubParsersAction) -> None:
    """Add the ``run`` subcommand."""
    from .cli import add_config_arguments

    p = sub.add_parser(
        "run",
        help="simulate one case and write its NetCDF file",
        description="Simulate one case (static equilibrium, then the run over the rough "
        "zone), print the DAF of each wheel and write the time histories to NetCDF.",
    )
    add_config_arguments(p)
    p.add_argument("--speed-kmh", type=float, required=True, metavar="V", help="train speed")
    p.add_argument(
        "--wavelength-m", type=float, required=True, metavar="L", help="irregularity wavelength"
    )
    p.add_argument(
        "--amplitude-mm", type=float, required=True, metavar="A", help="irregularity amplitude"
    )
    p.add_argument(
        "--output",
        "-o",
        type=Path,
        default=Path("case.nc"),
        metavar="FILE",
        help="NetCDF file to write (default: case.nc)",
    )
    p.set_defaults(func=_run)
