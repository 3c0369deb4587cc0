"""A case packed into the compiled kernel's arrays (layout: :mod:`hsrdyna.kernels.abi`,
docs/kernel.md): the control and parameter vectors, the banded track operators by diagonals
and their packed Cholesky factor, the vehicle blocks, the wheels, the observation points, the
output arrays, the output stride and the steps at which the window's track changes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import cholesky_banded

from hsrdyna.config.params import TrackParams
from hsrdyna.kernels import abi
from hsrdyna.model.build import Model
from hsrdyna.outputs.observation import (
    ground_bay,
    nearest_sleeper,
    observation_row,
)
from hsrdyna.physics.supports import (
    SUPPORT_DOFS,
    TrackLayout,
    is_uniform,
    sleeper_values,
    track_content,
)
from hsrdyna.physics.track import (
    Mesh,
    TrackMatrices,
    in_element_deflection,
    rail_deflection_at,
    timoshenko_rail,
)
from hsrdyna.physics.vehicle import WHEEL_DOFS
from hsrdyna.solver.chains import CHAIN_BW, CHAIN_MIN_ROWS, chain_factor
from hsrdyna.solver.state import NewmarkConstants, State

__all__ = [
    "PackedCase",
    "band_diagonals",
    "pack_case",
    "pack_track",
    "sample_stride",
    "scaled_factor",
    "snapshot_steps",
    "track_segments",
]


def carry_map(layout: TrackLayout, offsets: np.ndarray, shift: float) -> np.ndarray:
    """The kernel's ``carry`` map of a track layout for a window shift of ``shift`` [m] (whole
    bays).

    Rail DOFs are re-injected (``CARRY_RAIL``); the sleeper and ballast DOFs of the sleeper
    at node p take those of the old sleeper at the same place (old offset = offset +
    shift); sleepers entering at the front start at rest (``CARRY_REST``).
    """
    carry = np.full(layout.n_dof, abi.CARRY_RAIL, dtype=np.int64)
    if layout.sleeper_node.size == 0:
        return carry
    off = offsets[layout.sleeper_node]
    target = off + shift
    k = np.clip(np.searchsorted(off, target - 1e-9), 0, off.size - 1)
    found = np.abs(off[k] - target) < 1e-9
    for d in range(SUPPORT_DOFS):
        carry[layout.sleeper_dof + d] = np.where(found, layout.sleeper_dof[k] + d, abi.CARRY_REST)
    return carry


def pack_points(track: TrackParams, points: np.ndarray) -> np.ndarray:
    """The kernel's ``points`` array (N_POINT_F, n_points), rows ``PT_*`` of
    :mod:`hsrdyna.kernels.abi`: each point's x [m] and, on discrete track, its nearest
    sleeper's position [m], subgrade stiffness [N/m] and damping [N s/m] (zero otherwise)."""
    x = np.asarray(points, dtype=float)
    out = np.zeros((abi.N_POINT_F, x.size))
    out[abi.PT_X] = x
    if track.support == "discrete" and x.size:
        xs = nearest_sleeper(track, x)
        vals = sleeper_values(track, xs)
        out[abi.PT_SLEEPER] = xs
        out[abi.PT_KF] = vals["subgrade_stiffness"]
        out[abi.PT_CF] = vals["subgrade_damping"]
    return out


def sleeper_ground_force(
    packed: np.ndarray, nodes: np.ndarray, layout: TrackLayout, u: np.ndarray, v: np.ndarray
) -> np.ndarray:
    """Each point's nearest-sleeper subgrade force ``-(k_f z_b + c_f ż_b)`` [N] (downward), as
    the kernel computes it, for one track state (numpy).

    Parameters
    ----------
    packed : ndarray (N_POINT_F, n_points)
        The points as :func:`pack_points` packs them (discrete track).
    nodes : ndarray (n_nodes,)
        Absolute node positions of the mesh the state belongs to [m].
    layout : TrackLayout
        DOF layout of that mesh.
    u, v : ndarray (n_dof,)
        Track displacement [m] and velocity [m/s] (all DOFs).

    Returns
    -------
    ndarray (n_points,)
        0 where the point's sleeper is not a node of the mesh.
    """
    xs = nodes[layout.sleeper_node]
    out = np.zeros(packed.shape[1])
    for p in range(packed.shape[1]):
        j = np.flatnonzero(np.abs(xs - packed[abi.PT_SLEEPER, p]) < 1e-6)
        if j.size:
            d = int(layout.ballast_dof[j[0]])
            out[p] = -(packed[abi.PT_KF, p] * u[d] + packed[abi.PT_CF, p] * v[d])
    return out


