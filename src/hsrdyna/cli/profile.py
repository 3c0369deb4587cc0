"""``hsrdyna profile``: write the rail profile of a configuration to CSV, and draw it with its PSD.

The profile is the configuration's rail profile ``eta(x)`` [m] (positive upward): the base
profile of ``irregularity.kind`` plus the local defects (wheel flats belong to a wheel, not to
the rail, and are not written). It is sampled over its extent (or ``--start``/``--end``) at
``--spacing`` (default 0.025 m: linear interpolation of the CSV then changes the contact
forces of a German-high random profile at 300 km/h by 0.04 % of the peak, see
docs/irregularity.md) and written as ``x_m,eta_m`` with 17 significant digits, the file
``irregularity.kind: profile`` reads. ``--figure`` draws the profile and its Welch PSD
estimate ``G(Omega)`` [m^2/(rad/m)], one-sided, ``Omega = 2 pi / lambda`` [rad/m], against
the target spectrum of a random profile. Every output path is checked before any work.
"""

from __future__ import annotations

import argparse
import math

from hsrdyna.cli.common import (
    add_config_arguments,
    add_sinusoid_arguments,
    check_outputs_not_inputs,
    check_sinusoid_arguments,
    config_from_args,
    dumps_json,
    output_path,
    positive_number,
    status,
)

__all__ = ["DEFAULT_SPACING", "register"]

#: default sample spacing of the written profile [m]
DEFAULT_SPACING = 0.025


def _number(text: str) -> float:
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number")
    return value


#: Fewest samples a profile needs (its PSD estimate: Welch segments of 8 or more samples).
MIN_PROFILE_POINTS = 8
#: Most samples ``hsrdyna profile`` writes: 2e7 points are about 1.3 GB of temporaries
#: (x, the profile and its evaluation, the PSD), checked before anything is allocated.
MAX_PROFILE_POINTS = 20_000_000


def _check_points(start: float, end: float, spacing: float | None) -> None:
    """Refuse, before any allocation, a profile of too few or too many samples."""
    from hsrdyna.errors import ConfigError

    step = DEFAULT_SPACING if spacing is None else spacing
    n = max(1, math.ceil((end - start) / step - 1e-9)) + 1  # as sample() makes them
    if n < MIN_PROFILE_POINTS:
        raise ConfigError(
            f"--spacing = {step:g} m over {start:g} to {end:g} m gives {n} samples, fewer than "
            f"the {MIN_PROFILE_POINTS} the profile's spectrum needs; use a --spacing <= "
            f"{(end - start) / (MIN_PROFILE_POINTS - 1):.4g} m (nothing was written)"
        )
    if n > MAX_PROFILE_POINTS:
        raise ConfigError(
            f"--spacing = {step:g} m over {start:g} to {end:g} m gives {n:,} samples, more "
            f"than {MAX_PROFILE_POINTS:,} (about 64 bytes each in memory); use a --spacing >= "
            f"{(end - start) / (MAX_PROFILE_POINTS - 1):.4g} m or a shorter --start/--end"
        )


