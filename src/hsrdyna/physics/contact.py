"""Non-linear Hertz wheel-rail contact (paper eq. 9, docs/model.md §4).

Penetration ``delta = (r + eta) - v_w`` [m]: rail deflection plus irregularity at the contact
point minus the wheel displacement (all positive upward). The force ``f = K_H delta**1.5`` [N]
for ``delta > 0`` and exactly ``0`` otherwise (loss of contact); ``f`` pushes the wheel up and
the rail down.
"""

from __future__ import annotations

import numpy as np

__all__ = ["zhai_hertz_constant", "hertz_constant", "hertz_force", "linearised_stiffness"]


def zhai_hertz_constant(wheel_radius: float) -> float:
    """Zhai's Hertz constant ``K_H = G**-1.5``, ``G = 4.57e-8 R**-0.149`` [N/m^1.5].

    Parameters
    ----------
    wheel_radius : float
        Wheel radius R [m].
    """
    G = 4.57e-8 * wheel_radius**-0.149
    return G**-1.5


def hertz_constant(configured: float | None, wheel_radius: float) -> float:
    """The configured K_H [N/m^1.5], or Zhai's value when it is ``None``."""
    return zhai_hertz_constant(wheel_radius) if configured is None else float(configured)


def hertz_force(delta: np.ndarray | float, k_h: float) -> np.ndarray:
    """Contact force ``K_H max(delta, 0)**1.5`` [N] for penetration ``delta`` [m]."""
    d = np.maximum(np.asarray(delta, dtype=float), 0.0)
    return k_h * d * np.sqrt(d)


def linearised_stiffness(k_h: float, load: float) -> float:
    """Tangent stiffness of the Hertz spring at static load P [N]: ``1.5 K_H^(2/3) P^(1/3)``."""
    return 1.5 * k_h ** (2.0 / 3.0) * load ** (1.0 / 3.0)
