"""Results of one case as a self-describing ``xarray.Dataset`` (MODEL.md section 6).

Every variable carries CF-style ``units`` and ``long_name``; global attributes hold the case
parameters, the full resolved configuration (YAML) and the hsrdyna version, so that any figure
traces back to the run that made it. The data hold no wall-clock time, so a rerun of the same
case with the same software gives bitwise identical variables.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__
from .config import dump_yaml
from .integrator import RunResult
from .model import Model
from .track import rail_deflection_at

__all__ = ["to_dataset", "write_netcdf", "case_config_yaml", "NETCDF_ENGINE"]

#: netCDF4 (the Unidata C library) writes a case about 5x faster than h5netcdf (25 ms vs
#: 120 ms here), which matters for a 500-case study; the files are NetCDF-4/HDF5 either way.
NETCDF_ENGINE = "netcdf4"


def case_config_yaml(cfg) -> str:
    """The resolved configuration of one case as YAML: every section but ``study``."""
    data = cfg.to_dict()
    data.pop("study")
    return dump_yaml(data)


def _var(dims, data, units: str, long_name: str, **extra) -> xr.Variable:
    return xr.Variable(dims, data, attrs={"units": units, "long_name": long_name, **extra})


def to_dataset(model: Model, run: RunResult) -> xr.Dataset:
    """Build the case Dataset from a model and its integration result."""
    cfg = model.config
    P0 = model.vehicle.static_wheel_load
    wheel = np.arange(1, 5)
    spacing = cfg.output.snapshot_spacing
    half = cfg.track.mesh.window_length / 2
    n_half = int(np.floor(half / spacing + 1e-9))
    x_rel = np.arange(-n_half, n_half + 1) * spacing
    snap_t = np.array([s.time for s in run.snapshots], dtype=float)
    snap_x = np.array([model.speed * s.time + x_rel for s in run.snapshots]).reshape(-1, x_rel.size)
    snap_w = np.array(
        [rail_deflection_at(s.nodes, s.rail, model.speed * s.time + x_rel) for s in run.snapshots]
    ).reshape(-1, x_rel.size)
    daf = run.max_contact_force / P0
    data_vars = {
        "contact_force": _var(
            ("time", "wheel"), run.contact_force, "N", "wheel-rail contact force",
            comment="positive in compression; 0 while the wheel is out of contact",
        ),
        "wheel_displacement": _var(
            ("time", "wheel"), run.wheel_displacement, "m", "vertical wheel displacement",
            positive="up",
        ),
        "rail_displacement_at_wheel": _var(
            ("time", "wheel"), run.rail_displacement_at_wheel, "m",
            "rail deflection at the contact point", positive="up",
        ),
        "irregularity_at_wheel": _var(
            ("time", "wheel"), run.irregularity_at_wheel, "m",
            "rail irregularity at the contact point", positive="up",
        ),
        "static_wheel_load": _var(("wheel",), np.full(4, P0), "N", "static wheel load P0"),
        "daf": _var(
            ("wheel",), daf, "1", "dynamic amplification factor max_t f / P0",
            comment="maximum over every time step, not only the stored samples",
        ),
        "max_contact_force": _var(("wheel",), run.max_contact_force, "N",
                                  "maximum contact force over the run"),
        "min_contact_force": _var(("wheel",), run.min_contact_force, "N",
                                  "minimum contact force over the run"),
        "contact_loss": _var(("wheel",), run.min_contact_force <= 0.0, "1",
                             "the wheel lost contact at least once"),
        "contact_loss_fraction": _var(("wheel",), run.loss_fraction, "1",
                                      "fraction of time steps out of contact"),
        "rail_deflection_snapshot": _var(
            ("snapshot_time", "x_rel"), snap_w, "m", "rail deflection along the track",
            positive="up",
        ),
    }  # fmt: skip
    coords = {
        "time": _var(("time",), run.time, "s", "time", axis="T"),
        "wheel": xr.Variable(
            ("wheel",), wheel,
            attrs={"units": "1", "long_name": "wheelset number (1 leads, 4 trails)"},
        ),
        "wheel_offset": _var(("wheel",), model.vehicle.wheel_offsets, "m",
                             "wheel position relative to the car centre"),
        "snapshot_time": _var(("snapshot_time",), snap_t, "s", "time of the rail snapshot"),
        "x_rel": _var(("x_rel",), x_rel, "m", "position relative to the car centre"),
        "snapshot_x": _var(("snapshot_time", "x_rel"), snap_x, "m",
                           "track position x of the snapshot point"),
    }  # fmt: skip
    attrs = {
        "title": "hsrdyna vehicle-track interaction case",
        "Conventions": "CF-1.10",
        "source": f"hsrdyna {__version__}",
        "hsrdyna_version": __version__,
        "speed_kmh": model.speed_kmh,
        "wavelength_m": model.wavelength_m,
        "amplitude_mm": model.amplitude_mm,
        "speed_m_per_s": model.speed,
        "mode": cfg.solver.mode,
        "time_step_s": model.time_step,
        "n_steps": model.n_steps,
        "sample_stride": run.stride,
        "hertz_constant_N_per_m1.5": model.hertz_constant,
        "rail_dofs": model.mesh.n_dof,
        "newton_iterations": run.newton_iterations,
        "reinjections": run.reinjections,
        "rough_zone_start_m": float(model.irregularity.extent[0]),
        "rough_zone_end_m": float(model.irregularity.extent[1]),
        # every section a case depends on; the study grid does not change a case
        "config": case_config_yaml(cfg),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to NetCDF atomically: a temporary file in the same folder, then a rename.

    An error while writing leaves no file at ``path`` (and removes the temporary file).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine=NETCDF_ENGINE)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
