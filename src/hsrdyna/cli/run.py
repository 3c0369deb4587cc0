"""``hsrdyna run``: simulate one case, print the wheel table (or JSON), optionally write NetCDF.

No file is written unless ``--output FILE`` is given; the path is checked before the run. With
it the time histories stream into the file while the run goes (``simulate(..., output=FILE)``,
:mod:`hsrdyna.outputs.streamed`: the same file as the held path's, bit for bit, written
atomically), and the table is made from the file. The results go to stdout (the table, or one
JSON object with ``--json``), status lines to stderr.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from hsrdyna.cli.common import (
    UNITS,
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

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "register",
    "format_table",
    "case_summary",
    "train_header",
    "case_extras",
    "receiver_summary",
]


def _case_text(ds: xr.Dataset) -> str:
    """``lambda = 1 m, a = 0.5 mm`` for a sinusoid, else the irregularity kind."""
    if "wavelength_m" in ds.attrs:
        return f"lambda = {ds.attrs['wavelength_m']:g} m, a = {ds.attrs['amplitude_mm']:g} mm"
    kind = ds.attrs.get("irregularity_kind", "?")
    text = f"irregularity {kind}"
    if kind == "random":
        label, seed = ds.attrs["irregularity_spectrum_label"], ds.attrs["irregularity_seed"]
        text += f" ({label}, seed {seed})"
    if ds.attrs.get("irregularity_defects", "[]") != "[]":
        text += ", defects"
    if ds.attrs.get("irregularity_wheel_flats", "[]") != "[]":
        text += ", wheel flats"
    return text


def _vehicle_text(vehicle: dict[str, Any]) -> str:
    """``the paper's car (car body 24 t)`` for the default vehicle, else its masses."""
    from hsrdyna.config.loader import default_config_dict

    body = f"car body {vehicle['car_body_mass'] / 1e3:g} t"
    if vehicle == default_config_dict()["vehicle"]:
        return f"the default vehicle, the paper's car ({body})"
    return (
        f"{body}, wheelset {vehicle['wheelset_mass'] / 1e3:g} t, bogie centres "
        f"{2 * vehicle['bogie_half_distance']:g} m apart"
    )


def train_header(ds: xr.Dataset) -> str:
    """The second header line of ``hsrdyna run``: the vehicle, the number of cars and the
    track's support, from the configuration the case file records."""
    from hsrdyna.config.yamlio import read_yaml

    cfg = read_yaml(str(ds.attrs.get("config", "")) or "{}") or {}
    if "vehicle" not in cfg or "track" not in cfg:
        return "vehicle, support: not recorded"
    n_cars = int(ds.attrs.get("cars", cfg.get("train", {}).get("cars", 1)))
    vehicles = cfg.get("train", {}).get("vehicles") or []
    cars = f"{n_cars} car" + ("s" if n_cars > 1 else "")
    if vehicles:
        vehicle = f"{len(vehicles)} vehicles of their own (train.vehicles)"
    else:
        vehicle = _vehicle_text(cfg["vehicle"])
    track = cfg["track"]
    support = str(track.get("support", "continuous"))
    if support == "discrete":
        support += f" (sleepers {track['sleepers']['spacing']:g} m apart)"
    if track.get("sections"):
        support += f", {len(track['sections'])} track section(s)"
    return f"train of {cars}: {vehicle}; support {support}"


def format_table(ds: xr.Dataset) -> str:
    """The per-wheel table printed by ``hsrdyna run``: a header with the case, the mode and
    time step, then the vehicle, the number of cars and the support; one line per wheel."""
    lines = [
        f"V = {ds.attrs['speed_kmh']:g} km/h, {_case_text(ds)}  (mode {ds.attrs['mode']}, "
        f"dt = {ds.attrs['time_step_s']:g} s)",
        train_header(ds),
        f"{'wheel':>5} {'P0 [kN]':>9} {'max f [kN]':>11} {'min f [kN]':>11} {'DAF':>7} "
        f"{'loss [%]':>9}",
    ]
    # each variable read once (a Dataset opened from a file reads it at every .values)
    p0, f_max, f_min, daf, loss = (
        ds[name].values
        for name in (
            "static_wheel_load",
            "max_contact_force",
            "min_contact_force",
            "daf",
            "contact_loss_fraction",
        )
    )
    for i, w in enumerate(ds.wheel.values):
        lines.append(
            f"{w:>5d} {p0[i] / 1e3:9.2f} {f_max[i] / 1e3:11.2f} {f_min[i] / 1e3:11.2f} "
            f"{daf[i]:7.3f} {100 * loss[i]:9.2f}"
        )
    lines += case_extras(ds)
    if "receiver_vdb" in ds:
        lines += _receiver_lines(ds)
    return "\n".join(lines)


