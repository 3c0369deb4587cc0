"""``hsrdyna steady``: the linearised frequency-domain steady state, one case or the grid."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from hsrdyna.cli.common import (
    UNITS,
    add_config_arguments,
    config_from_args,
    dumps_json,
    nonnegative_number,
    output_path,
    positive_number,
    status,
)

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

__all__ = ["register", "grid_table"]

_CASE_OPTIONS = (
    ("--speed-kmh", "speed_kmh"),
    ("--wavelength-m", "wavelength_m"),
    ("--amplitude-mm", "amplitude_mm"),
)


def grid_table(ds: xr.Dataset) -> pd.DataFrame:
    """One row per case and wheel of a :func:`hsrdyna.steady.coupled.steady_state_grid` result.

    Columns ``speed_kmh, wavelength_m, amplitude_mm, wheel, frequency_Hz,
    force_amplitude_N, static_wheel_load_N, daf_lin, contact_loss_predicted``.
    """
    df = (
        ds[["force_amplitude", "daf_lin", "contact_loss_predicted"]]
        .to_dataframe()
        .reset_index()
        .rename(columns={"force_amplitude": "force_amplitude_N"})
    )
    freq = ds["frequency"].to_dataframe().reset_index()
    df = df.merge(freq, on=["speed_kmh", "wavelength_m"]).rename(
        columns={"frequency": "frequency_Hz"}
    )
    df["static_wheel_load_N"] = float(ds["static_wheel_load"])
    cols = [
        "speed_kmh",
        "wavelength_m",
        "amplitude_mm",
        "wheel",
        "frequency_Hz",
        "force_amplitude_N",
        "static_wheel_load_N",
        "daf_lin",
        "contact_loss_predicted",
    ]
    return df[cols]


def _cmd_grid(args: argparse.Namespace) -> int:
    from hsrdyna.errors import ConfigError
    from hsrdyna.fileio import atomic_write
    from hsrdyna.steady.coupled import steady_state_grid

    given = [option for option, attr in _CASE_OPTIONS if getattr(args, attr) is not None]
    if given:
        raise ConfigError(f"--grid takes the study grid from the config; drop {', '.join(given)}")
    if args.json:
        raise ConfigError("--json is for one case; --grid writes CSV")
    out = output_path(args.output, "--output")
    cfg = config_from_args(args)
    df = grid_table(steady_state_grid(cfg))
    if out is not None:
        atomic_write(out, lambda tmp: df.to_csv(tmp, index=False))
        status(f"wrote {out} ({len(df)} rows)")
    else:
        print(df.to_csv(index=False), end="")
    return 0


def _cmd_steady(args: argparse.Namespace) -> int:
    import numpy as np

    from hsrdyna.errors import ConfigError
    from hsrdyna.steady.coupled import linear_steady_state

    if args.grid:
        return _cmd_grid(args)
    if args.output is not None:
        raise ConfigError("--output is only used with --grid")
    for option, attr in _CASE_OPTIONS:
        if getattr(args, attr) is None:
            raise ConfigError(f"{option} is required (or use --grid for the study grid)")
    cfg = config_from_args(args)
    st = linear_steady_state(
        cfg,
        speed_kmh=args.speed_kmh,
        wavelength_m=args.wavelength_m,
        amplitude_mm=args.amplitude_mm,
    )
    if args.json:
        print(dumps_json(st.to_json_dict()))
        return 0
    print(
        f"linear steady state: V = {st.speed_kmh:g} km/h, lambda = {st.wavelength_m:g} m, "
        f"a = {st.amplitude_mm:g} mm, f = {st.omega / (2 * np.pi):.4g} Hz, "
        f"k_H = {st.hertz_stiffness:.4g} N/m"
    )
    print(f"{'wheel':>5} {'|F| [kN]':>10} {'P0 [kN]':>9} {'DAF_lin':>8}  contact loss")
    for i in range(4):
        loss = "yes (linearisation invalid)" if st.contact_loss_predicted[i] else "no"
        print(
            f"{i + 1:>5} {st.force_amplitude[i] / 1e3:>10.4f} {st.static_wheel_load / 1e3:>9.3f} "
            f"{st.daf_lin[i]:>8.4f}  {loss}"
        )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``hsrdyna steady``."""
    p = subparsers.add_parser(
        "steady",
        help="linearised frequency-domain steady state (small irregularities)",
        description=(
            "Periodic steady state of the linearised train-track system for an infinitely long "
            "sinusoidal irregularity: dynamic contact force amplitude per wheel, DAF_lin = "
            "1 + |F|/P0, and a flag where |F| >= P0 (contact would be lost)."
        ),
    )
    p.add_argument(
        "--speed-kmh", type=positive_number, metavar="V", help=f"{UNITS['speed_kmh']}, > 0"
    )
    p.add_argument(
        "--wavelength-m", type=positive_number, metavar="L", help=f"{UNITS['wavelength_m']}, > 0"
    )
    p.add_argument(
        "--amplitude-mm",
        type=nonnegative_number,
        metavar="A",
        help=f"{UNITS['amplitude_mm']}, >= 0",
    )
    add_config_arguments(p)
    p.add_argument(
        "--json", action="store_true", help="print one JSON object (no NaN or Infinity: null)"
    )
    p.add_argument(
        "--grid",
        action="store_true",
        help="the whole study grid of the config (study.*) as CSV, one row per case and wheel",
    )
    p.add_argument(
        "--output", metavar="FILE.csv", help="with --grid: write the CSV here (checked first)"
    )
    p.set_defaults(func=_cmd_steady)
