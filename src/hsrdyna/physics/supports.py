"""Discrete rail supports and track that changes along the line: DOF layout and assembly.

On discrete track (``track.support: discrete``) the rail rests on a rail pad at every sleeper
``x_j = x_first + j s``. Per rail seat, in series: pad (``k_p``, ``c_p``) -> sleeper mass
``M_s`` -> ballast (``k_b``, ``c_b``) -> ballast mass ``M_b`` -> subgrade (``k_f``, ``c_f``) ->
fixed ground; neighbouring ballast masses may be coupled by a shear spring-damper (``k_w``,
``c_w``; the element between sleepers j and j + 1 takes sleeper j's values). Each support joins
the rail as a point spring-damper at a rail node: the mesh has a node at every sleeper. The
rail itself has no foundation on discrete track. (Zhai, Wang & Lin, J. Sound Vib. 270, 2004.)

DOF layout. Node by node along the rail: the rail deflection ``w_p`` and rotation ``theta_p``,
then, at a sleeper node, the sleeper ``z_s`` and ballast ``z_b`` displacements (all upward
positive, m and rad). Interleaving keeps the band narrow: a rail element couples ``w_p`` with
``theta_{p+1}``, at most ``2 + 2 + 1 = 5`` places apart when node p carries a sleeper, so the
half-bandwidth is 5 (3 on a rail without sleepers); with ballast shear coupling it is the
distance between neighbouring ballast DOFs (6 with two elements per sleeper bay, ``2 + 2k`` with
k elements per bay). ``TrackLayout.rail_dof[p]`` is where node p's deflection is (the kernel's
``rail_dof`` map).

A support whose sleeper mass and every ballast and subgrade value are zero is a pad on rigid
ground: the pad joins the rail to the ground, and that seat's two support DOFs are inert
(unit stiffness, no mass, no load: they stay at zero).

Track sections (``track.sections``) override foundation or sleeper values on stretches
``[start, end)``; a sleeper takes the values of the section that contains ``x_j``, a rail
element (continuous track) those of the section that contains its midpoint.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from hsrdyna.config.params import (
    FoundationParams,
    MeshParams,
    RailParams,
    SleeperParams,
    TrackParams,
)
from hsrdyna.physics.track import (
    Mesh,
    TrackMatrices,
    assemble,
    element_matrices,
    rail_element_matrices,
    window_mesh,
)

__all__ = [
    "SUPPORT_DOFS",
    "TrackLayout",
    "rail_layout",
    "discrete_layout",
    "lattice_origin",
    "discrete_window_mesh",
    "discrete_fixed_mesh",
    "sleeper_values",
    "element_foundation",
    "assemble_track",
    "track_content",
    "ground_support",
    "is_uniform",
    "foundation_of",
]

SUPPORT_DOFS = 2  #: DOFs per rail seat: sleeper z_s, ballast z_b
_VALUE_NAMES = (
    "pad_stiffness",
    "pad_damping",
    "sleeper_mass",
    "ballast_stiffness",
    "ballast_damping",
    "ballast_mass",
    "subgrade_stiffness",
    "subgrade_damping",
    "ballast_shear_stiffness",
    "ballast_shear_damping",
)


@dataclass(frozen=True)
class TrackLayout:
    """Where each track DOF is.

    Attributes
    ----------
    rail_dof : ndarray (n_nodes,) int64
        Index of node p's deflection; its rotation is at ``rail_dof[p] + 1``.
    sleeper_node : ndarray (n_sleepers,) int64
        Rail node of each sleeper (in order along the track).
    sleeper_dof : ndarray (n_sleepers,) int64
        Index of each sleeper's displacement z_s; its ballast mass z_b is at ``+ 1``.
    n_dof : int
        Number of track DOFs.
    """

    rail_dof: np.ndarray
    sleeper_node: np.ndarray
    sleeper_dof: np.ndarray
    n_dof: int

    @property
    def rail_dofs(self) -> np.ndarray:
        """Indices of the rail DOFs in node order ``(w_0, theta_0, w_1, ...)``."""
        return np.stack([self.rail_dof, self.rail_dof + 1], axis=1).ravel()

    @property
    def ballast_dof(self) -> np.ndarray:
        """Index of each sleeper's ballast mass displacement z_b."""
        return self.sleeper_dof + 1


def rail_layout(n_nodes: int) -> TrackLayout:
    """The rail-only layout: node p's DOFs at ``2p, 2p + 1``."""
    empty = np.zeros(0, dtype=np.int64)
    return TrackLayout(2 * np.arange(n_nodes, dtype=np.int64), empty, empty, 2 * n_nodes)


