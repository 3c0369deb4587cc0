"""The track on the soil (per rail) and its dynamic stiffness ``D(k, omega)``.

Per rail (each rail carries half of the track mass and of the soil strip):

* the rail, with dynamic stiffness ``R(k, omega)`` per unit length [N/m^2]: Euler-Bernoulli
  ``EI k^4 - m omega^2`` by default, or any callable of ``(k, omega)`` (a Timoshenko rail's);
* the Kelvin layer ``k_f + i omega c_f`` [N/m^2] (rail pads, sleepers and ballast of the
  configuration's continuous foundation);
* half the smeared track mass ``M / 2`` [kg/m] (sleepers and ballast of both rails, ``M``);
* half the dynamic stiffness of the soil under the track's strip, ``K(k, omega) / 2``
  (:func:`hsrdyna.soil.strip.strip_stiffness`);

so that ``D = R + k_f* Z / (k_f* + Z)``, ``k_f* = k_f + i omega c_f``,
``Z = K / 2 - (M / 2) omega^2`` (:func:`track_dynamic_stiffness`). A configuration's track is
:meth:`TrackOnSoil.from_config` (the rail model is chosen there). Loads and displacements
positive downward, ``exp(+i omega t)``. The moving-load solution on it:
:mod:`hsrdyna.soil.moving_load`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hsrdyna.physics.track import rail_dynamic_stiffness
from hsrdyna.soil.strip import Flexibility
from hsrdyna.soil.wavenumber import WavenumberGrid

__all__ = [
    "DEFAULT_TRACK_MASS_PER_LENGTH",
    "DEFAULT_TRACK_WIDTH",
    "DEFAULT_SOIL_LAYERS",
    "RailStiffness",
    "EulerBernoulliRail",
    "TrackOnSoil",
    "track_dynamic_stiffness",
]

#: sleepers and ballast of both rails smeared over the sleeper spacing: (2 125.5 + 2 531.4) / 0.6
DEFAULT_TRACK_MASS_PER_LENGTH = 2190.3
#: width of the strip through which the track loads the soil [m]
DEFAULT_TRACK_WIDTH = 3.0
#: the default soil: one homogeneous half-space
DEFAULT_SOIL_LAYERS: tuple[dict[str, float | None], ...] = (
    {
        "thickness": None,
        "shear_wave_speed": 250.0,
        "compression_wave_speed": 500.0,
        "density": 1900.0,
        "damping_ratio": 0.03,
    },
)

#: a rail's dynamic stiffness per unit length ``R(k, omega)`` [N/m^2] (force per length that
#: holds the rail at a unit displacement ``exp(i (k x + omega t))``), broadcasting
RailStiffness = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class EulerBernoulliRail:
    """Euler-Bernoulli rail: ``R(k, omega) = EI k^4 - m omega^2`` [N/m^2].

    Attributes
    ----------
    bending_stiffness : float
        EI [N m^2].
    mass_per_length : float
        m [kg/m].
    """

    bending_stiffness: float
    mass_per_length: float

    def __call__(self, wavenumber: np.ndarray, angular_frequency: np.ndarray) -> np.ndarray:
        """Dynamic stiffness [N/m^2] at wavenumber [1/m] and angular frequency [rad/s]."""
        k = np.asarray(wavenumber, dtype=float)
        w = np.asarray(angular_frequency, dtype=float)
        return self.bending_stiffness * k**4 - self.mass_per_length * w**2


def _finite_positive(name: str, value: Any, *, allow_zero: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = float("nan")
    ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok or isinstance(value, bool):
        what = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} = {value!r}: must be a finite number {what}")
    return v


@dataclass(frozen=True)
class TrackOnSoil:
    """An infinite straight track on the soil (per rail; the track is symmetric).

    Attributes
    ----------
    bending_stiffness : float
        Rail EI [N m^2].
    rail_mass_per_length : float
        Rail m [kg/m].
    foundation_stiffness, foundation_damping : float
        Kelvin layer per rail, ``k_f`` [N/m^2] and ``c_f`` [N s/m^2].
    track_mass_per_length : float
        Smeared mass of sleepers and ballast of **both** rails [kg/m] (each rail carries half).
    track_width : float
        Width b of the strip that loads the soil [m].
    soil : object
        The soil (:class:`hsrdyna.soil.layers.Soil`, or what ``flexibility`` takes).
    rail_stiffness : callable, optional
        ``R(k, omega)`` [N/m^2] replacing the Euler-Bernoulli rail built from
        ``bending_stiffness`` and ``rail_mass_per_length`` (e.g. a Timoshenko rail).
    flexibility : callable, optional
        The soil's surface flexibility ``H(soil, k_r, omega)``; default the package's
        :func:`hsrdyna.soil.flexibility.surface_flexibility`.
    grid : WavenumberGrid
        Discretisation of the wavenumber integrals.
    """

    bending_stiffness: float
    rail_mass_per_length: float
    foundation_stiffness: float
    foundation_damping: float
    track_mass_per_length: float
    track_width: float
    soil: Any
    rail_stiffness: RailStiffness | None = None
    flexibility: Flexibility | None = None
    grid: WavenumberGrid = WavenumberGrid()

    def __post_init__(self) -> None:
        for name in ("bending_stiffness", "rail_mass_per_length", "foundation_stiffness"):
            _finite_positive(name, getattr(self, name))
        for name in ("foundation_damping", "track_mass_per_length"):
            _finite_positive(name, getattr(self, name), allow_zero=True)
        _finite_positive("track_width", self.track_width)
        layers = getattr(self.soil, "layers", ())
        for i, layer in enumerate(layers if isinstance(layers, tuple | list) else ()):
            beta = getattr(layer, "damping_ratio", None)
            if beta is not None and not beta > 0:
                raise ValueError(
                    f"soil.layers[{i}].damping_ratio = {beta!r}: the moving-load solution needs "
                    "a damped soil (> 0): an undamped layer has real poles in the wavenumber "
                    "integrals once a load is faster than its waves"
                )

    @classmethod
    def from_config(
        cls,
        cfg: Any,
        *,
        soil: Any = None,
        track_mass_per_length: float | None = None,
        track_width: float | None = None,
        rail_stiffness: RailStiffness | None = None,
        flexibility: Flexibility | None = None,
        grid: WavenumberGrid | None = None,
    ) -> TrackOnSoil:
        """The track of a configuration (``track.rail``, ``track.foundation``) on a soil.

        Parameters
        ----------
        cfg : hsrdyna.config.Config
        soil : Soil, list of layer dicts or None
            None: the configuration's ``soil.layers``; a list of dicts is passed to
            :meth:`hsrdyna.soil.layers.Soil.from_config`.
        track_mass_per_length, track_width : float, optional
            [kg/m] (both rails) and [m]; None: the configuration's ``soil`` values.
        rail_stiffness, flexibility, grid
            As the attributes.
        """
        rail, fnd = cfg.track.rail, cfg.track.foundation
        own = getattr(cfg, "soil", None)
        if soil is None and own is not None:
            soil = own
        if track_mass_per_length is None:
            track_mass_per_length = (
                DEFAULT_TRACK_MASS_PER_LENGTH if own is None else own.track_mass_per_length
            )
        if track_width is None:
            track_width = DEFAULT_TRACK_WIDTH if own is None else own.track_width
        return cls(
            bending_stiffness=float(rail.bending_stiffness),
            rail_mass_per_length=float(rail.mass_per_length),
            foundation_stiffness=float(fnd.stiffness),
            foundation_damping=float(fnd.damping),
            track_mass_per_length=float(track_mass_per_length),
            track_width=float(track_width),
            soil=_as_soil(soil) if flexibility is None else soil,
            rail_stiffness=rail_stiffness or rail_dynamic_stiffness(rail),
            flexibility=flexibility,
            grid=WavenumberGrid() if grid is None else grid,
        )

    def rail(self, wavenumber: np.ndarray, angular_frequency: np.ndarray) -> np.ndarray:
        """The rail's dynamic stiffness ``R(k, omega)`` [N/m^2]."""
        if self.rail_stiffness is not None:
            return np.asarray(self.rail_stiffness(wavenumber, angular_frequency))
        return EulerBernoulliRail(self.bending_stiffness, self.rail_mass_per_length)(
            wavenumber, angular_frequency
        )


