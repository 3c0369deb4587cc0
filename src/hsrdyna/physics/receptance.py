"""Point receptance of the finite-element track: ``(K + i omega C - omega^2 M) u = F``.

The matrices are those the time integrator uses
(:func:`hsrdyna.physics.supports.assemble_track` on a long fixed mesh), so the receptance shows
the track the solver sees: on discrete track the full-track resonance (rail and sleepers on the
ballast and subgrade), the rail-on-pad resonance and the pinned-pinned resonance of the rail
between sleepers.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_banded

from hsrdyna.config.loader import Config
from hsrdyna.config.params import RailParams
from hsrdyna.physics.supports import TrackLayout, assemble_track, discrete_fixed_mesh
from hsrdyna.physics.track import (
    Mesh,
    TrackMatrices,
    in_element_deflection,
    interpolation_vector,
    uniform_mesh,
)

__all__ = ["point_receptance", "track_receptance", "pinned_pinned_frequency"]


def pinned_pinned_frequency(spacing: float, bending_stiffness: float, mass: float) -> float:
    """``(pi / (2 s^2)) sqrt(EI / m)`` [Hz]: the first mode of a rail span between rigid
    supports ``s`` [m] apart (EI [N m^2], m [kg/m])."""
    return float(np.pi / (2 * spacing**2) * np.sqrt(bending_stiffness / mass))


def point_receptance(
    track: TrackMatrices,
    layout: TrackLayout,
    mesh: Mesh,
    x: float,
    frequencies: np.ndarray,
    rail: RailParams | None = None,
) -> np.ndarray:
    """Rail deflection per unit force at x for a harmonic force at x [m/N], per frequency [Hz].

    Complex ``w(x) / F`` with ``F exp(i omega t)`` downward positive taken as a force on the
    rail; the sign is that of a compliance (positive real part at low frequency). A
    Timoshenko ``rail`` (the matrices must be its IIE assembly) interpolates through the IIE
    weights and adds the in-element compliance ``c(h, xi)`` under the load, as the kernel's
    contact does (docs/timoshenko.md).
    """
    bw = track.K.shape[0] - 1
    n = layout.n_dof
    dofs, w = interpolation_vector(mesh, float(x), rail)
    extra = float(np.sum(in_element_deflection(mesh.nodes, float(x), rail, 1.0)))
    d = layout.rail_dofs[dofs]
    F = np.zeros(n, dtype=complex)
    F[d] = w
    out = np.empty(len(frequencies), dtype=complex)
    for i, f in enumerate(np.asarray(frequencies, dtype=float)):
        om = 2 * np.pi * f
        upper = track.K - om * om * track.M + 1j * om * track.C  # (bw + 1, n) upper form
        ab = np.zeros((2 * bw + 1, n), dtype=complex)
        ab[: bw + 1] = upper
        for k in range(1, bw + 1):  # lower diagonals from the symmetric upper ones
            ab[bw + k, : n - k] = upper[bw - k, k:]
        u = solve_banded((bw, bw), ab, F)
        out[i] = w @ u[d] + extra
    return out


def track_receptance(
    cfg: Config, frequencies: np.ndarray, positions: dict[str, float], length: float = 120.0
) -> dict[str, np.ndarray]:
    """Point receptance [m/N] at named positions x [m] of a long fixed mesh of ``cfg``'s track.

    The mesh spans ``[-length/2, length/2]`` with the fine element size (and on discrete track
    the sleeper lattice); its ends are far enough that the track's own damping absorbs what
    reaches them in the band shown.
    """
    h = cfg.track.mesh.fine_element_size
    if cfg.track.support == "discrete":
        mesh = discrete_fixed_mesh(-length / 2, length / 2, h, cfg.track.sleepers)
    else:
        mesh = uniform_mesh(-length / 2, length / 2, h)
    tr, layout = assemble_track(mesh, cfg.track)
    rail = cfg.track.rail
    return {
        k: point_receptance(tr, layout, mesh, x, frequencies, rail) for k, x in positions.items()
    }