def case_extras(ds: xr.Dataset) -> list[str]:
    """The lines after the wheel table: per car of a train its wheels' largest DAF and force;
    per observation point the peak ground force and rail acceleration (while recorded)."""
    import numpy as np

    lines = []
    if "wheel_car" in ds.coords and int(ds.attrs.get("cars", 1)) > 1:
        lines.append(f"{'car':>5} {'wheels':>9} {'max f [kN]':>11} {'max DAF':>8}")
        cars = ds["wheel_car"].values
        for car in np.unique(cars):
            sel = cars == car
            wheels = ds.wheel.values[sel]
            lines.append(
                f"{int(car):>5d} {f'{wheels.min()}-{wheels.max()}':>9} "
                f"{ds.max_contact_force.values[sel].max() / 1e3:11.2f} "
                f"{ds.daf.values[sel].max():8.3f}"
            )
    if "point" in ds.coords and "ground_force" in ds:
        lines.append(f"{'x [m]':>9} {'peak ground force [kN]':>23} {'peak rail acc [m/s^2]':>22}")
        for j, x in enumerate(ds.point.values):
            peak_f = _peak_abs(ds["ground_force"], j) / 1e3
            peak_a = _peak_abs(ds["rail_acceleration_at_point"], j)
            lines.append(f"{x:9.2f} {peak_f:23.2f} {peak_a:22.3f}")
    return lines


#: Samples of one column read at a time by :func:`_peak_abs`
PEAK_BLOCK = 1 << 16


def _peak_abs(var: xr.DataArray, column: int) -> float:
    """``nanmax(|var[:, column]|)``, NaN when no value is finite; read block by block along
    time, so that a Dataset opened lazily from a long run's file is not loaded whole (the
    maximum of the blocks' maxima is the same number)."""
    import numpy as np

    peak, finite = -np.inf, False
    for a in range(0, var.shape[0], PEAK_BLOCK):
        block = np.asarray(var[a : a + PEAK_BLOCK, column].values)
        finite = finite or bool(np.isfinite(block).any())
        if not np.isnan(block).all():
            peak = max(peak, float(np.nanmax(np.abs(block))))
    return peak if finite else np.nan


def _receiver_lines(ds: xr.Dataset) -> list[str]:
    """The receivers' table (a case with ``ground.receivers``), the one-way assumption last."""
    crit = float(ds.attrs["ground_criterion_vdb"])
    lines = [
        f"receivers (criterion {crit:g} VdB; margin > 0: exceeded)",
        f"{'x [m]':>8} {'y [m]':>7} {'rms max [mm/s]':>15} {'VdB':>7} {'margin [dB]':>12} "
        f"{'KB_F,max':>9}",
    ]
    for i in range(ds.sizes["receiver"]):
        lines.append(
            f"{ds.receiver_x.values[i]:8.2f} {ds.receiver_y.values[i]:7.2f} "
            f"{1e3 * ds.receiver_running_rms_max.values[i]:15.4f} "
            f"{ds.receiver_vdb.values[i]:7.2f} {ds.receiver_vdb_margin.values[i]:12.2f} "
            f"{ds.receiver_kb_f_max.values[i]:9.4f}"
        )
    lines.append(f"({ds.attrs['ground_coupling']})")
    return lines