def scaled_factor(cb: np.ndarray) -> np.ndarray:
    """Pack an upper banded Cholesky factor (half-bandwidth ``bw``, ``A = Uᵀ U``) for the
    kernel's solve.

    ``cb`` is the (bw + 1, n) upper form of :func:`scipy.linalg.cholesky_banded`. Row ``j`` of
    the result (n, 2 bw + 1) holds ``1 / U[j, j]``, the forward coefficients
    ``U[j-k, j] / U[j, j]`` (k = 1..bw) and the backward ones ``U[j, j+k] / U[j, j]``. Dividing
    by the diagonal once here leaves one multiply-add on the critical path of each row, and one
    cache line holds all a row needs (bw = 3).
    """
    bw, n = cb.shape[0] - 1, cb.shape[1]
    inv = 1.0 / cb[bw]
    fac = np.zeros((n, 2 * bw + 1))
    fac[:, 0] = inv
    for k in range(1, bw + 1):
        fac[k:, k] = cb[bw - k, k:] * inv[k:]
        fac[: n - k, bw + k] = cb[bw - k, k:] * inv[: n - k]
    return fac


def band_diagonals(ab: np.ndarray) -> np.ndarray:
    """Symmetric upper-banded storage (bw + 1, n) -> the 2 bw + 1 diagonals (2 bw + 1, n) with
    ``D[bw + d, i] = A[i, i + d]`` (zero outside the matrix), the kernel's predictor layout."""
    bw, n = ab.shape[0] - 1, ab.shape[1]
    D = np.zeros((2 * bw + 1, n))
    D[bw] = ab[bw]
    for d in range(1, bw + 1):
        D[bw + d, : n - d] = ab[bw - d, d:]
        D[bw - d, d:] = ab[bw - d, d:]
    return D


def sample_stride(model: Model) -> int:
    """Steps between two recorded samples (``output.sample_interval``; every step if null)."""
    si = model.config.output.sample_interval
    return 1 if si is None else max(1, round(si / model.time_step))


def snapshot_steps(model: Model) -> list[int]:
    """The steps at which ``output.snapshot_times`` are recorded (those inside the run)."""
    steps = {round(t / model.time_step) for t in model.config.output.snapshot_times}
    return sorted(k for k in steps if 0 <= k <= model.n_steps)


def _factor(ab: np.ndarray) -> np.ndarray:
    """Cholesky factor of a banded SPD matrix (any half-bandwidth), packed for the kernel's
    solve."""
    return scaled_factor(cholesky_banded(ab, lower=False))


def _proportional(C: np.ndarray, M: np.ndarray) -> float:
    """r with C = r M to round-off (the consistent Kelvin foundation's damping), else -1."""
    r = float(C[-1, 0] / M[-1, 0])
    return r if np.allclose(C, r * M, rtol=1e-13, atol=0.0) else -1.0


@dataclass
class PackedCase:
    """One case packed for the kernel (:mod:`hsrdyna.kernels.abi`): the arguments of
    :func:`hsrdyna.kernels.step.advance` but ``eta``, and what the driver needs around them."""

    ictl: np.ndarray
    par: np.ndarray
    offsets: np.ndarray
    rail_dof: np.ndarray
    carry: np.ndarray
    bands: np.ndarray
    fac: np.ndarray
    vmat: np.ndarray
    vload: np.ndarray
    rail: np.ndarray
    veh: np.ndarray
    wheel: np.ndarray
    iwheel: np.ndarray
    cols: np.ndarray
    out: np.ndarray
    points: np.ndarray
    obs: np.ndarray
    x0: np.ndarray
    ridx: np.ndarray
    stride: int
    n_out: int
    repack: dict[int, float]
    a: np.ndarray


