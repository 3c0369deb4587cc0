"""Cross-key checks of a built configuration: what the schema cannot say about one key alone
(the bogies must not overlap, the mesh must hold the train, the supports and sections must
fit the mesh and the window, the cars of a train must agree). Each returns the problems it
finds; :func:`hsrdyna.config.loader.config_from_dict` raises them as one ConfigError.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from hsrdyna.errors import ConfigError

if TYPE_CHECKING:  # annotations only: the loader imports these checks
    from hsrdyna.config.loader import Config

__all__: list[str] = []


def _check_train(cfg: Config) -> list[str]:
    """The train's own consistency: per-car entries, car length, a hand-set window."""
    t, m, s = cfg.train, cfg.track.mesh, cfg.solver
    problems = []
    cars = int(t.cars)
    vehicles = t.vehicles or (cfg.vehicle,) * cars
    if t.vehicles and len(t.vehicles) != cars:
        problems.append(
            f"config key 'train.vehicles' has {len(t.vehicles)} entries: must be empty or "
            f"one per car (train.cars = {cars})"
        )
        return problems
    for i, v in enumerate(vehicles):
        span = 2 * (v.bogie_half_distance + v.wheelbase_half)
        if t.vehicles and v.wheelbase_half >= v.bogie_half_distance:
            problems.append(
                f"config key 'train.vehicles.{i}.wheelbase_half' = {v.wheelbase_half}: must be "
                f"smaller than bogie_half_distance = {v.bogie_half_distance}"
            )
        if cars > 1 and t.car_length <= span:
            problems.append(
                f"config key 'train.car_length' = {t.car_length}: not longer than the wheelbase "
                f"span 2 (Lc + Lt) = {span:g} m of car {i + 1} (the wheels of neighbouring cars "
                f"would overlap or coincide); use train.car_length > {span:g} m"
            )
            break
    if t.window_length is not None and s.mode == "window" and not problems:
        reach = max(v.bogie_half_distance + v.wheelbase_half for v in (vehicles[0], vehicles[-1]))
        need = (cars - 1) * t.car_length + 2 * (reach + s.reinjection_interval + m.end_margin)
        if t.window_length < need - 1e-9:
            problems.append(
                f"config key 'train.window_length' = {t.window_length}: too short for the "
                f"train of {cars} cars (needs >= {need:.4g} m: the train's wheels plus "
                f"solver.reinjection_interval = {s.reinjection_interval} m and "
                f"track.mesh.end_margin = {m.end_margin} m at each end)"
            )
    return problems


def _check_consistency(cfg: Config) -> None:
    v, m, s = cfg.vehicle, cfg.track.mesh, cfg.solver
    problems = []
    if v.wheelbase_half >= v.bogie_half_distance:
        problems.append(
            f"config key 'vehicle.wheelbase_half' = {v.wheelbase_half}: must be smaller than "
            f"vehicle.bogie_half_distance = {v.bogie_half_distance} (the bogies would overlap)"
        )
    ratio = m.coarse_element_size / m.fine_element_size
    if cfg.track.support == "continuous" and (
        ratio < 1 - 1e-12 or abs(ratio - round(ratio)) > 1e-9
    ):
        problems.append(
            f"config key 'track.mesh.coarse_element_size' = {m.coarse_element_size}: must be a "
            f"whole multiple (>= 1) of track.mesh.fine_element_size = {m.fine_element_size}"
        )
    ratio = s.reinjection_interval / m.fine_element_size
    if ratio < 1 - 1e-12 or abs(ratio - round(ratio)) > 1e-9:
        problems.append(
            f"config key 'solver.reinjection_interval' = {s.reinjection_interval}: must be a "
            f"whole multiple (>= 1) of track.mesh.fine_element_size = {m.fine_element_size} "
            f"(the shifted window then keeps its element pattern and node lattice)"
        )
    half_vehicle = v.bogie_half_distance + v.wheelbase_half
    clearance = m.window_length / 2 - half_vehicle - s.reinjection_interval
    if s.mode == "window" and clearance < m.end_margin:
        problems.append(
            f"config key 'track.mesh.window_length' = {m.window_length}: too short; the outer "
            f"wheels come within {clearance:.3g} m of a window end, less than "
            f"track.mesh.end_margin = {m.end_margin} m (needs window_length >= "
            f"{2 * (half_vehicle + s.reinjection_interval + m.end_margin):.4g} m)"
        )
    problems += _check_supports(cfg)
    problems += _check_possible(cfg)
    problems += _check_train(cfg)
    problems += _check_ground(cfg)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def _check_ground(cfg: Config) -> list[str]:
    """The soil's layers as physics (Poisson's ratio, the half-space last), the source zone,
    and the mesh a Timoshenko rail needs."""
    from hsrdyna.soil.layers import Soil  # the soil's own validation, one implementation

    problems = []
    try:
        Soil.from_config(cfg.soil)
    except ValueError as exc:  # "soil.layers[i].key = value: why"
        key, _, rest = str(exc).partition(" ")
        problems.append(f"config key '{key}' {rest}")
    zone = cfg.ground.source_zone
    if zone is not None and not zone.end > zone.start:
        problems.append(
            f"config key 'ground.source_zone' = {{start: {zone.start}, end: {zone.end}}}: end "
            "must be greater than start"
        )
    if cfg.track.rail.beam == "timoshenko":
        problems += _check_timoshenko_mesh(cfg)
    return problems


