"""``simulate``: one case from configuration to Dataset (MODEL.md section 7)."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from .config import Config, load_config
from .integrator import integrate
from .model import build_model
from .progress import ProgressBar
from .results import to_dataset

__all__ = ["simulate"]


def simulate(
    config: Config | str | Path | None = None,
    *,
    speed_kmh: float,
    wavelength_m: float,
    amplitude_mm: float,
    progress: bool = True,
) -> xr.Dataset:
    """Simulate one case: static equilibrium, then the run over the rough zone.

    Parameters
    ----------
    config : Config, path or None
        Validated configuration, a YAML file, or None for the defaults.
    speed_kmh : float
        Train speed [km/h].
    wavelength_m : float
        Irregularity wavelength [m].
    amplitude_mm : float
        Irregularity amplitude [mm].
    progress : bool
        Draw a progress bar on stderr for long runs (only when stderr is a terminal).

    Returns
    -------
    xarray.Dataset
        Time histories, DAF per wheel and rail snapshots, with units and full metadata
        (see :func:`hsrdyna.results.to_dataset`).

    Raises
    ------
    hsrdyna.ConfigError
        Bad configuration or case parameters.
    hsrdyna.errors.ConvergenceError
        A Newton-Raphson step did not converge.
    """
    cfg = config if isinstance(config, Config) else load_config(config)
    model = build_model(cfg, speed_kmh, wavelength_m, amplitude_mm)
    bar = ProgressBar(model.time_step, model.speed) if progress else None
    run = integrate(model, progress=bar, chunk_steps=2000 if bar and bar.enabled else 20000)
    return to_dataset(model, run)
