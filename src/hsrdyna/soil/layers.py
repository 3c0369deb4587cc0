"""A horizontally layered viscoelastic soil: layers, validation and complex moduli.

Conventions
-----------
* ``z`` points down; the surface is ``z = 0``; layers are listed top first and the last one,
  with ``thickness=None``, is the underlying half-space.
* Time dependence ``exp(+i omega t)``. Hysteretic (frequency independent) damping ``beta``
  enters through complex moduli ``mu* = rho C_s^2 (1 + 2 i beta sgn(omega))`` and
  ``(lambda + 2 mu)* = rho C_p^2 (1 + 2 i beta sgn(omega))``. The ``sgn(omega)`` keeps the
  soil dissipative for negative frequencies; at ``omega = 0`` the moduli are real.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

__all__ = ["Layer", "Soil", "DEFAULT_LAYERS", "poisson_ratio"]

_KEYS = ("thickness", "shear_wave_speed", "compression_wave_speed", "density", "damping_ratio")

#: The default soil: one homogeneous half-space (config ``soil.layers``).
DEFAULT_LAYERS: tuple[dict[str, float | None], ...] = (
    {
        "thickness": None,
        "shear_wave_speed": 250.0,
        "compression_wave_speed": 500.0,
        "density": 1900.0,
        "damping_ratio": 0.03,
    },
)


def poisson_ratio(shear_wave_speed: float, compression_wave_speed: float) -> float:
    """Poisson's ratio ``nu = (C_p^2 - 2 C_s^2) / (2 (C_p^2 - C_s^2))`` [1] from speeds [m/s]."""
    cs2 = float(shear_wave_speed) ** 2
    cp2 = float(compression_wave_speed) ** 2
    return (cp2 - 2.0 * cs2) / (2.0 * (cp2 - cs2))