def lattice_origin(sleepers: SleeperParams) -> float:
    """A sleeper position within half a spacing of x = 0 [m] (ties: the one behind), the
    origin of the discrete-track meshes."""
    s = sleepers.spacing
    return float(sleepers.first - s * np.floor(sleepers.first / s + 0.5))


def _is_sleeper(nodes: np.ndarray, sleepers: SleeperParams) -> np.ndarray:
    r = (nodes - sleepers.first) / sleepers.spacing
    return np.abs(r - np.round(r)) < 1e-6


def discrete_layout(mesh: Mesh, sleepers: SleeperParams) -> TrackLayout:
    """The interleaved layout (module docstring) of a mesh with a node at every sleeper."""
    return _layout_of(mesh.n_nodes, np.flatnonzero(_is_sleeper(mesh.nodes, sleepers)))


def _layout_of(n_nodes: int, sleeper_nodes: np.ndarray) -> TrackLayout:
    size = np.full(n_nodes, 2, dtype=np.int64)
    size[sleeper_nodes] += SUPPORT_DOFS
    start = np.concatenate([[0], np.cumsum(size)[:-1]]).astype(np.int64)
    nodes = np.asarray(sleeper_nodes, dtype=np.int64)
    return TrackLayout(start, nodes, start[nodes] + 2, int(size.sum()))


def discrete_window_mesh(
    mesh: MeshParams,
    sleepers: SleeperParams,
    wheel_offsets: np.ndarray,
    interval: float,
    length: float | None = None,
    centre: float = 0.0,
) -> Mesh:
    """The window of :func:`hsrdyna.physics.track.window_mesh` on the sleeper lattice.

    Fine elements around the wheels, and elements of one sleeper spacing towards the window
    ends (``track.mesh.coarse_element_size`` is not used on discrete track: every sleeper needs
    a node). The pattern's origin is the sleeper nearest to x = 0 (:func:`lattice_origin`), so
    a node sits at every sleeper and a shift by whole bays maps the pattern onto itself. A
    train passes its window ``length`` and ``centre`` [m] as for ``window_mesh``.
    """
    o = lattice_origin(sleepers)
    m = replace(mesh, coarse_element_size=sleepers.spacing)
    if length is None and centre == 0.0:  # one car: the window about its centre
        return Mesh(window_mesh(m, wheel_offsets - o, interval).offsets, o)
    # a train: the window of the given length about ``centre`` (relative to car 1's centre)
    return Mesh(window_mesh(m, wheel_offsets - o, interval, length, centre - o).offsets, o)


def discrete_fixed_mesh(x_start: float, x_end: float, h: float, sleepers: SleeperParams) -> Mesh:
    """Uniform mesh of element ``h`` [m] covering [x_start, x_end], on the sleeper lattice."""
    o = lattice_origin(sleepers)
    k0 = int(np.floor((x_start - o) / h + 1e-9))
    k1 = int(np.ceil((x_end - o) / h - 1e-9))
    return Mesh(np.arange(k0, k1 + 1) * h, o)


def _section_index(track: TrackParams, x: np.ndarray) -> np.ndarray:
    """Index of the section containing each x (``[start, end)``), -1 outside every one.

    Positions are compared rounded to 1e-9 m, so that a point on a boundary (a sleeper at
    x = start) belongs to the same section whatever the round-off of ``origin + offset`` at
    the current window position.
    """
    x = np.round(np.asarray(x, dtype=float), 9)
    idx = np.full(x.shape, -1, dtype=np.int64)
    for i, sec in enumerate(track.sections):
        idx[(x >= round(sec.start, 9)) & (x < round(sec.end, 9))] = i
    return idx


def _sleeper_positions(x: np.ndarray, sleepers: SleeperParams) -> np.ndarray:
    """The exact sleeper positions ``x_first + j s`` of the sleepers at (round-off) x."""
    j = np.round((np.asarray(x, dtype=float) - sleepers.first) / sleepers.spacing)
    return sleepers.first + j * sleepers.spacing


def sleeper_values(track: TrackParams, x: np.ndarray) -> dict[str, np.ndarray]:
    """Support values of the sleepers at positions x [m] (sections applied), by key name."""
    idx = _section_index(track, _sleeper_positions(x, track.sleepers))
    groups = [track.sleepers] + [sec.sleepers for sec in track.sections]
    table = np.array([[getattr(g, k) for k in _VALUE_NAMES] for g in groups])
    rows = table[idx + 1]
    return {k: rows[:, i] for i, k in enumerate(_VALUE_NAMES)}