def pack_case(
    model: Model,
    initial: State,
    corrector: str = "auto",
    out_rows: int | None = None,
    chains: bool | None = None,
) -> PackedCase:
    """Pack a case and its initial state into the kernel's arrays (docs/kernel.md).

    ``out_rows``: rows of the output blocks ``out`` and ``obs`` (the recorded samples), all
    ``n_out`` of the run when None; fewer for a driver that hands them on call by call
    (:func:`hsrdyna.solver.newmark.integrate` with a ``sink``). Row 0 holds the initial
    state either way. ``chains``: the track factor's form (:func:`pack_track`; None: the
    four-chain one with the corrector ``"solve"``, i.e. a train, on discrete track)."""
    train = model.train
    cfg = model.config
    sv = cfg.solver
    nm = NewmarkConstants(model.time_step, sv.newmark_alpha, sv.newmark_delta)
    a = nm.array
    tr, hv = model.track, model.vehicle
    layout = model.track_layout
    n = layout.n_dof
    ridx = layout.rail_dofs  # the rail DOFs among the track's (all of them on continuous track)
    x0 = hv.wheel_offsets if train is None else train.wheel_offsets
    nw = x0.size
    cars = (hv,) if train is None else train.cars
    wdofs = WHEEL_DOFS if train is None else train.global_wheel_dofs
    stride = sample_stride(model)
    n_out = model.n_steps // stride + 1
    P0 = hv.static_wheel_load
    # --- packed kernel arguments (layout: hsrdyna.kernels.abi, docs/kernel.md)
    ictl = np.zeros(abi.N_ICTL, dtype=np.int64)
    ictl[abi.I_MAXIT] = sv.max_iterations
    ictl[abi.I_STRIDE] = stride
    ictl[abi.I_WINDOW] = int(model.window)
    ictl[abi.I_OUT_N] = 1
    par = np.zeros(abi.N_PAR)
    par[abi.P_DT] = model.time_step
    par[abi.P_SPEED] = model.speed
    par[abi.P_A0 : abi.P_A0 + 6] = a
    par[abi.P_GAMMA] = sv.newmark_delta
    par[abi.P_CM_RATIO] = _proportional(tr.C, tr.M)
    par[abi.P_HERTZ] = model.hertz_constant
    par[abi.P_TOL] = sv.tolerance * P0
    par[abi.P_SHIFT] = sv.reinjection_interval
    par[abi.P_ORIGIN] = initial.origin
    use_solve = corrector == "solve" or (corrector == "auto" and nw > 4)
    par[abi.P_CORRECTOR] = 1.0 if use_solve else 0.0
    par[abi.P_FOUND_K] = cfg.track.foundation.stiffness
    par[abi.P_FOUND_C] = cfg.track.foundation.damping
    bay = ground_bay(cfg.track)
    discrete = cfg.track.support == "discrete"
    par[abi.P_BAY] = bay
    par[abi.P_DISCRETE] = 1.0 if discrete else 0.0
    if cfg.track.rail.beam == "timoshenko":  # the IIE weights and in-element compliance
        timo = timoshenko_rail(cfg.track.rail)
        par[abi.P_EI] = timo.bending_stiffness
        par[abi.P_KGA] = timo.shear_stiffness
    offsets = model.mesh.offsets
    rail_dof = layout.rail_dof
    carry = carry_map(layout, offsets, sv.reinjection_interval)
    # a train on discrete track: the four-chain solve (the window is long, the solve its cost)
    bands, fac = pack_track(tr, a, chains=use_solve if chains is None else chains)
    repack = track_segments(model, initial.origin) if model.layout is not None else {}
    vmat = np.ascontiguousarray(
        np.stack(
            [np.stack([c.M, c.C, np.linalg.inv(c.K + a[0] * c.M + a[1] * c.C)]) for c in cars],
            axis=1,
        )
    )
    vload = np.ascontiguousarray(
        hv.gravity_load if train is None else train.gravity_load, dtype=float
    )
    rail = np.stack([initial.u, initial.v, initial.a]).astype(float)
    veh = np.stack([initial.q, initial.qd, initial.qdd]).astype(float)
    wheel = np.zeros((abi.N_WHEEL_F, nw))
    wheel[abi.W_OFFSET] = x0
    wheel[abi.W_FORCE] = initial.f
    wheel[abi.W_FMAX] = initial.f
    wheel[abi.W_FMIN] = initial.f
    # trains: a store of column sets per wheel, one per element a wheel crosses between
    # window shifts (+ 2), so that they are solved for once (kernels.locate_contacts)
    nstore = 0
    if nw > 4 and model.window:
        nstore = round(sv.reinjection_interval / cfg.track.mesh.fine_element_size) + 2
    iwheel = np.full((abi.N_WHEEL_I + nstore + 1, nw), -1, dtype=np.int64)
    iwheel[: abi.N_WHEEL_I] = 0
    iwheel[abi.IW_CAR] = 0 if train is None else train.wheel_car
    iwheel[abi.IW_DOF] = WHEEL_DOFS if train is None else train.wheel_dof
    iwheel[abi.IW_COLS] = -1
    cols = np.zeros((nw, 4 * (1 + nstore), n))
    rows = n_out if out_rows is None else min(out_rows, n_out)
    out = np.empty((abi.N_OUT, rows, nw))
    out[abi.O_FORCE, 0] = initial.f
    out[abi.O_WHEEL, 0] = initial.q[wdofs]
    out[abi.O_ETA, 0] = model.irregularity(x0)
    out[abi.O_RAIL, 0] = rail_deflection_at(
        initial.origin + offsets, initial.u[ridx], x0, cfg.track.rail
    ) - in_element_deflection(initial.origin + offsets, x0, cfg.track.rail, initial.f)
    pts = np.asarray(cfg.output.observation_points, dtype=float)
    if model.source_x:  # the ground's sources: extra points after the user's (model.ground)
        pts = np.concatenate([pts, np.asarray(model.source_x, dtype=float)])
    points = pack_points(cfg.track, pts)
    npt = points.shape[1]
    obs = np.zeros((rows, abi.N_OBS_POINT * npt + 3 * len(cars)))
    ground = None
    if discrete and npt:
        ground = sleeper_ground_force(
            points, initial.origin + offsets, layout, initial.u, initial.v
        )
    obs[0] = observation_row(
        points[abi.PT_X],
        initial.origin + offsets,
        initial.u[ridx],
        initial.v[ridx],
        initial.a[ridx],
        initial.qdd,
        len(cars),
        cfg.track.foundation,
        bay,
        ground,
        cfg.track.rail,
    )
    return PackedCase(
        ictl,
        par,
        offsets,
        rail_dof,
        carry,
        bands,
        fac,
        vmat,
        vload,
        rail,
        veh,
        wheel,
        iwheel,
        cols,
        out,
        points,
        obs,
        x0,
        ridx,
        stride,
        n_out,
        repack,
        a,
    )