def _profile(args: argparse.Namespace) -> int:
    from hsrdyna.errors import ConfigError

    csv_path = output_path(args.output, "--output")
    png_path = output_path(args.figure, "--figure")
    if csv_path is not None and png_path is not None and csv_path.resolve() == png_path.resolve():
        raise ConfigError("--output and --figure name the same file")
    cfg = config_from_args(args)
    check_outputs_not_inputs(cfg, args, output=csv_path, figure=png_path)
    check_sinusoid_arguments(cfg, args)

    import numpy as np

    from hsrdyna.model.excitation import rail_profile
    from hsrdyna.physics.irregularity import (
        RandomProfile,
        estimate_psd,
        profile_attributes,
        sample,
        write_profile_csv,
    )

    profile = rail_profile(cfg, args.wavelength_m, args.amplitude_mm)
    extent = profile.extent
    start = args.start if args.start is not None else (None if extent is None else extent[0])
    end = args.end if args.end is not None else (None if extent is None else extent[1])
    if start is None or end is None:
        raise ConfigError(
            f"irregularity.kind = {cfg.irregularity.kind!r} with no defect: the rail profile is "
            "zero everywhere; give --start and --end to write it anyway"
        )
    if not end > start:
        raise ConfigError(f"--start = {start:g} m must be before --end = {end:g} m")
    _check_points(start, end, args.spacing)
    x = sample(profile, start, end, args.spacing)
    eta = np.asarray(profile(x), dtype=float)
    spacing = float(x[1] - x[0])
    if csv_path is not None:
        write_profile_csv(csv_path, x, eta)
        status(f"wrote {csv_path} ({x.size} points, spacing {spacing:.6g} m)")
    base = profile.parts[0] if hasattr(profile, "parts") else profile
    attrs = profile_attributes(profile)
    segment = args.segment_length or min(512.0, (end - start) / 4)
    omega, psd = estimate_psd(eta, spacing, segment)
    if png_path is not None:
        from hsrdyna.plot.profile import profile_figure
        from hsrdyna.plot.save import save_figure

        target = band = None
        label = ""
        if isinstance(base, RandomProfile):
            band = base.band
            om = np.geomspace(band[0], band[1], 400)
            target = (om, base.spectrum(om))
            label = f"target: {base.spectrum.label}"
        what = f", {base.spectrum.label}, seed {base.seed}" if label else ""
        title = (
            f"rail profile, irregularity.kind = {attrs['irregularity_kind']}{what}"
            + f"\nσ = {np.std(eta) * 1e3:.3g} mm over the samples; Welch segments "
            f"{min(segment, end - start):.4g} m"
        )
        fig = profile_figure(x, eta, omega, psd, target, band, title, label or "target G(Ω)")
        save_figure(fig, [png_path], dpi=120)
        status(f"wrote {png_path}")
    summary = {
        "points": int(x.size),
        "spacing_m": spacing,
        "start_m": float(x[0]),
        "end_m": float(x[-1]),
        "std_m": float(np.std(eta)),
        "output": None if csv_path is None else str(csv_path),
        "figure": None if png_path is None else str(png_path),
        **{k: v for k, v in attrs.items() if k.startswith("irregularity_")},
    }
    if args.json:
        print(dumps_json(summary))
    else:
        print(
            f"rail profile ({attrs['irregularity_kind']}): {x.size} points from "
            f"{x[0]:g} m to {x[-1]:g} m at {spacing:.6g} m, std {np.std(eta) * 1e3:.4g} mm"
        )
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``profile`` subcommand."""
    p = sub.add_parser(
        "profile",
        help="write the rail profile of a config to CSV (x_m, eta_m); draw it with its PSD",
        description="Sample the configuration's rail profile (irregularity.kind plus the "
        "defects; eta [m], positive upward) and write it as CSV x_m,eta_m (the format "
        "irregularity.kind: profile reads). With --figure, draw it and its Welch PSD "
        "estimate G(Omega) [m^2/(rad/m)] (one-sided, Omega = 2 pi / lambda [rad/m]) against "
        "the target spectrum of a random profile.",
    )
    add_config_arguments(p)
    p.add_argument("--output", "-o", metavar="CSV", help="CSV file to write (x_m,eta_m)")
    p.add_argument("--figure", metavar="PNG", help="PNG figure to draw (profile and PSD)")
    p.add_argument(
        "--spacing",
        type=positive_number,
        default=DEFAULT_SPACING,
        metavar="H",
        help=f"sample spacing [m] (default {DEFAULT_SPACING:g}; adjusted down to fit a whole "
        "number of intervals)",
    )
    p.add_argument("--start", type=_number, metavar="X", help="first x [m] (default: extent)")
    p.add_argument("--end", type=_number, metavar="X", help="last x [m] (default: extent)")
    p.add_argument(
        "--segment-length",
        type=positive_number,
        metavar="M",
        help="Welch segment length [m] (default: a quarter of the profile, at most 512 m)",
    )
    add_sinusoid_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_profile)
