"""``simulate``: one case from configuration to Dataset (docs/model.md §7)."""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import xarray as xr

from hsrdyna.config.loader import Config, config_from_dict, load_config
from hsrdyna.errors import ConfigTypeError, ImplausibleResultWarning
from hsrdyna.fileio import check_not_an_input, check_output_path
from hsrdyna.model.build import build_model
from hsrdyna.outputs.dataset import to_dataset
from hsrdyna.outputs.streamed import open_case_lazily, run_to_file
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.progress import ProgressBar

__all__ = ["simulate", "plausibility_warnings", "PLAUSIBLE_DAF"]


def simulate(
    config: Config | Mapping[str, Any] | str | Path | None = None,
    *,
    speed_kmh: float,
    wavelength_m: float | None = None,
    amplitude_mm: float | None = None,
    progress: bool = True,
    output: str | os.PathLike | None = None,
) -> xr.Dataset:
    """Simulate one case: static equilibrium, then the run over the rail profile.

    Parameters
    ----------
    config : Config, mapping, path or None
        A validated :class:`~hsrdyna.Config`; a mapping, taken as a partial configuration
        whose missing keys take their defaults (``{"solver": {"mode": "fixed"}}``, validated
        as a config file is); a YAML file (str or Path); or None for the defaults.
    speed_kmh : float
        Train speed [km/h], a finite int or float > 0 (numpy scalars too; not bool or str).
    wavelength_m : float, optional
        Irregularity wavelength [m], > 0: needed for ``irregularity.kind: sinusoidal`` (the
        default), refused for the other kinds (random, profile, none take their profile
        from the configuration).
    amplitude_mm : float, optional
        Irregularity amplitude [mm], >= 0: as ``wavelength_m``.
    progress : bool
        Draw a progress bar on stderr for long runs (only when stderr is a terminal).
    output : str or PathLike, optional
        Write the case file (NetCDF) there, and stream the time histories into it while the
        run goes (:mod:`hsrdyna.outputs.streamed`): the process's memory then does not grow
        with the run's length. The file is the one ``write_netcdf(simulate(...), output)``
        writes, bit for bit, written atomically (an error or an interrupt leaves no file
        there, or the old one). The path is checked before the run (a folder, an
        unwritable place, the config file or the measured profile file are refused).

    Returns
    -------
    xarray.Dataset
        Time histories, DAF per wheel and rail snapshots, with units and full metadata
        (see :func:`hsrdyna.outputs.dataset.to_dataset`). With ``output``: the same
        Dataset, opened lazily from the file (values read when used; close it, or use it
        in a ``with`` block).

    Raises
    ------
    hsrdyna.ConfigError
        Bad configuration or case parameters, or a case beyond the limits of docs/limits.md
        (unresolved, a rough zone the wheels do not all cross, too many steps or too much
        memory); nothing has been computed then.
    hsrdyna.errors.ConfigTypeError
        (a ConfigError and a TypeError) An argument of the wrong type.
    hsrdyna.errors.ConvergenceError
        A Newton-Raphson step did not converge.
    hsrdyna.fileio.OutputWriteError
        (an OSError) ``output`` could not be written; no file was left there.
    """
    if isinstance(config, Config):
        cfg = config
    elif isinstance(config, Mapping):
        cfg = config_from_dict(config)
    elif config is None or isinstance(config, str | os.PathLike):
        cfg = load_config(config)
    else:
        raise ConfigTypeError(
            "simulate(config): expected a hsrdyna.Config, a mapping (partial config), a YAML "
            f"file path or None, got {type(config).__name__}"
        )
    path = None if output is None else check_output_path(output, "output")
    if path is not None:  # the result must not destroy an input
        files = [config] if isinstance(config, str | os.PathLike) else []
        check_not_an_input(path, [*files, cfg.irregularity.profile.file], "output")
    model = build_model(cfg, speed_kmh, wavelength_m, amplitude_mm)
    bar = ProgressBar(model.time_step, model.speed) if progress else None
    chunk_steps = 2000 if bar and bar.enabled else 20000
    if path is None:
        ds = to_dataset(model, integrate(model, progress=bar, chunk_steps=chunk_steps))
    else:
        run_to_file(model, path, progress=bar, chunk_steps=chunk_steps)
        ds = open_case_lazily(path)
    for text in plausibility_warnings(ds):
        warnings.warn(text, ImplausibleResultWarning, stacklevel=2)
    return ds


#: A DAF above this is no rail vehicle's (measured DAFs stay below about 3-5; docs/model.md).
PLAUSIBLE_DAF = 20.0


def plausibility_warnings(ds: xr.Dataset) -> list[str]:
    """What in a solved case looks like an input mistake (e.g. an amplitude or a profile in mm
    given as metres): a DAF above :data:`PLAUSIBLE_DAF`. Empty when nothing does."""
    daf = ds["daf"].values
    if daf.size == 0 or not float(daf.max()) > PLAUSIBLE_DAF:
        return []
    wheel = int(ds.wheel.values[int(daf.argmax())])
    return [
        f"implausible result: DAF = {float(daf.max()):.3g} on wheel {wheel} (> "
        f"{PLAUSIBLE_DAF:g}); check the units of the irregularity (amplitudes in mm, profile "
        "files in m), a step in the rail profile, or a support without stiffness"
    ]