def receiver_summary(ds: xr.Dataset) -> dict[str, Any]:
    """The receivers' measures as plain data (``hsrdyna run --json``, key ``receivers``)."""
    rows = []
    for i in range(ds.sizes["receiver"]):
        rows.append(
            {
                "x_m": float(ds.receiver_x.values[i]),
                "y_m": float(ds.receiver_y.values[i]),
                "running_rms_max_m_s": float(ds.receiver_running_rms_max.values[i]),
                "vdb": float(ds.receiver_vdb.values[i]),
                "vdb_margin": float(ds.receiver_vdb_margin.values[i]),
                "kb_f_max_mm_s": float(ds.receiver_kb_f_max.values[i]),
                "tail_fraction": float(ds.receiver_tail_fraction.values[i]),
            }
        )
    return {
        "criterion_vdb": float(ds.attrs["ground_criterion_vdb"]),
        "c_min_m_s": float(ds.attrs["soil_c_min_m_per_s"]),
        "sources": int(ds.attrs["ground_source_count"]),
        "assumption": str(ds.attrs["ground_coupling"]),
        "receivers": rows,
    }


def case_summary(ds: xr.Dataset) -> dict[str, Any]:
    """The result of one case as plain data (``hsrdyna run --json``); SI units, names say so.

    Keys: ``case`` (``speed_kmh``, ``wavelength_m``, ``amplitude_mm``; the last two null for
    an irregularity kind other than sinusoidal), ``irregularity_kind``, ``mode``,
    ``time_step_s``, and ``wheels``: one object per wheel with ``wheel``,
    ``static_wheel_load_N``, ``max_contact_force_N``, ``min_contact_force_N``, ``daf`` and
    ``contact_loss_fraction``. A case with receivers adds ``ground``
    (:func:`receiver_summary`).
    """
    wheels = []
    keys = {
        "static_wheel_load_N": "static_wheel_load",
        "max_contact_force_N": "max_contact_force",
        "min_contact_force_N": "min_contact_force",
        "daf": "daf",
        "contact_loss_fraction": "contact_loss_fraction",
    }
    values = {key: ds[name].values for key, name in keys.items()}  # each read once
    for i, w in enumerate(ds.wheel.values):
        wheels.append({"wheel": int(w), **{key: float(v[i]) for key, v in values.items()}})
    out = {
        "case": {axis: float(ds.attrs[axis]) if axis in ds.attrs else None for axis in UNITS},
        "irregularity_kind": str(ds.attrs.get("irregularity_kind", "sinusoidal")),
        "mode": str(ds.attrs["mode"]),
        "time_step_s": float(ds.attrs["time_step_s"]),
        "wheels": wheels,
    }
    if "receiver_vdb" in ds:
        out["ground"] = receiver_summary(ds)
    return out


def _run(args: argparse.Namespace) -> int:
    from hsrdyna.simulation import simulate

    out = output_path(args.output, "--output")
    cfg = config_from_args(args)
    check_outputs_not_inputs(cfg, args, output=out)
    check_sinusoid_arguments(cfg, args)
    # with --output the histories stream into the file while the run goes, and the table is
    # made from the file (opened lazily): the memory does not grow with the run's length
    ds = simulate(
        cfg,
        speed_kmh=args.speed_kmh,
        wavelength_m=args.wavelength_m,
        amplitude_mm=args.amplitude_mm,
        output=out,
    )
    with ds:
        if out is not None:
            status(f"wrote {out}")
        if args.json:
            data = case_summary(ds)
            data["output"] = None if out is None else str(out)
            print(dumps_json(data))
        else:
            print(format_table(ds))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``run`` subcommand."""
    p = sub.add_parser(
        "run",
        help="simulate one case; print the DAF of each wheel, optionally write NetCDF",
        description="Simulate one case (static equilibrium, then the run over the rail "
        "profile of irregularity.kind: sinusoidal needs --wavelength-m and --amplitude-mm, "
        "random, profile and none take it from the configuration) and print the DAF of each "
        "wheel. With --output, write the time histories to "
        "a NetCDF file (none is written otherwise).",
    )
    add_config_arguments(p)
    p.add_argument(
        "--speed-kmh",
        type=positive_number,
        required=True,
        metavar="V",
        help=f"{UNITS['speed_kmh']}, > 0",
    )
    add_sinusoid_arguments(p)
    p.add_argument(
        "--output",
        "-o",
        metavar="FILE",
        help="NetCDF file to write (default: none); checked before the run; the time "
        "histories stream into it while the run goes (memory flat in the run's length)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.set_defaults(func=_run)