#: Largest rail element [m] for a Timoshenko rail (docs/timoshenko.md, element-size rule):
#: with the in-element contact compliance 0.1 m holds the contact force per unit irregularity
#: within 0.5 % to 2 kHz and the pinned-pinned frequency of 0.6 m bays within 0.5 %.
TIMOSHENKO_MAX_ELEMENT = 0.1


def _check_timoshenko_mesh(cfg: Config) -> list[str]:
    """A mesh too coarse for the Timoshenko rail's contact (the element misses shear
    deflection under the wheel, an error of first order in h) is refused."""
    h = cfg.track.mesh.fine_element_size
    if h <= TIMOSHENKO_MAX_ELEMENT * (1 + 1e-9):
        return []
    ok = TIMOSHENKO_MAX_ELEMENT
    where = "continuous track"
    if cfg.track.support == "discrete":  # a whole divisor of the sleeper spacing
        sp = cfg.track.sleepers.spacing
        ok = sp / math.ceil(sp / TIMOSHENKO_MAX_ELEMENT - 1e-9)
        where = f"discrete track, {sp:g} m sleeper spacing"
    return [
        f"config key 'track.mesh.fine_element_size' = {h:g} m: too coarse for "
        f"track.rail.beam = 'timoshenko' (the contact on the Timoshenko rail converges only "
        f"with elements <= {TIMOSHENKO_MAX_ELEMENT:g} m, docs/timoshenko.md); use "
        f"track.mesh.fine_element_size = {ok:.6g} ({where}) with "
        "solver.reinjection_interval a whole multiple of it"
    ]


def _check_supports(cfg: Config) -> list[str]:
    """Consistency of track.support, track.sleepers and track.sections with the mesh and the
    window (the ranges and types are the schema's)."""
    t, m, s = cfg.track, cfg.track.mesh, cfg.solver
    problems: list[str] = []
    for i, sec in enumerate(t.sections):
        key = f"track.sections[{i}]"
        if not sec.end > sec.start:
            problems.append(
                f"config key '{key}': start = {sec.start:g} m, end = {sec.end:g} m; a section "
                f"must end after it starts ([start, end) with end > start)"
            )
        if i and sec.start < t.sections[i - 1].end - 1e-12:
            problems.append(
                f"config key '{key}': start = {sec.start:g} m overlaps the previous section "
                f"[{t.sections[i - 1].start:g}, {t.sections[i - 1].end:g}) m; sections must "
                f"not overlap and must be listed in order along the track"
            )
        other = "sleepers" if t.support == "continuous" else "foundation"
        if other in sec.overrides:
            problems.append(
                f"config key '{key}.{other}' is given but track.support = {t.support!r} has "
                f"no {other} (continuous track: foundation; discrete track: sleepers)"
            )
    if t.support != "discrete":
        return problems
    sleepers = [("track.sleepers", t.sleepers)] + [
        (f"track.sections[{i}].sleepers", sec.sleepers) for i, sec in enumerate(t.sections)
    ]
    for key, sp in sleepers:
        ballast = (
            sp.ballast_stiffness,
            sp.ballast_damping,
            sp.ballast_mass,
            sp.subgrade_stiffness,
            sp.subgrade_damping,
        )
        if sp.sleeper_mass == 0 and any(v != 0 for v in ballast):
            problems.append(
                f"config key '{key}.sleeper_mass' = 0 with a non-zero ballast or subgrade: a "
                f"massless sleeper between pad and ballast is not allowed (give the sleeper a "
                f"mass, or set every ballast and subgrade value to 0 for pads on rigid ground)"
            )
        if sp.spacing != t.sleepers.spacing or sp.first != t.sleepers.first:
            problems.append(
                f"config key '{key}': spacing and first must be those of track.sleepers "
                f"({t.sleepers.spacing:g} m, {t.sleepers.first:g} m); a section changes the "
                f"support values, not the sleeper positions"
            )
    sp = t.sleepers.spacing
    hf = m.fine_element_size
    ratio = sp / hf
    if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
        allowed = ", ".join(f"{sp / k:.6g}" for k in range(1, 7))
        problems.append(
            f"config key 'track.mesh.fine_element_size' = {hf:g} m: on discrete track "
            f"(track.support = 'discrete') track.sleepers.spacing = {sp:g} m must be a whole "
            f"multiple of it, so that a rail node sits at every sleeper; allowed fine element "
            f"sizes: {allowed} m, ..."
        )
    ratio = s.reinjection_interval / sp
    if s.mode == "window" and (
        abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1
    ):
        problems.append(
            f"config key 'solver.reinjection_interval' = {s.reinjection_interval:g} m: on "
            f"discrete track the window shifts by whole sleeper bays; it must be a whole "
            f"multiple (>= 1) of track.sleepers.spacing = {sp:g} m (e.g. "
            f"{max(1, round(ratio)) * sp:.6g} m)"
        )
    return problems


