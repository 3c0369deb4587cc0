"""Rail on a Kelvin foundation in Hermite-cubic Euler-Bernoulli finite elements.

Each node carries the deflection ``w`` [m] (positive upward) and the rotation
``theta = dw/dx`` [rad]; global DOF ``2*i`` is ``w`` of node ``i`` and ``2*i + 1`` its
rotation. Element matrices follow the paper's eqs. 6-8: consistent mass ``m ∫HᵀH``, bending
stiffness ``EI ∫H''ᵀH''`` and a consistent Kelvin foundation ``k ∫HᵀH``, ``c ∫HᵀH``.
Global matrices are symmetric banded (upper bandwidth 3) and stored in LAPACK's upper form,
``ab[3 + i - j, j] = A[i, j]`` for ``i <= j`` (the form of :func:`scipy.linalg.cholesky_banded`).

The mesh ends are free (no constraint): the foundation alone holds the beam, and the ends are
kept far enough from every wheel (``track.mesh.end_margin``) that they do not matter.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache, partial

import numpy as np

from hsrdyna.config.params import FoundationParams, MeshParams, RailParams
from hsrdyna.physics import timoshenko as _timo

__all__ = [
    "BANDWIDTH",
    "Mesh",
    "TrackMatrices",
    "element_matrices",
    "hermite_shape",
    "rail_shape",
    "timoshenko_rail",
    "rail_element_matrices",
    "in_element_deflection",
    "rail_dynamic_stiffness",
    "uniform_mesh",
    "window_mesh",
    "assemble",
    "banded_to_dense",
    "interpolation_vector",
    "rail_deflection_at",
]

BANDWIDTH = 3


def hermite_shape(xi: np.ndarray | float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Hermite cubic shape functions and their x-derivatives at local coordinate ``xi``.

    Parameters
    ----------
    xi : float or array
        Local coordinate ``(x - x_left) / length`` in [0, 1].
    length : float
        Element length [m].

    Returns
    -------
    N, dN : ndarray, shape (..., 4)
        Values [m/m, m] and x-derivatives [1/m, 1] for the DOFs (w1, theta1, w2, theta2).
    """
    xi = np.asarray(xi, dtype=float)
    x2, x3 = xi * xi, xi * xi * xi
    N = np.stack(
        [1 - 3 * x2 + 2 * x3, length * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, length * (x3 - x2)],
        axis=-1,
    )
    dN = np.stack(
        [
            (-6 * xi + 6 * x2) / length,
            1 - 4 * xi + 3 * x2,
            (6 * xi - 6 * x2) / length,
            3 * x2 - 2 * xi,
        ],
        axis=-1,
    )
    return N, dN


def timoshenko_rail(rail: RailParams | None) -> _timo.TimoshenkoRail | None:
    """The Timoshenko rail of ``rail`` when ``track.rail.beam`` is ``timoshenko``, else None."""
    if rail is None or rail.beam != "timoshenko":
        return None
    return _timo.TimoshenkoRail(
        rail.youngs_modulus,
        rail.second_moment_of_area,
        rail.mass_per_length,
        rail.shear_modulus,
        rail.shear_coefficient,
        rail.area,
    )


