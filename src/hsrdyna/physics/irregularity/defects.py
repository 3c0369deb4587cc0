"""Local rail defects added to the base profile, and the sum of a base profile and defects.

Both are downward dips (eta [m] negative, positive upward) centred at ``position`` x0 [m]:

* :class:`DippedJoint` — ``eta = -alpha (b - |x - x0|)`` for ``|x - x0| <= b``: a V of depth
  ``alpha b`` [m], half angle alpha [rad], half length b [m];
* :class:`Dip` (hanging sleeper, weld, local settlement) — ``eta = -(d/2)(1 - cos(2 pi (x - x0
  + L/2) / L))`` for ``|x - x0| <= L/2``: a cosine dip of depth d [m] and length L [m].

The configuration lists them in ``irregularity.defects`` as
``{kind: dipped_joint, position, half_angle, half_length}`` and
``{kind: dip, position, depth, length}``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from hsrdyna.errors import ConfigError
from hsrdyna.physics.irregularity.base import Irregularity
from hsrdyna.physics.irregularity.checks import finite_number, positive_number

__all__ = [
    "CompositeProfile",
    "Defect",
    "DEFECT_KINDS",
    "Dip",
    "DippedJoint",
    "compose",
    "defect_from_mapping",
    "defects_from_list",
]

KEY = "irregularity.defects"


@dataclass(frozen=True)
class DippedJoint:
    """A dipped joint: ``eta = -alpha (b - |x - x0|)`` [m] for ``|x - x0| <= b``, else 0.

    Attributes
    ----------
    position : float
        x0 [m], the joint.
    half_angle : float
        alpha [rad] (> 0), the slope of each side.
    half_length : float
        b [m] (> 0); the dip is 2 b long and ``alpha b`` deep.
    key : str
        Dotted config key used in error messages.
    """

    position: float
    half_angle: float
    half_length: float
    key: str = field(default=f"{KEY}[]", compare=False, repr=False)

    def __post_init__(self) -> None:
        finite_number(f"{self.key}.position", self.position, "m")
        positive_number(f"{self.key}.half_angle", self.half_angle, "rad")
        positive_number(f"{self.key}.half_length", self.half_length, "m")

    @property
    def depth(self) -> float:
        """alpha b [m]."""
        return float(self.half_angle) * float(self.half_length)

    @property
    def extent(self) -> tuple[float, float]:
        """[x0 - b, x0 + b] [m]."""
        return (
            float(self.position) - float(self.half_length),
            float(self.position) + float(self.half_length),
        )

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """eta(x) [m] at x [m]."""
        r = np.abs(np.asarray(x, dtype=float) - float(self.position))
        b = float(self.half_length)
        return np.where(r <= b, -float(self.half_angle) * (b - r), 0.0)


@dataclass(frozen=True)
class Dip:
    """A cosine dip: ``eta = -(d/2)(1 - cos(2 pi (x - x0 + L/2)/L))`` [m] for |x - x0| <= L/2.

    Attributes
    ----------
    position : float
        x0 [m], the centre (the deepest point).
    depth : float
        d [m] (> 0).
    length : float
        L [m] (> 0).
    key : str
        Dotted config key used in error messages.
    """

    position: float
    depth: float
    length: float
    key: str = field(default=f"{KEY}[]", compare=False, repr=False)

    def __post_init__(self) -> None:
        finite_number(f"{self.key}.position", self.position, "m")
        positive_number(f"{self.key}.depth", self.depth, "m")
        positive_number(f"{self.key}.length", self.length, "m")

    @property
    def extent(self) -> tuple[float, float]:
        """[x0 - L/2, x0 + L/2] [m]."""
        half = float(self.length) / 2
        return (float(self.position) - half, float(self.position) + half)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """eta(x) [m] at x [m]."""
        u = np.asarray(x, dtype=float) - float(self.position)
        length = float(self.length)
        inside = np.abs(u) <= length / 2
        shape = -(float(self.depth) / 2) * (1 - np.cos(2 * np.pi * (u + length / 2) / length))
        return np.where(inside, shape, 0.0)


Defect = DippedJoint | Dip
"""Any local defect."""
DEFECT_KINDS = {"dipped_joint": DippedJoint, "dip": Dip}
"""``kind`` of an ``irregularity.defects`` entry -> its class."""
_FIELDS = {
    "dipped_joint": ("position", "half_angle", "half_length"),
    "dip": ("position", "depth", "length"),
}


def defect_from_mapping(entry: Mapping, key: str) -> Defect:
    """One ``irregularity.defects`` entry (``{kind: ..., ...}``) as a defect; ``key`` names it.

    Raises
    ------
    hsrdyna.errors.ConfigError
        An unknown kind, a missing or unknown field, or a bad value, naming ``key.field``.
    """
    if not isinstance(entry, Mapping):
        raise ConfigError(f"{key} = {entry!r}: must be a mapping with a 'kind'")
    kind = entry.get("kind")
    if kind not in DEFECT_KINDS:
        raise ConfigError(
            f"{key}.kind = {kind!r}: must be one of " + ", ".join(repr(k) for k in DEFECT_KINDS)
        )
    names = _FIELDS[kind]
    missing = [n for n in names if n not in entry]
    unknown = sorted(set(entry) - set(names) - {"kind"})
    if missing:
        raise ConfigError(f"{key}: a {kind} needs {', '.join(names)}; missing {', '.join(missing)}")
    if unknown:
        raise ConfigError(
            f"{key}: unknown field(s) {', '.join(unknown)} for a {kind} "
            f"(allowed: kind, {', '.join(names)})"
        )
    return DEFECT_KINDS[kind](**{n: entry[n] for n in names}, key=key)


def defects_from_list(entries: Sequence[Mapping], key: str = KEY) -> tuple[Defect, ...]:
    """All ``irregularity.defects`` entries; entry ``i`` is named ``key[i]`` in errors."""
    return tuple(defect_from_mapping(e, f"{key}[{i}]") for i, e in enumerate(entries))


@dataclass(frozen=True)
class CompositeProfile:
    """A base profile plus local defects: ``eta = sum of parts`` [m] at x [m].

    Attributes
    ----------
    parts : tuple of Irregularity
        The base profile first, then the defects.
    """

    parts: tuple[Irregularity, ...]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """eta(x) [m] at x [m]: the sum of the parts."""
        x = np.asarray(x, dtype=float)
        total = np.zeros(x.shape)
        for part in self.parts:
            total = total + part(x)
        return total

    @property
    def extent(self) -> tuple[float, float] | None:
        """Smallest interval [m] holding every part's extent (None if all are zero)."""
        ext = [p.extent for p in self.parts if p.extent is not None]
        if not ext:
            return None
        return (min(e[0] for e in ext), max(e[1] for e in ext))


def compose(base: Irregularity, defects: Sequence[Irregularity] = ()) -> Irregularity:
    """The rail profile: ``base`` itself when there is no defect (bitwise the base), else the
    :class:`CompositeProfile` of the base and the defects."""
    if not defects:
        return base
    return CompositeProfile((base, *defects))