def _check_possible(cfg: Config) -> list[str]:
    """Input no physical case has, refused with the reason: a wheel flat longer than the
    wheel's chord 2R, a track left without static support, a random zone that starts with a
    step (neighbouring cars whose wheels overlap: :func:`_check_train`)."""
    t, irr = cfg.train, cfg.irregularity
    problems = []
    cars = int(t.cars)
    vehicles = t.vehicles or (cfg.vehicle,) * cars
    for i, flat in enumerate(irr.wheel_flats):
        wheel = int(flat.wheel)
        v = vehicles[min(max(wheel - 1, 0) // 4, len(vehicles) - 1)]
        if flat.length >= 2 * v.wheel_radius:
            problems.append(
                f"config key 'irregularity.wheel_flats[{i}].length' = {flat.length:g} m: a flat "
                f"is a chord of the wheel, shorter than its diameter 2R = "
                f"{2 * v.wheel_radius:g} m (wheel_radius {v.wheel_radius:g} m); real flats are "
                f"a few centimetres long"
            )
    problems += _unsupported(cfg)
    problems += _bounded(cfg)
    rnd = irr.random
    if irr.kind == "random" and rnd.taper == 0:
        problems.append(
            "config key 'irregularity.random.taper' = 0: the random zone would start and end "
            "with a step of the rail profile, which the point contact takes as an impact of "
            "any size (no physical rail has it); use a taper > 0 m (default 5 m, e.g. one "
            "longest wavelength)"
        )
    return problems


def _unsupported(cfg: Config) -> list[str]:
    """A support chain with a zero stiffness leaves the rail (or a sleeper or ballast mass)
    without static support: the static deflection under the train has no solution."""
    t = cfg.track
    if t.support != "discrete":
        return []
    problems = []
    sleepers = [("track.sleepers", t.sleepers)] + [
        (f"track.sections[{i}].sleepers", sec.sleepers) for i, sec in enumerate(t.sections)
    ]
    for key, sp in sleepers:
        why = None
        if sp.pad_stiffness == 0:
            why = ("pad_stiffness", "the rail rests on nothing")
        elif sp.sleeper_mass > 0 and sp.ballast_stiffness == 0:
            why = ("ballast_stiffness", "the sleepers rest on nothing")
        elif sp.ballast_mass > 0 and sp.ballast_stiffness > 0 and sp.subgrade_stiffness == 0:
            why = ("subgrade_stiffness", "the ballast masses rest on nothing")
        if why is not None:
            problems.append(
                f"config key '{key}.{why[0]}' = 0: {why[1]}, the track has no static support "
                f"under the train's weight (give it a stiffness > 0 N/m)"
            )
    return problems


#: Most terms (harmonics x grid points) the random profile's exact sum may take: 2e9 terms
#: are some 10 s and bounded memory; checked when the config is loaded, before any array.
MAX_HARMONIC_TERMS = 2_000_000_000


def _bounded(cfg: Config) -> list[str]:
    """Allocations that grow with an input, bounded before anything is allocated: the
    random profile's harmonics times its grid points (spacing wavelength_min / 32)."""
    from hsrdyna.physics.irregularity.random_profile import GRID_POINTS_PER_MIN_WAVELENGTH

    rnd = cfg.irregularity.random
    if cfg.irregularity.kind != "random":
        return []
    points = rnd.length / (rnd.wavelength_min / GRID_POINTS_PER_MIN_WAVELENGTH) + 1
    terms = float(rnd.harmonics) * points
    if terms > MAX_HARMONIC_TERMS:
        return [
            f"config key 'irregularity.random.harmonics' = {rnd.harmonics:,}: with a zone of "
            f"irregularity.random.length = {rnd.length:g} m sampled every wavelength_min / "
            f"{GRID_POINTS_PER_MIN_WAVELENGTH:g} = "
            f"{rnd.wavelength_min / GRID_POINTS_PER_MIN_WAVELENGTH:.3g} m the profile's sum "
            f"has {terms:.3g} terms, more than {MAX_HARMONIC_TERMS:.3g}; use fewer harmonics "
            f"(default 2000; <= {MAX_HARMONIC_TERMS / points:,.0f} here) or a shorter zone"
        ]
    return []
