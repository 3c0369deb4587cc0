"""Unit conversions used across hsrdyna (one definition each).

Everything inside the code is SI. Only the study axes are given in the paper's units, and their
names say so (``speed_kmh``, ``wavelength_m``, ``amplitude_mm``).
"""

from __future__ import annotations

__all__ = ["KMH_PER_M_PER_S", "M_PER_MM", "kmh_to_m_per_s", "m_per_s_to_kmh"]

#: km/h in one m/s.
KMH_PER_M_PER_S = 3.6
#: metres in one millimetre.
M_PER_MM = 1e-3


def kmh_to_m_per_s(speed_kmh: float) -> float:
    """Speed [km/h] -> [m/s]."""
    return speed_kmh / KMH_PER_M_PER_S


def m_per_s_to_kmh(speed: float) -> float:
    """Speed [m/s] -> [km/h]."""
    return speed * KMH_PER_M_PER_S
