"""Moving computational window: re-injection of the rail state onto the shifted mesh.

The window keeps one element pattern (fine around the wheels, coarse towards the ends) that
travels with the train in jumps of ``solver.reinjection_interval``. At each jump the rail
state — deflection and rotation, and their first and second time derivatives — is carried to
the new node positions by the Hermite interpolant of the old element that contains each new
node (paper §2.2.1); nodes that enter at the front start at rest. Because the pattern is only
translated, the rail matrices and their factorisation stay the same for the whole run.

The compiled version used by the integrator is :func:`hsrdyna.kernels.step.reinject`; this module
holds the readable numpy reference it is tested against.
"""

from __future__ import annotations

import numpy as np

from hsrdyna.physics.track import hermite_shape

__all__ = ["reinject_reference"]


def reinject_reference(
    offsets: np.ndarray, old_origin: float, new_origin: float, fields: np.ndarray
) -> np.ndarray:
    """Map nodal fields from the mesh at ``old_origin`` to the mesh at ``new_origin``.

    Parameters
    ----------
    offsets : ndarray (n_nodes,)
        Node offsets of the window pattern [m].
    old_origin, new_origin : float
        Absolute positions of the pattern before and after the shift [m].
    fields : ndarray (k, 2 n_nodes)
        Nodal (value, slope) pairs of k fields, e.g. deflection [m, rad], velocity and
        acceleration.

    Returns
    -------
    ndarray (k, 2 n_nodes)
        The fields on the new nodes; zero for nodes outside the old mesh.
    """
    old = old_origin + offsets
    new = new_origin + offsets
    e = np.clip(np.searchsorted(old, new, side="right") - 1, 0, old.size - 2)
    L = old[e + 1] - old[e]
    N, dN = hermite_shape((new - old[e]) / L, L)
    dofs = 2 * e[:, None] + np.arange(4)
    out = np.empty_like(fields)
    for f in range(fields.shape[0]):
        out[f, 0::2] = np.einsum("pk,pk->p", N, fields[f][dofs])
        out[f, 1::2] = np.einsum("pk,pk->p", dN, fields[f][dofs])
    outside = (new < old[0] - 1e-9) | (new > old[-1] + 1e-9)
    out[:, 0::2][:, outside] = 0.0
    out[:, 1::2][:, outside] = 0.0
    return out