def rail_shape(
    xi: np.ndarray | float, length: np.ndarray | float, rail: RailParams | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The rail element's deflection weights and rotation weights at ``xi``.

    Euler-Bernoulli (``rail`` None or ``beam: euler_bernoulli``): :func:`hermite_shape`
    (the rotation is ``dw/dx``). Timoshenko: the IIE's ``N_w`` and ``N_theta`` with the
    element's own ``Phi = 12 EI / (kappa G A h^2)``.
    """
    t = timoshenko_rail(rail)
    if t is None:
        return hermite_shape(xi, length)
    h = np.asarray(length, dtype=float)
    phi = 12.0 * t.bending_stiffness / (t.shear_stiffness * h * h)
    return _timo.iie_shape(xi, h, phi)


def rail_element_matrices(
    rail: RailParams, lengths: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per element of ``lengths`` [m]: the rail's mass [kg], its stiffness [N/m] and the
    foundation's unit matrix ``∫NᵀN`` [m], each (n_el, 4, 4). Euler-Bernoulli: ``m HᵀH``,
    ``EI BᵀB``, ``HᵀH`` (the same products as the assembly always formed); Timoshenko: the
    IIE's consistent mass (translational + rotary), stiffness (bending + shear) and
    ``∫N_wᵀN_w`` (:func:`hsrdyna.physics.timoshenko.element_matrices`)."""
    unique, which = np.unique(np.round(lengths, 12), return_inverse=True)
    t = timoshenko_rail(rail)
    if t is None:
        mats = [element_matrices(float(L)) for L in unique]
        HtH = np.array([m[0] for m in mats])[which]
        BtB = np.array([m[1] for m in mats])[which]
        return rail.mass_per_length * HtH, rail.bending_stiffness * BtB, HtH
    mats3 = [_timo.element_matrices(t, float(L)) for L in unique]
    Me = np.array([m[0] for m in mats3])[which]
    Ke = np.array([m[1] for m in mats3])[which]
    NN = np.array([m[2] for m in mats3])[which]
    return Me, Ke, NN


def element_matrices(length: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit element matrices of length ``length`` [m].

    Returns
    -------
    HtH : ndarray (4, 4)
        ``∫ HᵀH dx`` [m] (times m: consistent mass; times k or c: foundation).
    BtB : ndarray (4, 4)
        ``∫ H''ᵀH'' dx`` [1/m³] (times EI: bending stiffness).
    """
    L = length
    HtH = (
        L
        / 420.0
        * np.array(
            [
                [156, 22 * L, 54, -13 * L],
                [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                [54, 13 * L, 156, -22 * L],
                [-13 * L, -3 * L * L, -22 * L, 4 * L * L],
            ]
        )
    )
    BtB = (
        1.0
        / L**3
        * np.array(
            [
                [12, 6 * L, -12, 6 * L],
                [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                [-12, -6 * L, 12, -6 * L],
                [6 * L, 2 * L * L, -6 * L, 4 * L * L],
            ]
        )
    )
    return HtH, BtB


@dataclass(frozen=True)
class Mesh:
    """Node positions of a 1-D rail mesh.

    Attributes
    ----------
    offsets : ndarray
        Node positions relative to the mesh reference point [m], strictly increasing.
    origin : float
        Absolute track position of the reference point [m]; nodes are at ``origin + offsets``.
    """

    offsets: np.ndarray
    origin: float = 0.0

    @property
    def nodes(self) -> np.ndarray:
        """Absolute node positions x [m]."""
        return self.origin + self.offsets

    @property
    def element_lengths(self) -> np.ndarray:
        """Element lengths [m]."""
        return np.diff(self.offsets)

    @property
    def n_nodes(self) -> int:
        return self.offsets.size

    @property
    def n_dof(self) -> int:
        return 2 * self.offsets.size

    def shifted(self, distance: float) -> Mesh:
        """The same element pattern moved ``distance`` metres along the track."""
        return Mesh(self.offsets, self.origin + distance)


def _lattice(start: float, stop: float, h: float, unit: float) -> np.ndarray:
    """Integer multiples of ``unit`` from start to stop (inclusive) in steps of h."""
    step = round(h / unit)
    return np.arange(round(start / unit), round(stop / unit) + 1, step)


def uniform_mesh(x_start: float, x_end: float, element_size: float) -> Mesh:
    """Uniform mesh on the lattice ``k * element_size`` covering [x_start, x_end]."""
    k0 = int(np.floor(x_start / element_size + 1e-9))
    k1 = int(np.ceil(x_end / element_size - 1e-9))
    return Mesh(np.arange(k0, k1 + 1) * element_size)


def window_mesh(
    mesh: MeshParams,
    wheel_offsets: np.ndarray,
    reinjection_interval: float,
    length: float | None = None,
    centre: float = 0.0,
) -> Mesh:
    """Graded window mesh around the car centre (origin 0), fine around the wheels.

    The window spans ``±window_length/2`` about the car centre; elements are
    ``fine_element_size`` from ``fine_zone_margin`` behind the trailing wheel to
    ``fine_zone_margin + reinjection_interval`` ahead of the leading wheel (the train advances
    up to one re-injection interval on a mesh before it is shifted), and
    ``coarse_element_size`` elsewhere. All nodes lie on a lattice of ``fine_element_size``
    whose coarse part is aligned to ``coarse_element_size``, so that a shift by the
    re-injection interval maps the pattern onto itself.

    A train passes its window ``length`` [m] (default ``window_length``) and ``centre`` [m]
    relative to the reference point (car 1's centre); the ends are rounded outwards to the
    coarse lattice.
    """
    hf, hc = mesh.fine_element_size, mesh.coarse_element_size
    half = (mesh.window_length if length is None else length) / 2
    lo = np.floor((wheel_offsets.min() - mesh.fine_zone_margin) / hc) * hc
    hi = np.ceil((wheel_offsets.max() + mesh.fine_zone_margin + reinjection_interval) / hc) * hc
    w0, w1 = -np.ceil(half / hc - 1e-9) * hc, np.ceil(half / hc - 1e-9) * hc
    if centre != 0.0:
        w0 = np.floor((centre - half) / hc + 1e-9) * hc
        w1 = np.ceil((centre + half) / hc - 1e-9) * hc
    lo, hi = max(lo, w0), min(hi, w1)
    k = np.unique(
        np.concatenate(
            [_lattice(w0, lo, hc, hf), _lattice(lo, hi, hf, hf), _lattice(hi, w1, hc, hf)]
        )
    )
    return Mesh(k * hf)


@dataclass(frozen=True)
class TrackMatrices:
    """Banded (upper form, shape (4, n_dof)) mass, damping and stiffness of the rail.

    M [kg], C [N s/m], K [N/m] in the units of the DOFs (w in m, theta in rad).
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray


def assemble(mesh: Mesh, rail: RailParams, foundation: FoundationParams) -> TrackMatrices:
    """Assemble the rail's banded M, C, K on ``mesh`` (free ends).

    The result depends only on the element pattern, not on the mesh origin, so it is cached:
    every case of a study and every shift of a window share one assembly.
    """
    return _assemble(mesh.offsets.tobytes(), rail, foundation)


@lru_cache(maxsize=16)
def _assemble(offsets: bytes, rail: RailParams, foundation: FoundationParams) -> TrackMatrices:
    lengths = np.diff(np.frombuffer(offsets))
    n = 2 * (lengths.size + 1)
    M = np.zeros((BANDWIDTH + 1, n))
    C = np.zeros_like(M)
    K = np.zeros_like(M)
    EI = rail.bending_stiffness
    first = 2 * np.arange(lengths.size)
    if rail.beam == "timoshenko":
        Me, Ke, NN = rail_element_matrices(rail, lengths)
        for a in range(4):
            for b in range(a, 4):
                rows, cols = first + a, first + b
                band = BANDWIDTH + rows - cols
                np.add.at(M, (band, cols), Me[:, a, b])
                np.add.at(C, (band, cols), foundation.damping * NN[:, a, b])
                np.add.at(K, (band, cols), Ke[:, a, b] + foundation.stiffness * NN[:, a, b])
        for A in (M, C, K):
            A.setflags(write=False)
        return TrackMatrices(M=M, C=C, K=K)
    unique, which = np.unique(np.round(lengths, 12), return_inverse=True)
    mats = [element_matrices(float(L)) for L in unique]
    HtH = np.array([m[0] for m in mats])[which]  # (n_el, 4, 4)
    BtB = np.array([m[1] for m in mats])[which]
    for a in range(4):
        for b in range(a, 4):
            rows, cols = first + a, first + b
            band = BANDWIDTH + rows - cols
            np.add.at(M, (band, cols), rail.mass_per_length * HtH[:, a, b])
            np.add.at(C, (band, cols), foundation.damping * HtH[:, a, b])
            np.add.at(K, (band, cols), EI * BtB[:, a, b] + foundation.stiffness * HtH[:, a, b])
    for A in (M, C, K):
        A.setflags(write=False)
    return TrackMatrices(M=M, C=C, K=K)


def banded_to_dense(ab: np.ndarray) -> np.ndarray:
    """Full symmetric matrix from upper banded storage (for tests and small problems)."""
    u, n = ab.shape[0] - 1, ab.shape[1]
    A = np.zeros((n, n))
    for d in range(u + 1):
        idx = np.arange(d, n)
        A[idx - d, idx] = ab[u - d, d:]
        A[idx, idx - d] = ab[u - d, d:]
    return A


def interpolation_vector(
    mesh: Mesh, x: float, rail: RailParams | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Global DOF indices and Hermite weights that evaluate the deflection at position x.

    ``w(x) = weights @ u[dofs]``; the same weights spread a point force onto the nodes. A
    Timoshenko ``rail`` gives the IIE weights (:func:`rail_shape`).

    Raises
    ------
    ValueError
        If x lies outside the mesh.
    """
    nodes = mesh.nodes
    if not nodes[0] <= x <= nodes[-1]:
        raise ValueError(f"x = {x} m is outside the mesh [{nodes[0]}, {nodes[-1]}] m")
    e = min(int(np.searchsorted(nodes, x, side="right")) - 1, nodes.size - 2)
    L = nodes[e + 1] - nodes[e]
    N, _ = rail_shape((x - nodes[e]) / L, L, rail)
    return 2 * e + np.arange(4), N


def rail_deflection_at(
    nodes: np.ndarray, rail: np.ndarray, x: np.ndarray, beam: RailParams | None = None
) -> np.ndarray:
    """Rail deflection [m] at positions x [m] by Hermite interpolation (the IIE's for a
    Timoshenko ``beam``); NaN outside the mesh.

    Parameters
    ----------
    nodes : ndarray (n_nodes,)
        Absolute node positions [m], increasing.
    rail : ndarray (2 n_nodes,)
        Nodal deflections [m] and rotations [rad], ``(w, theta)`` per node.
    x : array_like
        Positions to evaluate [m].
    """
    x = np.asarray(x, dtype=float)
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    L = nodes[e + 1] - nodes[e]
    N, _ = rail_shape((x - nodes[e]) / L, L, beam)
    dofs = 2 * e[:, None] + np.arange(4)
    w = np.einsum("pk,pk->p", N, rail[dofs])
    return np.where((x >= nodes[0]) & (x <= nodes[-1]), w, np.nan)


def in_element_deflection(
    nodes: np.ndarray, x: np.ndarray, rail: RailParams | None, force: np.ndarray
) -> np.ndarray | float:
    """What the element's interpolation misses of the rail's deflection [m] (downward
    positive) under point forces ``force`` [N] (compressive positive) at ``x`` [m]: Timoshenko
    ``c(h, xi) f`` (:func:`hsrdyna.physics.timoshenko.in_element_compliance`), Euler-Bernoulli
    0. The rail under a wheel is ``N_w u - c f`` (upward positive)."""
    t = timoshenko_rail(rail)
    if t is None:
        return 0.0
    x = np.atleast_1d(np.asarray(x, dtype=float))
    f = np.broadcast_to(np.asarray(force, dtype=float), x.shape)
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    h = nodes[e + 1] - nodes[e]
    xi = np.clip((x - nodes[e]) / h, 0.0, 1.0)
    pairs = zip(h, xi, strict=True)
    c = np.array([_timo.in_element_compliance(t, float(a), float(b)) for a, b in pairs])
    return c * f


def rail_dynamic_stiffness(
    rail: RailParams | None,
) -> Callable[[np.ndarray, np.ndarray], np.ndarray] | None:
    """The Timoshenko rail's wavenumber-domain dynamic stiffness ``R(k, omega)`` [N/m^2]
    (:func:`hsrdyna.physics.timoshenko.timoshenko_dynamic_stiffness`) as a callable of
    ``(k, omega)`` for ``beam: timoshenko``; None for Euler-Bernoulli (``EI k^4 - m w^2``)."""
    t = timoshenko_rail(rail)
    if t is None:
        return None
    return partial(_timo_stiffness, rail=t)


def _timo_stiffness(k: np.ndarray, omega: np.ndarray, rail: _timo.TimoshenkoRail) -> np.ndarray:
    return _timo.timoshenko_dynamic_stiffness(k, omega, rail)
