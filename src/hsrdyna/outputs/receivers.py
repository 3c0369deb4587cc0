"""The receivers of a case: the sources' forces through the soil to the receivers' measures.

A case with receivers (``ground.receivers``) records, at every stored sample, the ground force
per rail of every source (:mod:`hsrdyna.model.ground`: sleepers or 0.6 m bays of the source
zone, recorded by the kernel as extra observation points). Here:

1. the source loads ``F_j = 2 x`` the per-rail ground force (both rails; static part included,
   positive down) are split off the observation block (:func:`split_sources`);
2. the soil's Green's-function table ``H(r, f)`` is computed once per soil and grid and cached
   on disk (:func:`hsrdyna.soil.green_table`) on a fixed grid: distances ``1, 2, ..., R`` m
   (``R`` the largest receiver-source distance rounded up to 50 m), frequencies ``0,
   0.25, ..., 100`` Hz (:data:`TABLE_STEP_M`, :data:`TABLE_STEP_HZ`, :data:`TABLE_F_MAX`);
3. the receiver velocity by superposition (:func:`hsrdyna.soil.propagation.propagate_to_receivers`,
   nothing wrapping around: the record is extended by the travel time from the farthest
   source at ``c_min`` plus the soil's decay, chosen so that at most 1e-6 of the impulse
   response's energy is left beyond it; the response is low-passed by a cosine taper over
   80-100 Hz, the table's end);
4. the measures of :func:`hsrdyna.outputs.ground_vibration.receiver_measures` over the
   extended record (bands 1-80 Hz), on their own time axis ``receiver_time`` (the extended
   record is longer than the run's ``time``).

The one-way assumption is stated in the file (attribute ``ground_coupling``).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import xarray as xr

from hsrdyna.model.build import Model
from hsrdyna.model.ground import TABLE_F_MAX
from hsrdyna.outputs.ground_vibration import ONE_WAY_ASSUMPTION, receiver_measures_from_response
from hsrdyna.solver.state import RunResult

__all__ = [
    "TABLE_STEP_M",
    "TABLE_STEP_HZ",
    "TABLE_F_MAX",
    "BAND_F_MAX",
    "split_sources",
    "receiver_table",
    "receiver_dataset",
]

TABLE_STEP_M = 1.0  #: distance step of the Green's-function table [m] (first node 1 m)
TABLE_STEP_HZ = 0.25  #: frequency step of the table [Hz]
BAND_F_MAX = 80.0  #: highest one-third-octave band centre of the receivers' levels [Hz]


def split_sources(run: RunResult, n_points: int, n_sources: int) -> tuple[RunResult, np.ndarray]:
    """The run with the user's observation block only, and the sources' ground force per rail.

    The kernel's block is ``[disp(P), acc(P), ground(P), cars]`` with ``P = n_points +
    n_sources`` (the sources after the user's points); the user's block is rebuilt as the
    kernel would have written it without sources.

    Returns
    -------
    run : RunResult
        ``observation`` of shape ``(n_out, 3 n_points + 3 n_cars)``.
    force : ndarray (n_out, n_sources)
        Ground force per rail at each source [N], positive down.
    """
    obs = run.observation
    p, s = n_points, n_sources
    t = p + s
    blocks = [obs[:, :p], obs[:, t : t + p], obs[:, 2 * t : 2 * t + p], obs[:, 3 * t :]]
    user = np.concatenate(blocks, axis=1)
    force = np.array(obs[:, 2 * t + p : 3 * t])
    return replace(run, observation=user), force


def receiver_table(soil, max_distance_m: float):
    """The soil's Green's-function table for distances up to ``max_distance_m`` (cached)."""
    from hsrdyna.soil.table import green_table

    r_top = 50.0 * math.ceil(max_distance_m / 50.0 + 1e-9)
    r = TABLE_STEP_M * np.arange(1, round(r_top / TABLE_STEP_M) + 1)
    f = TABLE_STEP_HZ * np.arange(round(TABLE_F_MAX / TABLE_STEP_HZ) + 1)
    return green_table(soil, r, f)


def receiver_dataset(model: Model, time: np.ndarray, force_per_rail: np.ndarray) -> xr.Dataset:
    """The receivers' variables of one case (module docstring), with what was done stated.

    Parameters
    ----------
    model : Model
        A case with receivers (``model.source_x`` not empty).
    time : ndarray (n_out,)
        The stored sample times [s] (uniform, from 0).
    force_per_rail : ndarray (n_out, n_sources)
        Ground force per rail at each source [N], positive down (:func:`split_sources`).
    """
    from hsrdyna.soil.dispersion import lowest_wave_speed
    from hsrdyna.soil.layers import Soil
    from hsrdyna.soil.propagation import propagate_to_receivers

    cfg = model.config
    soil = Soil.from_config(cfg.soil)
    c_min = lowest_wave_speed(soil)
    sx = np.asarray(model.source_x, dtype=float)
    rx = np.array([r.x for r in cfg.ground.receivers], dtype=float)
    ry = np.array([r.y for r in cfg.ground.receivers], dtype=float)
    dist = np.hypot(rx[:, None] - sx[None, :], ry[:, None])
    table = receiver_table(soil, float(dist.max()))
    dt = float(time[1] - time[0])
    resp = propagate_to_receivers(
        2.0 * force_per_rail, dt, sx, rx, ry, table, c_min=c_min, decay_time_s="auto"
    )
    ds = receiver_measures_from_response(
        resp, rx, ry, cfg.ground.criterion_vdb, f_min=1.0, f_max=BAND_F_MAX
    )
    ds = ds.rename({"time": "receiver_time"})
    ds["receiver_time"].attrs.update(
        long_name="time of the receivers' extended record since the start of the run"
    )
    ds.attrs = {
        "ground_coupling": ONE_WAY_ASSUMPTION,
        "ground_sources": (
            f"{sx.size} vertical point loads at y = 0, x = {sx[0]:.6g} .. {sx[-1]:.6g} m "
            f"({'sleepers' if cfg.track.support == 'discrete' else '0.6 m bays'}), each twice "
            "the per-rail ground force (both rails), static part included"
        ),
        "ground_source_count": int(sx.size),
        "ground_source_start_m": float(sx[0]),
        "ground_source_end_m": float(sx[-1]),
        "soil_c_min_m_per_s": float(c_min),
        "ground_speed_ratio": float(model.speed / c_min),
        "ground_criterion_vdb": float(cfg.ground.criterion_vdb),
        "soil_green_table": (
            f"H(r, f) on r = {table.distance_m[0]:g} .. {table.distance_m[-1]:g} m step "
            f"{TABLE_STEP_M:g} m, f = 0 .. {TABLE_F_MAX:g} Hz step {TABLE_STEP_HZ:g} Hz "
            f"(cache key {table.key[:16]})"
        ),
        "ground_interpolation_error": (
            f"{resp.interpolation_error[0]:.3g} in distance, {resp.interpolation_error[1]:.3g} "
            "in frequency (estimate, relative to max |H|)"
        ),
    }
    return ds