def _as_soil(soil: Any) -> Any:
    from hsrdyna.soil.layers import Soil

    if soil is None:
        return Soil.from_config([dict(d) for d in DEFAULT_SOIL_LAYERS])
    if isinstance(soil, Soil):
        return soil
    if hasattr(soil, "layers"):  # the config's SoilParams
        return Soil.from_config(soil)
    if isinstance(soil, Sequence) and not isinstance(soil, str | bytes):
        return Soil.from_config([dict(d) for d in soil])
    raise ValueError(
        f"soil = {soil!r:.80}: expected a hsrdyna.soil.layers.Soil, a list of layer dicts "
        "(thickness, shear_wave_speed, compression_wave_speed, density, damping_ratio) or None"
    )


def track_dynamic_stiffness(
    track: TrackOnSoil,
    wavenumber: np.ndarray,
    angular_frequency: np.ndarray,
    strip: np.ndarray,
) -> np.ndarray:
    """``D(k, omega)`` [N/m^2]: the force per length on one rail per unit rail displacement.

    ``D = R + k_f* Z / (k_f* + Z)`` with ``k_f* = k_f + i omega c_f`` and
    ``Z = K / 2 - (M / 2) omega^2`` (``K`` the strip stiffness ``strip``, ``M`` the track mass
    of both rails); downward positive, ``exp(+i omega t)``.
    """
    w = np.asarray(angular_frequency, dtype=float)
    kf = track.foundation_stiffness + 1j * w * track.foundation_damping
    Z = 0.5 * np.asarray(strip) - 0.5 * track.track_mass_per_length * w**2
    return track.rail(wavenumber, w) + kf * Z / (kf + Z)