def _number(where: str, value: Any, *, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{where} = {value!r}: a number is required")
    x = float(value)
    if not math.isfinite(x) or x < 0.0 or (x == 0.0 and not allow_zero):
        allowed = "a finite number >= 0" if allow_zero else "a finite number > 0"
        raise ValueError(f"{where} = {value!r}: {allowed} is required")
    return x


@dataclass(frozen=True)
class Layer:
    """One soil layer (or the half-space when ``thickness`` is ``None``).

    Parameters
    ----------
    thickness : float or None
        Layer thickness [m] (> 0); ``None`` for the underlying half-space.
    shear_wave_speed : float
        ``C_s`` [m/s] (> 0).
    compression_wave_speed : float
        ``C_p`` [m/s]; Poisson's ratio must lie in ``[0, 0.5)``, i.e. ``C_p >= sqrt(2) C_s``.
    density : float
        ``rho`` [kg/m^3] (> 0).
    damping_ratio : float
        Hysteretic damping ratio ``beta`` [1] (>= 0, < 0.5).
    """

    thickness: float | None
    shear_wave_speed: float
    compression_wave_speed: float
    density: float
    damping_ratio: float

    def __post_init__(self) -> None:
        self._validate("layer")

    def _validate(self, where: str) -> None:
        if self.thickness is not None:
            _number(f"{where}.thickness", self.thickness)
        cs = _number(f"{where}.shear_wave_speed", self.shear_wave_speed)
        cp = _number(f"{where}.compression_wave_speed", self.compression_wave_speed)
        _number(f"{where}.density", self.density)
        beta = _number(f"{where}.damping_ratio", self.damping_ratio, allow_zero=True)
        if beta >= 0.5:
            raise ValueError(f"{where}.damping_ratio = {beta!r}: a value in [0, 0.5) is required")
        if cp <= cs:
            raise ValueError(
                f"{where}.compression_wave_speed = {cp!r}: must exceed shear_wave_speed = {cs!r}"
                f" (Poisson's ratio in [0, 0.5) needs C_p >= sqrt(2) C_s = {math.sqrt(2) * cs:.6g})"
            )
        nu = poisson_ratio(cs, cp)
        if not 0.0 <= nu < 0.5:
            raise ValueError(
                f"{where}.compression_wave_speed = {cp!r}: Poisson's ratio {nu:.6g} with "
                f"shear_wave_speed = {cs!r} is outside [0, 0.5) (needs C_p >= sqrt(2) C_s = "
                f"{math.sqrt(2) * cs:.6g})"
            )

    @property
    def poisson_ratio(self) -> float:
        """Poisson's ratio ``nu`` [1]."""
        return poisson_ratio(self.shear_wave_speed, self.compression_wave_speed)

    def shear_modulus(self, angular_frequency: Any = 0.0) -> np.ndarray:
        """Complex shear modulus ``mu* = rho C_s^2 (1 + 2 i beta sgn omega)`` [Pa]."""
        s = np.sign(np.asarray(angular_frequency, dtype=float))
        mu = self.density * self.shear_wave_speed**2
        return mu * (1.0 + 2j * self.damping_ratio * s)

    def constrained_modulus(self, angular_frequency: Any = 0.0) -> np.ndarray:
        """Complex P-wave modulus ``(lambda + 2 mu)* = rho C_p^2 (1 + 2 i beta sgn omega)`` [Pa]."""
        s = np.sign(np.asarray(angular_frequency, dtype=float))
        m = self.density * self.compression_wave_speed**2
        return m * (1.0 + 2j * self.damping_ratio * s)

    def as_dict(self) -> dict[str, float | None]:
        """The layer as a config mapping."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class Soil:
    """A layered soil, top layer first, the last entry the half-space (``thickness=None``)."""

    layers: tuple[Layer, ...] = tuple(Layer(**d) for d in DEFAULT_LAYERS)  # type: ignore[arg-type]

    def __post_init__(self) -> None:
        layers = tuple(self.layers)
        object.__setattr__(self, "layers", layers)
        if not layers:
            raise ValueError("soil.layers = []: at least one entry (the half-space) is required")
        for i, layer in enumerate(layers):
            where = f"soil.layers[{i}]"
            if not isinstance(layer, Layer):
                raise ValueError(f"{where} = {layer!r}: a Layer is required")
            layer._validate(where)
            last = i == len(layers) - 1
            if last and layer.thickness is not None:
                raise ValueError(
                    f"{where}.thickness = {layer.thickness!r}: the last layer is the half-space"
                    " and must have thickness null (None)"
                )
            if not last and layer.thickness is None:
                raise ValueError(
                    f"{where}.thickness = None: only the last layer may be the half-space; "
                    "a layer above it needs a thickness > 0 [m]"
                )

    @classmethod
    def from_config(cls, layers: Soil | Sequence[Mapping[str, Any] | Layer] | None) -> Soil:
        """Build a soil from ``soil.layers`` (a list of mappings), a ``Soil`` or ``None`` (default).

        Raises
        ------
        ValueError
            An unknown or missing key, a value that is not a positive finite number, a
            Poisson's ratio outside ``[0, 0.5)``, a half-space that is not last or a last layer
            with a thickness; the message names ``soil.layers[i].key``, the value and what is
            allowed.
        """
        if layers is None:
            return cls()
        if isinstance(layers, Soil):
            return layers
        if dataclasses.is_dataclass(layers) and hasattr(layers, "layers"):
            layers = layers.layers  # the config's SoilParams
        if isinstance(layers, (str, bytes, Mapping)) or not isinstance(layers, Sequence):
            raise ValueError(f"soil.layers = {layers!r}: a list of layer mappings is required")
        out = []
        for i, item in enumerate(layers):
            where = f"soil.layers[{i}]"
            if isinstance(item, Layer):
                out.append(item)
                continue
            if dataclasses.is_dataclass(item) and not isinstance(item, type):
                item = dataclasses.asdict(item)  # the config's SoilLayerParams
            if not isinstance(item, Mapping):
                raise ValueError(
                    f"{where} = {item!r}: a mapping with keys {list(_KEYS)} is required"
                )
            unknown = [k for k in item if k not in _KEYS]
            if unknown:
                raise ValueError(f"{where}.{unknown[0]}: unknown key (allowed: {', '.join(_KEYS)})")
            missing = [k for k in _KEYS if k not in item]
            if missing:
                raise ValueError(
                    f"{where}.{missing[0]}: missing key (required: {', '.join(_KEYS)})"
                )
            values = dict(item)
            thickness = values["thickness"]
            if thickness is not None:
                thickness = _number(f"{where}.thickness", thickness)
            kwargs: dict[str, Any] = {"thickness": thickness}
            for key in _KEYS[1:]:
                kwargs[key] = _number(
                    f"{where}.{key}", values[key], allow_zero=key == "damping_ratio"
                )
            try:
                out.append(Layer(**kwargs))
            except ValueError as exc:  # name the index
                raise ValueError(str(exc).replace("layer.", f"{where}.", 1)) from None
        return cls(tuple(out))

    def as_config(self) -> list[dict[str, float | None]]:
        """The soil as ``soil.layers`` (a list of mappings)."""
        return [layer.as_dict() for layer in self.layers]

    @property
    def is_homogeneous(self) -> bool:
        """True for a single half-space."""
        return len(self.layers) == 1

    @property
    def thicknesses(self) -> tuple[float, ...]:
        """The finite layer thicknesses [m], top first (the half-space excluded)."""
        return tuple(float(layer.thickness) for layer in self.layers[:-1])  # type: ignore[arg-type]
