"""Solver studies of the real-track kinds: dipped joint vs the P2 formula, wheel flat vs speed,
and the convergence of each new kind in time step and mesh.

Each function runs its cases and returns a table (:class:`pandas.DataFrame`); the workflow
writes them to ``docs/data/`` (:mod:`.tables` names the files) and
:func:`hsrdyna.verification.track_checks.tracks_check` judges them.

* :func:`dipped_joint_study`: a dipped joint (``irregularity.kind: none`` plus one
  ``dipped_joint``) at each speed; the peak contact force of wheel 1 against the British Rail
  P2 formula (Jenkins et al., 1974) with the track mapped to an effective mass, stiffness and
  damping (:func:`hsrdyna.verification.track_checks.track_point_model`).
* :func:`wheel_flat_study`: a rounded wheel flat on wheel 1 at each speed, 20-300 km/h.
* :func:`tracks_convergence`: a short random zone, a dipped joint and a wheel flat, each at
  the default time step and mesh against dt/4 and h/2 (comparison rows, tolerance 1 %).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.units import kmh_to_m_per_s
from hsrdyna.verification.studies import run_case
from hsrdyna.verification.tables import comparison_row
from hsrdyna.verification.track_checks import p2_formula, track_point_model

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "DIPPED_JOINT",
    "LONG_DIPPED_JOINT",
    "P2_SPEEDS_KMH",
    "WHEEL_FLAT",
    "FLAT_SPEEDS_KMH",
    "FLAT_SOLVER",
    "TRACKS_CONVERGENCE_TOLERANCE",
    "convergence_cases",
    "dipped_joint_overrides",
    "wheel_flat_overrides",
    "dipped_joint_study",
    "wheel_flat_study",
    "tracks_convergence",
]

#: the dipped joint of the P2 study: 2 alpha = 4 mrad, b = 1 m each side (2 mm deep), at 20 m
DIPPED_JOINT: dict[str, float] = {"position": 20.0, "half_angle": 0.002, "half_length": 1.0}
#: the same angle with 6 m ramps: the long-ramp limit the P2 formula assumes
LONG_DIPPED_JOINT: dict[str, float] = {"position": 20.0, "half_angle": 0.002, "half_length": 6.0}
#: speeds of the P2 study [km/h]
P2_SPEEDS_KMH: tuple[float, ...] = (50.0, 100.0, 150.0, 200.0, 250.0, 300.0)
#: the wheel flat of the flat study: 50 mm long on wheel 1 (0.34 mm deep with R = 0.46 m)
WHEEL_FLAT: dict[str, float] = {"wheel": 1, "length": 0.05, "first_contact": 12.0}
#: speeds of the flat study [km/h]
FLAT_SPEEDS_KMH: tuple[float, ...] = (
    20.0,
    30.0,
    40.0,
    50.0,
    60.0,
    70.0,
    80.0,
    90.0,
    100.0,
    120.0,
    140.0,
    160.0,
    180.0,
    200.0,
    250.0,
    300.0,
)
#: solver settings of the flat study: 20 steps over the flat at 300 km/h, and the fine mesh
#: the resolution limits ask for there (docs/limits.md)
FLAT_SOLVER: dict[str, float] = {"solver.time_step": 2.5e-5, "track.mesh.fine_element_size": 0.125}
#: DAF at the default dt and mesh vs dt/4 and h/2 [1]
TRACKS_CONVERGENCE_TOLERANCE = 0.01
#: low-pass cut-off that separates the P2 force from higher-frequency content [Hz]
P2_LOWPASS_HZ = 150.0


def dipped_joint_overrides(joint: Mapping[str, float] = DIPPED_JOINT) -> dict[str, Any]:
    """Overrides of a perfect rail with one dipped joint (every step stored)."""
    return {
        "irregularity.kind": "none",
        "irregularity.defects": [{"kind": "dipped_joint", **joint}],
        "output.sample_interval": None,
    }


def wheel_flat_overrides(flat: Mapping[str, float] = WHEEL_FLAT) -> dict[str, Any]:
    """Overrides of a perfect rail with one wheel flat."""
    return {"irregularity.kind": "none", "irregularity.wheel_flats": [dict(flat)]}


def dipped_joint_study(
    cfg: Config,
    speeds_kmh: Sequence[float] = P2_SPEEDS_KMH,
    joints: Sequence[Mapping[str, float]] = (DIPPED_JOINT, LONG_DIPPED_JOINT),
) -> pd.DataFrame:
    """Peak contact force of wheel 1 on a dipped joint against the P2 formula, per speed.

    Returns
    -------
    DataFrame
        One row per joint and speed: ``speed_kmh, half_angle_rad, half_length_m, P0_N,
        P2_formula_N, peak_N`` (largest contact force of wheel 1 over the run),
        ``peak_lowpass_N`` (of the force low-passed at :data:`P2_LOWPASS_HZ`, zero phase),
        ``ratio`` (= peak / P2 formula), ``ratio_lowpass``, ``contact_loss`` (wheel 1 left
        the rail), and the track mapping ``Kt_N_per_m, Mt_kg, Ct_N_s_per_m, Mu_kg``.
    """
    import pandas as pd
    from scipy.signal import butter, sosfiltfilt

    tm = track_point_model(cfg)
    rows = []
    for joint, v in ((j, v) for j in joints for v in speeds_kmh):
        ds = run_case(
            cfg.replace(dipped_joint_overrides(joint)), allow_unresolved=True, speed_kmh=v
        )
        f = ds.contact_force.sel(wheel=1).values
        fs = 1.0 / float(ds.attrs["time_step_s"]) / int(ds.attrs["sample_stride"])
        low = sosfiltfilt(butter(4, P2_LOWPASS_HZ, fs=fs, output="sos"), f)
        p0 = float(ds.static_wheel_load.sel(wheel=1))
        p2 = p2_formula(p0, 2 * joint["half_angle"], kmh_to_m_per_s(v), tm)
        peak = float(ds.max_contact_force.sel(wheel=1))
        rows.append(
            {
                "speed_kmh": float(v),
                "half_angle_rad": float(joint["half_angle"]),
                "half_length_m": float(joint["half_length"]),
                "P0_N": p0,
                "P2_formula_N": p2,
                "peak_N": peak,
                "peak_lowpass_N": float(low.max()),
                "ratio": peak / p2,
                "ratio_lowpass": float(low.max()) / p2,
                "contact_loss": bool(ds.contact_loss.sel(wheel=1)),
                "Kt_N_per_m": tm.stiffness,
                "Mt_kg": tm.mass,
                "Ct_N_s_per_m": tm.damping,
                "Mu_kg": tm.unsprung_mass,
            }
        )
    return pd.DataFrame(rows)


def wheel_flat_study(
    cfg: Config,
    speeds_kmh: Sequence[float] = FLAT_SPEEDS_KMH,
    flat: Mapping[str, float] = WHEEL_FLAT,
    solver: Mapping[str, float] = FLAT_SOLVER,
) -> pd.DataFrame:
    """Peak contact force of the flatted wheel against speed.

    Returns
    -------
    DataFrame
        One row per speed: ``speed_kmh, flat_length_m, flat_depth_m, P0_N, peak_N,
        min_N, daf, contact_loss, contact_loss_fraction, wall_s`` (wall time, not
        reproducible).
    """
    import pandas as pd

    c = cfg.replace({**wheel_flat_overrides(flat), **solver})
    w = int(flat["wheel"])
    depth = float(flat["length"]) ** 2 / (16 * c.vehicle.wheel_radius)
    rows = []
    for v in speeds_kmh:
        t = time.perf_counter()
        ds = run_case(c, allow_unresolved=True, speed_kmh=v)
        rows.append(
            {
                "speed_kmh": float(v),
                "flat_length_m": float(flat["length"]),
                "flat_depth_m": depth,
                "P0_N": float(ds.static_wheel_load.sel(wheel=w)),
                "peak_N": float(ds.max_contact_force.sel(wheel=w)),
                "min_N": float(ds.min_contact_force.sel(wheel=w)),
                "daf": float(ds.daf.sel(wheel=w)),
                "contact_loss": bool(ds.contact_loss.sel(wheel=w)),
                "contact_loss_fraction": float(ds.contact_loss_fraction.sel(wheel=w)),
                "wall_s": time.perf_counter() - t,
            }
        )
    return pd.DataFrame(rows)


def convergence_cases() -> dict[str, tuple[dict[str, Any], float]]:
    """Name -> (overrides, speed [km/h]) of the convergence study of the new kinds.

    A 30 m German-high random zone (seed 0) at 300 km/h, the dipped joint of the P2 study at
    200 km/h, the wheel flat of the flat study at 100 km/h (near its maximum).
    """
    return {
        "random German high, 30 m": (
            {
                "irregularity.kind": "random",
                "irregularity.random.level": "high",
                "irregularity.random.length": 30.0,
            },
            300.0,
        ),
        "dipped joint": (dipped_joint_overrides(), 200.0),
        "wheel flat": (wheel_flat_overrides(), 100.0),
    }


def tracks_convergence(
    cfg: Config, tolerance: float = TRACKS_CONVERGENCE_TOLERANCE
) -> pd.DataFrame:
    """DAF of each new kind at the default dt and mesh against dt/4 and h/2.

    Returns
    -------
    DataFrame
        Comparison rows (:data:`~.tables.COMPARISON_COLUMNS`, ``wavelength_m`` and
        ``amplitude_mm`` NaN: not a sinusoid) of every wheel, plus ``case`` (the kind) and
        ``wall_default_s``, ``wall_refined_s`` (not reproducible).
    """
    import pandas as pd

    dt0, h0 = cfg.solver.time_step, cfg.track.mesh.fine_element_size
    rows = []
    for name, (overrides, v) in convergence_cases().items():
        base = cfg.replace(overrides)
        fine = base.replace(
            {
                "solver.time_step": dt0 / 4,
                "track.mesh.fine_element_size": h0 / 2,
                "solver.allow_unresolved": True,
            }
        )
        t0 = time.perf_counter()
        a = run_case(base, allow_unresolved=True, speed_kmh=v)
        t1 = time.perf_counter()
        b = run_case(fine, allow_unresolved=True, speed_kmh=v)
        t2 = time.perf_counter()
        for w in a.wheel.values:
            rows.append(
                {
                    **comparison_row(
                        {"speed_kmh": v, "wavelength_m": np.nan, "amplitude_mm": np.nan},
                        int(w),
                        float(a.daf.sel(wheel=w)),
                        float(b.daf.sel(wheel=w)),
                        tolerance,
                    ),
                    "case": name,
                    "wall_default_s": t1 - t0,
                    "wall_refined_s": t2 - t1,
                }
            )
    return pd.DataFrame(rows)