def pack_track(
    tr: TrackMatrices, a: np.ndarray, chains: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """The kernel's ``bands`` (M, C by diagonals) and ``fac`` of one set of track matrices;
    ``chains``: the four-chain factor (:func:`hsrdyna.solver.chains.chain_factor`) where
    the matrix has half-bandwidth 5 (discrete track), else the one-sided Cholesky factor."""
    bands = np.stack([band_diagonals(tr.M), band_diagonals(tr.C)])
    ab = tr.K + a[0] * tr.M + a[1] * tr.C
    if chains and ab.shape[0] - 1 == CHAIN_BW and ab.shape[1] >= CHAIN_MIN_ROWS:
        return bands, chain_factor(ab)
    return bands, _factor(ab)


def track_segments(model: Model, origin: float) -> dict[int, float]:
    """Where the moving window's track changes (track sections): step -> new mesh origin.

    On uniform track (or a fixed mesh) the matrices never change: empty. Otherwise the window
    content is followed shift by shift (the origins as the kernel computes them: ``origin +
    shift`` added up; a shift happens at the first step k with ``V k dt > origin + shift +
    1e-12``); where the content after a shift differs from before, the integrator
    re-assembles the track for the shifted window (its origin is given here) and swaps the
    matrices in after step k - 1, so that the kernel's shift at step k is followed by the new
    matrices. Only the origins are kept (memory does not grow with the run); the assembly is
    cached per distinct content.
    """
    tr = model.config.track
    if not model.window or is_uniform(tr):
        return {}
    shift = model.config.solver.reinjection_interval
    vdt = model.speed * model.time_step
    end = model.speed * model.n_steps * model.time_step
    out: dict[int, float] = {}
    key = track_content(tr, model.mesh.shifted(origin - model.mesh.origin))
    k = 0
    while True:
        threshold = origin + shift + 1e-12
        if threshold >= end:
            break
        k = max(k + 1, int(np.floor(threshold / vdt)) - 1)
        while model.speed * (k * model.time_step) <= threshold:
            k += 1
        origin = origin + shift
        mesh = Mesh(model.mesh.offsets, origin)
        new = track_content(tr, mesh)
        if new != key:
            out[k - 1] = origin
            key = new
    return out
