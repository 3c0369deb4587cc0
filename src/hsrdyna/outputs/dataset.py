"""Results of one case as a self-describing ``xarray.Dataset`` (docs/model.md §6).

Every variable carries CF ``units`` and ``long_name``; global attributes hold the case
parameters, the full resolved configuration (YAML) and the hsrdyna version, so that any figure
traces back to the run that made it. The data hold no wall-clock time, so a rerun of the same
case with the same software gives bitwise identical variables.

The files follow CF-1.10 (checked by the IOOS compliance-checker in ``tests/test_results.py``):
coordinates carry no ``_FillValue``; ``contact_loss`` is a CF flag variable (int8,
``flag_values`` 0/1, ``flag_meanings``); every attribute name is a valid CF name; ``history``
names the software and the call, without a date. One message remains, on purpose: ``time`` is
model time in seconds since the start of the run, not an instant on a calendar, so it has
units ``s`` and neither ``standard_name = "time"`` nor ``axis = "T"`` (CF would then demand a
reference date, ``seconds since ...``, which xarray decodes into dates); the checker names the
dimension ``time`` and asks for that standard name anyway (docs/model.md §6).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hsrdyna._version import __version__
from hsrdyna.config.params import TrackParams
from hsrdyna.fileio import atomic_write
from hsrdyna.model.build import Model
from hsrdyna.outputs.caseconfig import case_config_yaml
from hsrdyna.outputs.ncfile import NcContents, NcVar, contents_reason, write_contents
from hsrdyna.outputs.observation import GROUND_BAY, ground_bay, split_observation
from hsrdyna.physics.irregularity import profile_attributes
from hsrdyna.physics.track import rail_deflection_at
from hsrdyna.solver.state import RunResult

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "CONTACT_LOSS_FLAGS",
    "NETCDF_ENGINE",
    "case_config_yaml",
    "case_contents",
    "history",
    "to_dataset",
    "write_case",
    "write_netcdf",
]

#: netCDF4 (the Unidata C library) writes a case about 5x faster than h5netcdf (25 ms vs
#: 120 ms here), which matters for a 500-case study; the files are NetCDF-4/HDF5 either way.
NETCDF_ENGINE = "netcdf4"


#: CF flag variable ``contact_loss`` (int8): its values and their meanings.
CONTACT_LOSS_FLAGS: dict[str, int] = {"in_contact": 0, "lost_contact": 1}


def _var(dims, data, units: str, long_name: str, **extra) -> NcVar:
    return NcVar(dims, data, {"units": units, "long_name": long_name, **extra})


def _coord(dims, data, units: str, long_name: str, **extra) -> NcVar:
    """A coordinate variable: CF forbids a ``_FillValue`` on coordinates, so none is written."""
    var = _var(dims, data, units, long_name, **extra)
    var.no_fill = True
    return var


def _flag(dims, flags, long_name: str) -> NcVar:
    """A CF flag variable: int8 values with ``flag_values`` and ``flag_meanings``.

    Stored as int8 in memory too, so that a file read back gives the same values and dtype
    (xarray would otherwise write a bool with a non-CF ``dtype`` attribute).
    """
    values = np.asarray(flags, dtype=bool).astype(np.int8)
    return NcVar(
        dims,
        values,
        {
            "units": "1",
            "long_name": long_name,
            "flag_values": np.array(list(CONTACT_LOSS_FLAGS.values()), dtype=np.int8),
            "flag_meanings": " ".join(CONTACT_LOSS_FLAGS),
        },
    )


def history(model: Model) -> str:
    """The CF ``history`` attribute of a case: software and call, deliberately without a date.

    A date would make two runs of the same case differ; the software version and the case
    are what the file's numbers depend on (the full configuration is in attribute ``config``).
    """
    return (
        f"hsrdyna {__version__}: hsrdyna.simulate(config, speed_kmh={model.speed_kmh!r}, "
        f"wavelength_m={model.wavelength_m!r}, amplitude_mm={model.amplitude_mm!r}) "
        f"in mode {model.config.solver.mode}; configuration in attribute config"
    )


def to_dataset(model: Model, run: RunResult) -> xr.Dataset:
    """Build the case Dataset from a model and its integration result (with receivers: their
    variables too, :mod:`hsrdyna.outputs.receivers`)."""
    cfg = model.config
    receivers = None
    if model.source_x:
        from hsrdyna.outputs.receivers import receiver_dataset, split_sources

        run, source_force = split_sources(
            run, len(cfg.output.observation_points), len(model.source_x)
        )
        receivers = receiver_dataset(model, run.time, source_force)
    ds = case_contents(model, run).to_dataset()
    if receivers is not None:
        ds = ds.merge(receivers, combine_attrs="override")
        ds.attrs.update(receivers.attrs)
    return select_variables(ds, cfg.output.variables)


def write_case(
    model: Model, run: RunResult, path: str | Path, records: list | None = None
) -> np.ndarray:
    """``write_netcdf(to_dataset(model, run), path)``, the same file, and the case's DAF per
    wheel [1]; without receivers without building the Dataset (:func:`case_contents`,
    :func:`hsrdyna.outputs.ncfile.write_contents`: no xarray import in a study's solver job).

    With ``records``, the file's record for the study table is appended to it right after the
    file is written (:func:`hsrdyna.study.rows.record`: the table's values of the file, which
    :func:`hsrdyna.study.rows.write_rows` keeps beside the case files).
    """
    contents = None
    if not model.source_x:
        contents = case_contents(model, run).select(model.config.output.variables, ALWAYS_STORED)
    if contents is None or contents_reason(contents) is not None:
        ds = to_dataset(model, run)  # receivers, or what only xarray writes
        write_netcdf(ds, path)
        if records is not None:
            values = {name: ds[name].values for name in _TABLE_VARIABLES if name in ds.variables}
            _append_record(records, path, values, ds.attrs)
        return np.asarray(ds["daf"].values)
    atomic_write(path, lambda tmp: write_contents(contents, tmp))
    if records is not None:
        every = {**contents.data_vars, **contents.coords}
        values = {name: every[name].data for name in _TABLE_VARIABLES if name in every}
        _append_record(records, path, values, contents.attrs)
    return contents.data_vars["daf"].data


#: the variables of a case file the study table reads (hsrdyna.study.rows.TABLE_VARIABLES)
_TABLE_VARIABLES = (
    "daf",
    "max_contact_force",
    "min_contact_force",
    "static_wheel_load",
    "contact_loss",
    "wheel",
)


def _append_record(records: list, path, values: dict, attrs: dict) -> None:
    from hsrdyna.study.rows import record

    if len(values) == len(_TABLE_VARIABLES) and isinstance(attrs.get("config"), str):
        rec = record(path, values, attrs, attrs["config"])
        if rec is not None:
            records.append(rec)


def case_contents(model: Model, run: RunResult) -> NcContents:
    """The variables, coordinates and attributes of a case without receivers, every
    time history included (:func:`to_dataset` adds the receivers and applies
    ``output.variables``); ``run`` without the receivers' source rows."""
    cfg = model.config
    train = model.train
    P0 = model.vehicle.static_wheel_load
    nw = run.contact_force.shape[1]
    n_cars = 1 if train is None else train.n_cars
    wheel = np.arange(1, nw + 1)
    per_car = train is not None and (n_cars > 1 or bool(cfg.train.vehicles))
    p0_wheel = train.static_wheel_load if per_car else np.full(4, P0)
    offsets = model.vehicle.wheel_offsets if train is None else train.wheel_offsets
    spacing = cfg.output.snapshot_spacing
    if n_cars == 1:
        half = cfg.track.mesh.window_length / 2
        n_half = int(np.floor(half / spacing + 1e-9))
        x_rel = np.arange(-n_half, n_half + 1) * spacing
    else:  # the train's window, about its middle, on the snapshot lattice
        half = train.window_length / 2
        k0 = int(np.ceil((train.window_centre - half) / spacing - 1e-9))
        k1 = int(np.floor((train.window_centre + half) / spacing + 1e-9))
        x_rel = np.arange(k0, k1 + 1) * spacing
    cfg_rail = model.config.track.rail
    snap_t = np.array([s.time for s in run.snapshots], dtype=float)
    snap_x = np.array([model.speed * s.time + x_rel for s in run.snapshots]).reshape(-1, x_rel.size)
    snap_w = np.array(
        [
            rail_deflection_at(s.nodes, s.rail, model.speed * s.time + x_rel, cfg_rail)
            for s in run.snapshots
        ]
    ).reshape(-1, x_rel.size)
    daf = run.max_contact_force / (p0_wheel if per_car else P0)
    data_vars = {
        "contact_force": _var(
            ("time", "wheel"),
            run.contact_force,
            "N",
            "wheel-rail contact force",
            comment="positive in compression; 0 while the wheel is out of contact",
        ),
        "wheel_displacement": _var(
            ("time", "wheel"),
            run.wheel_displacement,
            "m",
            "vertical wheel displacement",
            positive="up",
        ),
        "rail_displacement_at_wheel": _var(
            ("time", "wheel"),
            run.rail_displacement_at_wheel,
            "m",
            "rail deflection at the contact point",
            positive="up",
        ),
        "irregularity_at_wheel": _var(
            ("time", "wheel"),
            run.irregularity_at_wheel,
            "m",
            "rail irregularity at the contact point",
            positive="up",
        ),
        "static_wheel_load": _var(("wheel",), p0_wheel, "N", "static wheel load P0"),
        "daf": _var(
            ("wheel",),
            daf,
            "1",
            "dynamic amplification factor max_t f / P0",
            comment="maximum over every time step, not only the stored samples",
        ),
        "max_contact_force": _var(
            ("wheel",), run.max_contact_force, "N", "maximum contact force over the run"
        ),
        "min_contact_force": _var(
            ("wheel",), run.min_contact_force, "N", "minimum contact force over the run"
        ),
        "contact_loss": _flag(
            ("wheel",), run.min_contact_force <= 0.0, "the wheel lost contact at least once"
        ),
        "contact_loss_fraction": _var(
            ("wheel",), run.loss_fraction, "1", "fraction of time steps out of contact"
        ),
        "rail_deflection_snapshot": _var(
            ("snapshot_time", "x_rel"),
            snap_w,
            "m",
            "rail deflection along the track",
            positive="up",
        ),
    }
    coords = {
        # model time, not a calendar instant: no axis "T" or standard_name (module docstring)
        "time": _coord(("time",), run.time, "s", "time since the start of the run"),
        "wheel": NcVar(
            ("wheel",),
            wheel,
            {"units": "1", "long_name": f"wheelset number (1 leads, {nw} trails)"},
        ),
        "wheel_offset": _coord(
            ("wheel",),
            offsets,
            "m",
            "wheel position relative to the car centre"
            if n_cars == 1
            else "wheel position relative to the centre of car 1",
        ),
        "snapshot_time": _coord(
            ("snapshot_time",), snap_t, "s", "time of the rail snapshot since the start of the run"
        ),
        "x_rel": _coord(("x_rel",), x_rel, "m", "position relative to the car centre"),
        "snapshot_x": _coord(
            ("snapshot_time", "x_rel"), snap_x, "m", "track position x of the snapshot point"
        ),
    }
    data_vars.update(observation_variables(model, run, n_cars))
    coords.update(observation_coords(model, n_cars))
    attrs = {
        "title": "hsrdyna vehicle-track interaction case",
        "Conventions": "CF-1.10",
        "source": f"hsrdyna {__version__}",
        "history": history(model),
        "references": (
            "The dynamic code HSR-dyna: an efficient tool for the assessment of vibrations "
            "induced by high speed rail lines (the source paper); the model: hsrdyna "
            "docs/model.md"
        ),
        "hsrdyna_version": __version__,
        "speed_kmh": model.speed_kmh,
        # the sinusoid's case parameters; absent for the other irregularity kinds
        **{
            k: v
            for k, v in (("wavelength_m", model.wavelength_m), ("amplitude_mm", model.amplitude_mm))
            if v is not None
        },
        "speed_m_per_s": model.speed,
        "mode": cfg.solver.mode,
        "time_step_s": model.time_step,
        "n_steps": model.n_steps,
        "sample_stride": run.stride,
        # CF attribute names are letters, digits and underscores: m1_5 stands for m^1.5
        "hertz_constant_N_per_m1_5": model.hertz_constant,
        "rail_dofs": model.mesh.n_dof,
        "newton_iterations": run.newton_iterations,
        "reinjections": run.reinjections,
        # the track interval of the rail profile (absent when it is zero everywhere)
        **(
            {}
            if model.irregularity.extent is None
            else {
                "rough_zone_start_m": float(model.irregularity.extent[0]),
                "rough_zone_end_m": float(model.irregularity.extent[1]),
            }
        ),
        # what made the profile: kind, spectrum, seed, file checksum, defects, flats
        **profile_attributes(model.irregularity),
        "cars": n_cars,
        "car_length_m": cfg.train.car_length,
        # every section a case depends on; the study grid does not change a case
        "config": case_config_yaml(cfg),
        **({"warnings": "\n".join(model.warnings)} if getattr(model, "warnings", ()) else {}),
    }
    return NcContents(data_vars, coords, attrs)


#: What a case file always keeps, whatever ``output.variables`` says: the DAF and extremes.
ALWAYS_STORED = (
    "static_wheel_load",
    "daf",
    "max_contact_force",
    "min_contact_force",
    "contact_loss",
    "contact_loss_fraction",
    "receiver_running_rms_max",
    "receiver_vdb",
    "receiver_vdb_margin",
    "receiver_kb_f_max",
    "receiver_velocity_band_level",
    "receiver_tail_fraction",
)


def select_variables(ds: xr.Dataset, keep: tuple[str, ...] | None) -> xr.Dataset:
    """``ds`` with only the time histories ``keep`` (``output.variables``) names (None: all
    of them); :data:`ALWAYS_STORED` is kept. Coordinates no variable uses are dropped."""
    if keep is None:
        return ds
    drop = [v for v in ds.data_vars if v not in ALWAYS_STORED and v not in keep]
    out = ds.drop_vars(drop)
    used = {d for v in out.data_vars.values() for d in v.dims}
    unused = [c for c in out.coords if not set(out[c].dims) <= used]
    return out.drop_vars(unused)


def observation_coords(model: Model, n_cars: int) -> dict[str, NcVar]:
    """Coordinates ``car``, ``bogie``, ``wheel_car`` and (with observation points) ``point``."""
    coords = {
        "car": NcVar(
            ("car",),
            np.arange(1, n_cars + 1),
            {"units": "1", "long_name": "car number (1 leads)"},
        ),
        "bogie": NcVar(
            ("bogie",),
            np.arange(1, 2 * n_cars + 1),
            {"units": "1", "long_name": "bogie number (1 leads)"},
        ),
        "wheel_car": NcVar(
            ("wheel",),
            np.repeat(np.arange(1, n_cars + 1), 4),
            {"units": "1", "long_name": "car of the wheelset"},
        ),
    }
    pts = model.config.output.observation_points
    if pts:
        coords["point"] = _coord(
            ("point",),
            np.asarray(pts, dtype=float),
            "m",
            "track position x of the observation point",
        )
    return coords


def observation_variables(model: Model, run: RunResult, n_cars: int) -> dict[str, NcVar]:
    """The observation outputs: at points (when any) and the car-body and bogie accelerations."""
    pts = model.config.output.observation_points
    obs = run.observation
    if obs is None:
        return {}
    h = split_observation(obs, len(pts), n_cars)
    cover = (
        "recorded while the computational window covers the bay centred on the point; "
        "0 before the window arrives and after it has left"
    )
    ground_name, ground_comment = _ground_text(model.config.track, cover)
    out = {
        "car_body_acceleration": _var(
            ("time", "car"),
            h.car_body_acceleration,
            "m s-2",
            "vertical (bounce) acceleration of the car body at its centre",
            positive="up",
        ),
        "bogie_acceleration": _var(
            ("time", "bogie"),
            h.bogie_acceleration,
            "m s-2",
            "vertical (bounce) acceleration of the bogie frame at its centre",
            positive="up",
        ),
    }
    if pts:
        out.update(
            {
                "rail_displacement_at_point": _var(
                    ("time", "point"),
                    h.rail_displacement,
                    "m",
                    "rail deflection at the observation point",
                    positive="up",
                    comment=cover,
                ),
                "rail_acceleration_at_point": _var(
                    ("time", "point"),
                    h.rail_acceleration,
                    "m s-2",
                    "rail vertical acceleration at the observation point",
                    positive="up",
                    comment=cover,
                ),
                "ground_force": _var(
                    ("time", "point"),
                    h.ground_force,
                    "N",
                    ground_name,
                    positive="down",
                    comment=ground_comment,
                ),
            }
        )
    return out


def _ground_text(track: TrackParams, cover: str) -> tuple[str, str]:
    """long_name and comment of ``ground_force`` for the track's kind of support."""
    if track.support == "discrete":
        return (
            "subgrade force into the ground under the sleeper nearest to the point",
            "discrete track: -(k_f z_b + c_f dz_b/dt) of the nearest sleeper's ballast mass "
            "(z_b upward positive; that sleeper's subgrade values); "
            + cover.replace("the bay centred", f"the {ground_bay(track):g} m bay centred"),
        )
    return (
        "force into the ground over one sleeper bay centred on the point",
        f"continuous track: -integral of (k w + c dw/dt) dx over {GROUND_BAY:g} m centred "
        "on the point; " + cover,
    )


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to NetCDF atomically (:func:`hsrdyna.fileio.atomic_write`: a temporary
    file in the same folder, then a rename). An error while writing leaves no file at
    ``path``.
    """
    # CF: no _FillValue on coordinates, even for a Dataset rebuilt from a case. The file is
    # what ds.to_netcdf(engine=NETCDF_ENGINE) writes, written by the netCDF4 library directly
    # (hsrdyna.outputs.ncfile: about 5x faster for a case)
    from hsrdyna.outputs.ncfile import write_dataset

    no_fill = [name for name in ds.coords if ds.variables[name].dtype.kind == "f"]
    return atomic_write(path, lambda tmp: write_dataset(ds, tmp, no_fill=no_fill))
