"""The ground-vibration side of a case, checked before the solve: sources, validity, size.

Only a case with receivers (``ground.receivers`` not empty) has any of this; without receivers
every function here returns "nothing" and the case runs exactly as before.

Sources (docs/ground_vibration.md, "Sources"): every sleeper (discrete track, at
``track.sleepers.first + j spacing``) or every 0.6 m bay centred at ``x = 0.3 + 0.6 j``
(continuous track) whose bay lies inside the source zone. ``ground.source_zone: {start, end}``
gives the zone; ``null`` takes every sleeper or bay that the train reaches after ``t = 0`` and
leaves before the end of the run: from ``track.mesh.end_margin`` ahead of the leading wheel at
``t = 0`` to ``track.mesh.end_margin`` behind the trailing wheel at the end, so that each source
sees the whole pass-by (the end margin is the distance at which a wheel no longer deflects the
track, docs/limits.md). Each source is recorded by the kernel as an extra observation point
(its ground force per rail, section "What reaches the ground"), the source load is twice that.

Validity: the one-way model (the track solved on its own supports, the soil only receiving the
forces) holds while the train is slow against the soil: ``V >= ground.max_speed_ratio c_min``
is refused before the solve, unless ``solver.allow_unresolved`` (then a warning).
"""

from __future__ import annotations

import math

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.errors import ConfigError

__all__ = [
    "SOURCE_BAY",
    "RECEIVER_MIN_DISTANCE",
    "ZONE_CLEARANCE_M",
    "ZONE_CLEARANCE_PER_Y",
    "TABLE_F_MAX",
    "source_zone",
    "zone_clearance",
    "check_receivers",
    "has_receivers",
    "source_positions",
    "speed_ratio_problem",
    "receiver_bytes",
    "check_receiver_size",
]

#: Bay of the sources on continuous track [m] (centres at 0.3 + 0.6 j).
SOURCE_BAY = 0.6
#: Smallest receiver-source distance [m] (the first node of the Green's-function table).
RECEIVER_MIN_DISTANCE = 1.0
#: Clearance of a receiver from the ends of the source zone: max(ZONE_CLEARANCE_M,
#: ZONE_CLEARANCE_PER_Y y) [m] (the convergence study of docs/ground_vibration.md).
ZONE_CLEARANCE_M = 40.0
ZONE_CLEARANCE_PER_Y = 2.0
#: Last frequency of the soil table [Hz]: the forces are used up to it and tapered to 0 above
#: 0.8 of it, so their Nyquist frequency must exceed it by 25 % (``output.sample_interval <=
#: 0.4 / TABLE_F_MAX``; at or below it the cut would be sharp and ring).
TABLE_F_MAX = 100.0


def has_receivers(cfg: Config) -> bool:
    """True when the case has receivers (and so a soil computation)."""
    return bool(cfg.ground.receivers)


def source_zone(cfg: Config, wheel_offsets: np.ndarray, end_position: float) -> tuple[float, float]:
    """The source zone ``(start, end)`` [m]: ``ground.source_zone`` or the automatic one."""
    zone = cfg.ground.source_zone
    if zone is not None:
        return float(zone.start), float(zone.end)
    d = np.asarray(wheel_offsets, dtype=float)
    margin = cfg.track.mesh.end_margin
    return float(d.max() + margin), float(end_position + d.min() - margin)


def source_positions(cfg: Config, wheel_offsets: np.ndarray, end_position: float) -> np.ndarray:
    """Positions [m] of the ground's sources (empty without receivers).

    Raises
    ------
    ConfigError
        A zone with no source in it (naming ``ground.source_zone`` and the automatic zone).
    """
    if not has_receivers(cfg):
        return np.zeros(0)
    lo, hi = source_zone(cfg, wheel_offsets, end_position)
    if cfg.track.support == "discrete":
        sl = cfg.track.sleepers
        first, step = sl.first, sl.spacing
    else:
        first, step = SOURCE_BAY / 2, SOURCE_BAY
    half = step / 2
    j0 = math.ceil((lo + half - first) / step - 1e-9)
    j1 = math.floor((hi - half - first) / step + 1e-9)
    x = first + step * np.arange(j0, j1 + 1)
    if x.size == 0:
        given = cfg.ground.source_zone
        raise ConfigError(
            f"config key 'ground.source_zone' = "
            f"{'null' if given is None else {'start': given.start, 'end': given.end}}: the zone "
            f"[{lo:.6g}, {hi:.6g}] m holds no whole sleeper or bay of {step:g} m"
            + (
                " (null: from track.mesh.end_margin ahead of the leading wheel at t = 0 to as "
                "far behind the trailing wheel at the end; lengthen the run or give the zone)"
                if given is None
                else ""
            )
        )
    check_receivers(cfg, lo, hi)
    return x