def element_foundation(track: TrackParams, mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """Foundation stiffness and damping of every element (section of its midpoint)."""
    nodes = mesh.nodes
    idx = _section_index(track, 0.5 * (nodes[1:] + nodes[:-1]))
    groups = [track.foundation] + [sec.foundation for sec in track.sections]
    table = np.array([[g.stiffness, g.damping] for g in groups])
    rows = table[idx + 1]
    return rows[:, 0], rows[:, 1]


def is_uniform(track: TrackParams) -> bool:
    """True when no section changes a value that the track's support kind uses."""
    if track.support == "discrete":
        return all(sec.sleepers == track.sleepers for sec in track.sections)
    return all(sec.foundation == track.foundation for sec in track.sections)


def track_content(track: TrackParams, mesh: Mesh) -> bytes:
    """A key that changes exactly when the values under the mesh (at its origin) change."""
    if is_uniform(track):
        return b""
    if track.support == "discrete":
        x = _sleeper_positions(mesh.nodes[_is_sleeper(mesh.nodes, track.sleepers)], track.sleepers)
    else:
        x = 0.5 * (mesh.nodes[1:] + mesh.nodes[:-1])
    return _section_index(track, x).tobytes()


def assemble_track(mesh: Mesh, track: TrackParams) -> tuple[TrackMatrices, TrackLayout]:
    """Banded M, C, K of the whole track on ``mesh`` (at its origin) and their DOF layout.

    Continuous uniform track is :func:`hsrdyna.physics.track.assemble` (bitwise as before) on the
    rail-only layout. The upper banded form has ``bw + 1`` rows, ``bw`` the half-bandwidth.
    """
    if track.support == "continuous":
        layout = rail_layout(mesh.n_nodes)
        if is_uniform(track):
            return assemble(mesh, track.rail, track.foundation), layout
        k, c = element_foundation(track, mesh)
        return _assemble_general(
            mesh.offsets.tobytes(), track.rail, k.tobytes(), c.tobytes(), None, b""
        ), layout
    layout = discrete_layout(mesh, track.sleepers)
    vals = sleeper_values(track, mesh.nodes[layout.sleeper_node])
    table = np.stack([vals[k] for k in _VALUE_NAMES]).tobytes()
    zeros = np.zeros(mesh.n_nodes - 1).tobytes()
    return _assemble_general(
        mesh.offsets.tobytes(), track.rail, zeros, zeros, layout.sleeper_node.tobytes(), table
    ), layout


@lru_cache(maxsize=128)
def _assemble_general(
    offsets_b: bytes,
    rail: RailParams,
    k_b: bytes,
    c_b: bytes,
    sleeper_nodes: bytes | None,
    table_b: bytes,
) -> TrackMatrices:
    offsets = np.frombuffer(offsets_b)
    mesh = Mesh(offsets, 0.0)
    k_el, c_el = np.frombuffer(k_b), np.frombuffer(c_b)
    if sleeper_nodes is None:
        layout = rail_layout(mesh.n_nodes)
        vals: dict[str, np.ndarray] = {}
    else:
        layout = _layout_of(mesh.n_nodes, np.frombuffer(sleeper_nodes, dtype=np.int64))
        table = np.frombuffer(table_b).reshape(len(_VALUE_NAMES), -1)
        vals = {k: table[i] for i, k in enumerate(_VALUE_NAMES)}
    rows: list[np.ndarray] = []
    cols: list[np.ndarray] = []
    mv: list[np.ndarray] = []
    cv: list[np.ndarray] = []
    kv: list[np.ndarray] = []

    def add(i: np.ndarray, j: np.ndarray, m: object, c: object, k: object) -> None:
        i, j = np.broadcast_arrays(np.asarray(i), np.asarray(j))
        shape = i.shape
        rows.append(i.ravel())
        cols.append(j.ravel())
        mv.append(np.broadcast_to(m, shape).ravel())
        cv.append(np.broadcast_to(c, shape).ravel())
        kv.append(np.broadcast_to(k, shape).ravel())

    lengths = np.diff(offsets)
    EI, mr = rail.bending_stiffness, rail.mass_per_length
    rd = layout.rail_dof
    edofs = np.stack([rd[:-1], rd[:-1] + 1, rd[1:], rd[1:] + 1], axis=1)
    if rail.beam == "timoshenko":  # the IIE: consistent mass with rotary inertia, shear
        Me, Ke, NN = rail_element_matrices(rail, lengths)
        for a in range(4):
            for b in range(a, 4):
                add(
                    edofs[:, a],
                    edofs[:, b],
                    Me[:, a, b],
                    c_el * NN[:, a, b],
                    Ke[:, a, b] + k_el * NN[:, a, b],
                )
    else:
        unique, which = np.unique(np.round(lengths, 12), return_inverse=True)
        mats = [element_matrices(float(L)) for L in unique]
        HtH = np.array([m[0] for m in mats])[which]
        BtB = np.array([m[1] for m in mats])[which]
        for a in range(4):
            for b in range(a, 4):
                add(
                    edofs[:, a],
                    edofs[:, b],
                    mr * HtH[:, a, b],
                    c_el * HtH[:, a, b],
                    EI * BtB[:, a, b] + k_el * HtH[:, a, b],
                )
    if sleeper_nodes is not None and layout.sleeper_node.size:
        r = rd[layout.sleeper_node]
        zs, zb = layout.sleeper_dof, layout.sleeper_dof + 1
        kp, cp = vals["pad_stiffness"], vals["pad_damping"]
        kb, cb = vals["ballast_stiffness"], vals["ballast_damping"]
        kf, cf = vals["subgrade_stiffness"], vals["subgrade_damping"]
        ms, mb = vals["sleeper_mass"], vals["ballast_mass"]
        ground = (ms == 0) & (kb == 0) & (cb == 0) & (mb == 0) & (kf == 0) & (cf == 0)
        live = ~ground
        one = ground.astype(float)
        add(r, r, 0.0, cp, kp)
        add(r, zs, 0.0, -cp * live, -kp * live)
        add(zs, zs, ms, (cp + cb) * live, (kp + kb) * live + one)
        add(zs, zb, 0.0, -cb, -kb)
        add(zb, zb, mb, cb + cf, kb + kf + one)
        kw, cw = vals["ballast_shear_stiffness"], vals["ballast_shear_damping"]
        if np.any(kw[:-1] != 0) or np.any(cw[:-1] != 0):
            left, right = zb[:-1], zb[1:]
            add(left, left, 0.0, cw[:-1], kw[:-1])
            add(right, right, 0.0, cw[:-1], kw[:-1])
            add(left, right, 0.0, -cw[:-1], -kw[:-1])
    i, j = np.concatenate(rows), np.concatenate(cols)
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    bw = int((hi - lo).max())
    n = layout.n_dof
    out = []
    for vlist in (mv, cv, kv):
        A = np.zeros((bw + 1, n))
        np.add.at(A, (bw + lo - hi, hi), np.concatenate(vlist))
        A.setflags(write=False)
        out.append(A)
    return TrackMatrices(M=out[0], C=out[1], K=out[2])


def ground_support(
    track: TrackParams, mesh: Mesh, layout: TrackLayout, x: float
) -> tuple[int, float, float]:
    """The ballast-mass DOF of the sleeper nearest to x, and that seat's subgrade values.

    The subgrade force on the ground there is ``k_f z_b + c_f dz_b/dt`` [N] (upward positive
    on the ballast mass). For a moving window the DOF index refers to the mesh at its current
    origin (``mesh``): after a shift by n bays the same sleeper is n sleepers further back.

    Returns
    -------
    dof : int
        Index of z_b in the track state vector.
    k_f, c_f : float
        Subgrade stiffness [N/m] and damping [N s/m] of that seat (sections applied).

    Raises
    ------
    ValueError
        On continuous track or if no sleeper of the mesh is within half a spacing of x.
    """
    if track.support != "discrete" or layout.sleeper_node.size == 0:
        raise ValueError("ground_support needs discrete track (track.support: discrete)")
    xs = mesh.nodes[layout.sleeper_node]
    j = int(np.argmin(np.abs(xs - x)))
    if abs(xs[j] - x) > 0.5 * track.sleepers.spacing + 1e-9:
        raise ValueError(f"no sleeper of the mesh near x = {x} m")
    vals = sleeper_values(track, xs[j : j + 1])
    return (
        int(layout.ballast_dof[j]),
        float(vals["subgrade_stiffness"][0]),
        float(vals["subgrade_damping"][0]),
    )


def foundation_of(track: TrackParams, x: float) -> FoundationParams:
    """The continuous foundation at x [m] (sections applied)."""
    i = int(_section_index(track, np.array([float(x)]))[0])
    return track.foundation if i < 0 else track.sections[i].foundation
