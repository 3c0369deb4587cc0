"""Validation of the irregularity parameters: a ConfigError naming the dotted key and the rule.

Every message has the form ``"<key> = <value> <unit>: must be <what is allowed>"`` so that a
user can find and fix the key of the configuration (or the argument of the constructor).
"""

from __future__ import annotations

import math
import numbers

from hsrdyna.errors import ConfigError

__all__ = ["finite_number", "positive_number", "non_negative_number", "integer_at_least"]


def finite_number(key: str, value: object, unit: str = "") -> float:
    """``value`` as a finite float, else a ConfigError naming ``key``."""
    suffix = f" {unit}" if unit else ""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(f"{key} = {value!r}{suffix}: must be a finite number")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(f"{key} = {value!r}{suffix}: must be a finite number")
    return v


def positive_number(key: str, value: object, unit: str = "") -> float:
    """``value`` as a finite float > 0, else a ConfigError naming ``key``."""
    v = finite_number(key, value, unit)
    if not v > 0:
        suffix = f" {unit}" if unit else ""
        raise ConfigError(f"{key} = {value!r}{suffix}: must be a finite number > 0")
    return v


def non_negative_number(key: str, value: object, unit: str = "") -> float:
    """``value`` as a finite float >= 0, else a ConfigError naming ``key``."""
    v = finite_number(key, value, unit)
    if not v >= 0:
        suffix = f" {unit}" if unit else ""
        raise ConfigError(f"{key} = {value!r}{suffix}: must be a finite number >= 0")
    return v


def integer_at_least(key: str, value: object, minimum: int) -> int:
    """``value`` as an int >= ``minimum`` (a bool or a float is refused), else a ConfigError."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ConfigError(
            f"{key} = {value!r}: must be an integer >= {minimum} (not a float or a bool)"
        )
    v = int(value)
    if v < minimum:
        raise ConfigError(f"{key} = {value!r}: must be an integer >= {minimum}")
    return v