def zone_clearance(y: float) -> float:
    """The distance [m] the source zone must extend on either side of a receiver at ``y`` [m]
    from the centreline: ``max(ZONE_CLEARANCE_M, ZONE_CLEARANCE_PER_Y y)``
    (docs/ground_vibration.md, "Source zone")."""
    return max(ZONE_CLEARANCE_M, ZONE_CLEARANCE_PER_Y * y)


def check_receivers(cfg: Config, lo: float, hi: float) -> None:
    """Refuse receivers closer than :data:`RECEIVER_MIN_DISTANCE` to the centreline, or whose
    result would depend on sources outside the zone ``[lo, hi]`` (:func:`zone_clearance`)."""
    problems = []
    dt = cfg.solver.time_step
    si = cfg.output.sample_interval
    step = dt if si is None else max(1, round(si / dt)) * dt
    if step > 0.4 / TABLE_F_MAX * (1 + 1e-9):
        problems.append(
            f"config key 'output.sample_interval' = {si!r} s (stored every {step:.6g} s): with "
            f"receivers the ground forces must be sampled at least every "
            f"{0.4 / TABLE_F_MAX:g} s (a Nyquist frequency 1.25 x the soil table's last "
            f"frequency {TABLE_F_MAX:g} Hz, so that the taper above it applies; "
            "docs/ground_vibration.md)"
        )
    for i, r in enumerate(cfg.ground.receivers):
        where = f"config key 'ground.receivers[{i}]' = {{x: {r.x:g}, y: {r.y:g}}}"
        if r.y < RECEIVER_MIN_DISTANCE:
            problems.append(
                f"{where}: y < {RECEIVER_MIN_DISTANCE:g} m; the Green's-function table starts "
                f"at {RECEIVER_MIN_DISTANCE:g} m from a source"
            )
            continue
        c = zone_clearance(r.y)
        if not lo + c <= r.x <= hi - c:
            problems.append(
                f"{where}: outside the valid zone x = {lo + c:.6g} .. {hi - c:.6g} m; a "
                f"receiver needs sources over {c:.4g} m (max({ZONE_CLEARANCE_M:g} m, "
                f"{ZONE_CLEARANCE_PER_Y:g} y)) on either side, and the source zone is "
                f"[{lo:.6g}, {hi:.6g}] m (ground.source_zone; null: the train's pass-by, "
                "docs/ground_vibration.md)"
            )
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def speed_ratio_problem(cfg: Config, speed_m_s: float) -> str | None:
    """The text of the speed-ratio limit when the case breaks it, else None."""
    if not has_receivers(cfg):
        return None
    from hsrdyna.soil.dispersion import lowest_wave_speed
    from hsrdyna.soil.layers import Soil

    c_min = lowest_wave_speed(Soil.from_config(cfg.soil))
    ratio = cfg.ground.max_speed_ratio
    if speed_m_s < ratio * c_min:
        return None
    return (
        f"train speed V = {speed_m_s:.4g} m/s ({speed_m_s * 3.6:.4g} km/h) >= "
        f"ground.max_speed_ratio = {ratio:g} x the soil's lowest wave speed c_min = "
        f"{c_min:.4g} m/s (soil.layers) = {ratio * c_min:.4g} m/s: the one-way receiver model "
        "(the track on its own supports, the soil only receiving the forces) is not valid "
        "this close to the soil's wave speed (docs/ground_vibration.md, docs/critical_speed.md)"
    )


def receiver_bytes(n_sources: int, n_samples: int, n_receivers: int) -> int:
    """Memory of the receivers [B]: the sources' three observation columns (n_samples x 3 x
    n_sources x 8 B), a copy of the source forces, the padded record of the receiver
    velocities (about 4 x n_samples x n_receivers x 8 B) and one 64 MiB block of source
    spectra (:func:`hsrdyna.soil.propagation.propagate_to_receivers`)."""
    return int(8 * n_samples * (4 * n_sources + 8 * n_receivers) + 64 * 2**20)


def check_receiver_size(cfg: Config, n_sources: int, n_samples: int) -> None:
    """Refuse receivers and sources whose memory exceeds ``output.max_memory_mb``."""
    if not has_receivers(cfg):
        return
    need = receiver_bytes(n_sources, n_samples, len(cfg.ground.receivers))
    limit = cfg.output.max_memory_mb * 2**20
    if need > limit:
        raise ConfigError(
            f"the receivers would need about {need / 2**20:,.4g} MiB, more than "
            f"output.max_memory_mb = {cfg.output.max_memory_mb:g} MiB: {n_sources:,} sources "
            f"(ground.source_zone) x {n_samples:,} stored samples (output.sample_interval) and "
            f"{len(cfg.ground.receivers)} receivers (ground.receivers); shorten the source "
            "zone, raise output.sample_interval, or raise output.max_memory_mb"
        )
