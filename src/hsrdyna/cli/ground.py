"""``hsrdyna soil`` (the soil's surface Green's function) and ``hsrdyna critical-speed`` (the
steady state of the track on the soil and its critical speed)."""

from __future__ import annotations

import argparse

from hsrdyna.cli.common import (
    add_config_arguments,
    config_from_args,
    dumps_json,
    nonnegative_number,
    output_path,
    positive_number,
    status,
)

__all__ = ["register", "parse_speed_range"]


def parse_speed_range(text: str) -> list[float]:
    """``"50:500:10"`` (start:stop:step, stop included) or ``"100,200,300"`` -> speeds [km/h].

    Raises
    ------
    hsrdyna.ConfigError
        For a malformed range, a step <= 0, a negative or non-finite speed, or more than
        10 000 speeds.
    """
    import math

    from hsrdyna.errors import ConfigError

    def number(part: str) -> float:
        try:
            value = float(part)
        except ValueError:
            raise ConfigError(f"--speeds-kmh {text!r}: {part!r} is not a number") from None
        if not math.isfinite(value) or value < 0:
            raise ConfigError(f"--speeds-kmh {text!r}: speeds must be finite and >= 0 km/h")
        return value

    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ConfigError(f"--speeds-kmh {text!r}: expected START:STOP:STEP, e.g. 50:500:10")
        start, stop, step = (number(p) for p in parts)
        if step <= 0 or stop < start:
            raise ConfigError(
                f"--speeds-kmh {text!r}: needs STEP > 0 and STOP >= START, e.g. 50:500:10"
            )
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        if count > 10_000:
            raise ConfigError(f"--speeds-kmh {text!r}: {count} speeds, at most 10000")
        return [start + i * step for i in range(count)]
    speeds = [number(p) for p in text.split(",") if p.strip()]
    if not speeds:
        raise ConfigError(f"--speeds-kmh {text!r}: no speed given")
    return speeds


def _cmd_soil(args: argparse.Namespace) -> int:
    import numpy as np

    from hsrdyna.errors import ConfigError
    from hsrdyna.soil import Soil, lowest_wave_speed, surface_green

    cfg = config_from_args(args)
    soil = Soil.from_config(cfg.soil)
    r = np.asarray(args.distance_m, dtype=float)
    f = np.asarray(args.frequency_hz, dtype=float)
    if r.size * f.size > 1_000_000:
        raise ConfigError(
            f"{r.size} distances x {f.size} frequencies: at most 1 000 000 values at once"
        )
    try:
        h = surface_green(soil, r, f)
        c_min = lowest_wave_speed(soil)
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    if args.json:
        print(
            dumps_json(
                {
                    "distance_m": r,
                    "frequency_hz": f,
                    "real": h.real,
                    "imag": h.imag,
                    "c_min_m_s": float(c_min),
                }
            )
        )
        return 0
    print(f"soil: {len(soil.layers)} layer(s), c_min = {c_min:.4g} m/s")
    print("surface Green's function H(r, f) [m/N], positive down for a downward load")
    print(f"{'r [m]':>8} {'f [Hz]':>8} {'|H| [m/N]':>12} {'phase [deg]':>12}")
    for i, ri in enumerate(r):
        for j, fj in enumerate(f):
            z = h[i, j]
            print(f"{ri:>8.4g} {fj:>8.4g} {abs(z):>12.4e} {np.degrees(np.angle(z)):>12.2f}")
    return 0


def _cmd_critical_speed(args: argparse.Namespace) -> int:
    from hsrdyna.errors import ConfigError
    from hsrdyna.soil.moving_load import critical_speed_report

    figure = output_path(args.figure, "--figure")
    cfg = config_from_args(args)
    speeds = parse_speed_range(args.speeds_kmh)
    try:
        report = critical_speed_report(cfg, speeds)
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    if figure is not None:
        from hsrdyna.plot.save import save_figure
        from hsrdyna.soil.critical_speed_figure import critical_speed_figure

        save_figure(critical_speed_figure(report), [figure])
        status(f"wrote {figure}")
    if args.json:
        print(dumps_json(report))
        return 0
    print(
        f"critical speed {report['critical_speed_kmh']:.1f} km/h "
        f"({report['critical_speed_kmh'] / 3.6:.1f} m/s), soil c_min = "
        f"{report['c_min_m_s']:.1f} m/s"
    )
    print(f"{'V [km/h]':>9} {'max rail displacement [mm]':>27}")
    for v, u in zip(report["speed_kmh"], report["rail_displacement_max_m"], strict=True):
        print(f"{v:>9.1f} {u * 1e3:>27.4f}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``hsrdyna soil`` and ``hsrdyna critical-speed``."""
    p = subparsers.add_parser(
        "soil",
        help="surface Green's function of the config's layered soil",
        description=(
            "The complex vertical surface displacement H(r, f) [m/N] at distance r from a unit "
            "vertical harmonic point load on the surface of the soil of the config "
            "(soil.layers), positive downward, time dependence exp(+i 2 pi f t); and the "
            "soil's lowest wave speed c_min (docs/soil.md)."
        ),
    )
    p.add_argument(
        "--distance-m",
        type=positive_number,
        nargs="+",
        required=True,
        metavar="R",
        help="horizontal distances from the load [m], > 0",
    )
    p.add_argument(
        "--frequency-hz",
        type=nonnegative_number,
        nargs="+",
        required=True,
        metavar="F",
        help="frequencies [Hz], >= 0",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object (rows = distances)")
    add_config_arguments(p)
    p.set_defaults(func=_cmd_soil)

    p = subparsers.add_parser(
        "critical-speed",
        help="steady state of the track on the soil and its critical speed",
        description=(
            "The rail's largest downward displacement under the train's static wheel loads, "
            "moving at constant speed over the track on the config's layered soil (solved in "
            "the frequency-wavenumber domain), and the critical speed of one unit load "
            "(docs/critical_speed.md)."
        ),
    )
    p.add_argument(
        "--speeds-kmh",
        default="50:500:10",
        metavar="START:STOP:STEP",
        help="speeds [km/h]: START:STOP:STEP (stop included) or a comma list; default 50:500:10",
    )
    p.add_argument("--figure", metavar="FILE", help="also draw the displacement against speed")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_config_arguments(p)
    p.set_defaults(func=_cmd_critical_speed)
