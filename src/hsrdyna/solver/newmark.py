"""Implicit Newmark time integration of the coupled vehicle-track system (paper §2.2.1).

Two solvers of the same discrete equations:

* :func:`integrate` — the fast path. The linear rail and vehicle operators are factorised once
  (``K + a0 M + a1 C``: banded Cholesky for the rail, a 10×10 inverse for the vehicle). Each
  step predicts both subsystems without contact, then solves only the four contact forces by
  Newton-Raphson through the flexibility of rail + vehicle at the contact points, and corrects
  the states with them. This is exact (the coupled step is linear apart from the four Hertz
  laws), O(number of DOFs) per step, and runs in the compiled kernel of :mod:`hsrdyna.kernels.step`.
  In mode window the mesh pattern is shifted and the rail state re-injected (
  :func:`hsrdyna.kernels.step.reinject`) whenever the train has moved one re-injection interval.
* :func:`integrate_reference` — the paper's Fig. 2 written plainly: Newton-Raphson on the whole
  monolithic system with its full tangent (``A + Σ k_t b bᵀ``) refactorised every iteration, in
  numpy/scipy. Slow; kept to verify the fast path (fixed mesh only).

Newmark constants follow the paper's eq. 14 with ``alpha`` (β in most texts) and ``delta``
(γ): ``a0 = 1/(α dt²)``, ``a1 = δ/(α dt)``, ``a2 = 1/(α dt)``, ``a3 = 1/(2α) - 1``,
``a4 = δ/α - 1``, ``a5 = dt/2 (δ/α - 2)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.linalg import cholesky_banded
from scipy.sparse.linalg import splu

from hsrdyna.errors import ConvergenceError, MeshError, NonFiniteError, SolverError
from hsrdyna.kernels import abi
from hsrdyna.kernels import loader as backend
from hsrdyna.model.build import Model
from hsrdyna.outputs.observation import (
    ground_bay,
    observation_row,
    pack_points,
    sleeper_ground_force,
)
from hsrdyna.physics.contact import hertz_force
from hsrdyna.physics.supports import assemble_track, is_uniform, track_content
from hsrdyna.physics.track import Mesh, TrackMatrices, rail_deflection_at
from hsrdyna.physics.vehicle import WHEEL_DOFS
from hsrdyna.solver.coupling import coupled_matrices, gravity_vector, train_contact_vectors
from hsrdyna.solver.equilibrium import StaticState, static_equilibrium

__all__ = [
    "NewmarkConstants",
    "RunResult",
    "Snapshot",
    "State",
    "integrate",
    "integrate_reference",
    "pack_case",
    "pack_track",
    "rest_state",
    "snapshot_steps",
    "sample_stride",
    "check_irregularity",
    "failure",
]


@dataclass(frozen=True)
class NewmarkConstants:
    """Newmark integration constants for step ``dt`` [s] (paper eq. 14)."""

    dt: float
    alpha: float
    delta: float

    @property
    def array(self) -> np.ndarray:
        """``[a0, a1, a2, a3, a4, a5]``."""
        dt, al, de = self.dt, self.alpha, self.delta
        return np.array(
            [
                1.0 / (al * dt * dt),
                de / (al * dt),
                1.0 / (al * dt),
                1.0 / (2.0 * al) - 1.0,
                de / al - 1.0,
                dt / 2.0 * (de / al - 2.0),
            ]
        )


@dataclass(frozen=True)
class Snapshot:
    """Rail state at one instant: ``time`` [s], node positions [m], nodal DOFs [m, rad]."""

    time: float
    nodes: np.ndarray
    rail: np.ndarray


@dataclass(frozen=True)
class State:
    """Full dynamic state at one step: rail ``u, v, a`` (n_dof,) [m, m/s, m/s² and the
    rotations' rates], vehicle ``q, qd, qdd`` (10,), contact forces ``f`` (4,) [N], and the
    mesh origin [m] the rail arrays refer to."""

    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    f: np.ndarray
    origin: float = 0.0


@dataclass
class RunResult:
    """Time histories and summary of one integration.

    Attributes
    ----------
    time : ndarray (n_out,)
        Sample times [s] (every ``stride``-th step, from t = 0).
    contact_force, wheel_displacement, rail_displacement_at_wheel, irregularity_at_wheel :
        ndarray (n_out, 4) [N, m, m, m].
    max_contact_force, min_contact_force : ndarray (4,)
        Extremes over every step [N].
    loss_fraction : ndarray (4,)
        Fraction of the steps with the wheel out of contact.
    snapshots : list of Snapshot
    observation : ndarray (n_out, 3 n_points + 3 n_cars), optional
        Observation histories (:mod:`hsrdyna.kernels.abi` OBS_* blocks): rail displacement
        [m], rail acceleration [m/s²] and ground force [N] at each point, then the car-body
        and bogie bounce accelerations [m/s²]; split by :mod:`hsrdyna.outputs.observation`.
    newton_iterations : int
        Total Newton iterations over the run.
    reinjections : int
        Window shifts performed.
    n_steps, stride : int
    static : StaticState
    """

    time: np.ndarray
    contact_force: np.ndarray
    wheel_displacement: np.ndarray
    rail_displacement_at_wheel: np.ndarray
    irregularity_at_wheel: np.ndarray
    max_contact_force: np.ndarray
    min_contact_force: np.ndarray
    loss_fraction: np.ndarray
    snapshots: list[Snapshot] = field(default_factory=list)
    observation: np.ndarray | None = None
    newton_iterations: int = 0
    reinjections: int = 0
    n_steps: int = 0
    stride: int = 1
    static: StaticState | None = None
    final: State | None = None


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
    return backend.scaled_factor(cholesky_banded(ab, lower=False))


def _proportional(C: np.ndarray, M: np.ndarray) -> float:
    """r with C = r M to round-off (the consistent Kelvin foundation's damping), else -1."""
    r = float(C[-1, 0] / M[-1, 0])
    return r if np.allclose(C, r * M, rtol=1e-13, atol=0.0) else -1.0


def integrate(
    model: Model,
    static: StaticState | None = None,
    progress: Callable[[int, int], None] | None = None,
    chunk_steps: int = 20000,
    initial: State | None = None,
    corrector: str = "auto",
) -> RunResult:
    """Run the case with the fast split Newton solver (mode window or fixed).

    Parameters
    ----------
    model : Model
    static : StaticState, optional
        Initial equilibrium; solved when not given.
    progress : callable(step, n_steps), optional
        Called between chunks of steps.
    chunk_steps : int
        Steps per call of the compiled kernel (bounds the memory of the irregularity input).
    initial : State, optional
        Start from this state instead of the static equilibrium at rest (used by the
        verification tests: free vibration, energy balance).
    corrector : {"auto", "columns", "solve"}
        How the rail state is corrected with the contact forces: ``"columns"`` from the
        cached inverse columns (16 n multiply-adds per wheel: the single car's bitwise
        reference), ``"solve"`` with one banded solve of the assembled contact load (O(n)
        whatever the number of wheels), ``"auto"``: columns for up to 4 wheels, else solve.

    Raises
    ------
    ConvergenceError
        A step's contact Newton iteration did not converge.
    MeshError
        A wheel left the mesh.
    NonFiniteError
        A contact force, the contact residual or a wheel displacement became NaN or infinite
        (or the irregularity is not finite); the message names the time and the car-centre
        position.

    Notes
    -----
    The kernel's arguments are packed as :mod:`hsrdyna.kernels.abi` describes; this function
    packs the train (``nw = 4`` per car, one 10-DOF block per car) on the rail-only track.
    """
    if corrector not in ("auto", "columns", "solve"):
        raise ValueError(f"corrector = {corrector!r}: use 'auto', 'columns' or 'solve'")
    cfg = model.config
    if initial is None:
        if static is None:
            static = static_equilibrium(model)
        initial = rest_state(model, static)
    pk = pack_case(model, initial, corrector)
    kern = backend.load_kernels()
    ictl, par, offsets, rail_dof, carry = pk.ictl, pk.par, pk.offsets, pk.rail_dof, pk.carry
    bands, fac, vmat, vload, rail, veh = pk.bands, pk.fac, pk.vmat, pk.vload, pk.rail, pk.veh
    wheel, iwheel, cols, out, points, obs = pk.wheel, pk.iwheel, pk.cols, pk.out, pk.points, pk.obs
    x0, ridx, stride, n_out, repack, a = pk.x0, pk.ridx, pk.stride, pk.n_out, pk.repack, pk.a
    snaps = snapshot_steps(model)
    snapshots: list[Snapshot] = []
    if snaps and snaps[0] == 0:
        snapshots.append(Snapshot(0.0, par[abi.P_ORIGIN] + offsets, rail[abi.S_DISP][ridx]))
    step = 0
    bounds = sorted({*(k for k in snaps if k > 0), *(k for k in repack if k < model.n_steps),
                     model.n_steps})  # fmt: skip
    for target in bounds:
        while step < target:
            m = min(chunk_steps, target - step)
            t_new = (step + 1 + np.arange(m)) * model.time_step
            eta = model.irregularity(model.speed * t_new[:, None] + x0)
            check_irregularity(eta, model, t_new)
            ictl[abi.I_N_STEPS] = m
            ictl[abi.I_STEP0] = step
            status = kern.advance(
                ictl, par, offsets, rail_dof, carry, bands, fac, vmat, vload, eta, rail, veh,
                wheel, iwheel, cols, out, points, obs,
            )  # fmt: skip
            if status != abi.OK:
                raise failure(status, ictl, par, model)
            step = int(ictl[abi.I_STEP])
            if progress is not None:
                progress(step, model.n_steps)
        if snaps and step in snaps:
            snapshots.append(
                Snapshot(step * model.time_step, par[abi.P_ORIGIN] + offsets, rail[0][ridx])
            )
        if step in repack:  # the window's track changes at the next step's shift
            mesh = Mesh(model.mesh.offsets, repack[step])
            bands, fac = pack_track(assemble_track(mesh, cfg.track)[0], a)
            # the cached inverse columns (and a train's column store) belong to the old matrix
            iwheel[abi.IW_COLS] = -1
            iwheel[abi.N_WHEEL_I :] = -1
    k_out = int(ictl[abi.I_OUT_N])
    assert k_out == n_out, (k_out, n_out)
    u, v, acc = rail
    q, qd, qdd = veh
    return RunResult(
        time=np.arange(n_out) * stride * model.time_step,
        contact_force=out[abi.O_FORCE],
        wheel_displacement=out[abi.O_WHEEL],
        rail_displacement_at_wheel=out[abi.O_RAIL],
        irregularity_at_wheel=out[abi.O_ETA],
        max_contact_force=wheel[abi.W_FMAX].copy(),
        min_contact_force=wheel[abi.W_FMIN].copy(),
        loss_fraction=iwheel[abi.IW_LOSS] / max(model.n_steps, 1),
        snapshots=snapshots,
        observation=obs,
        newton_iterations=int(ictl[abi.I_NEWTON]),
        reinjections=int(ictl[abi.I_REINJECTIONS]),
        n_steps=model.n_steps,
        stride=stride,
        static=static,
        final=State(u, v, acc, q, qd, qdd, wheel[abi.W_FORCE].copy(), float(par[abi.P_ORIGIN])),
    )


def rest_state(model: Model, static: StaticState) -> State:
    """The state at rest in the static equilibrium ``static``, on the mesh at t = 0."""
    nv0 = static.vehicle.size
    return State(
        u=static.rail, v=np.zeros_like(static.rail), a=np.zeros_like(static.rail),
        q=static.vehicle, qd=np.zeros(nv0), qdd=np.zeros(nv0), f=static.contact_force,
        origin=model.mesh.origin,
    )  # fmt: skip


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


def pack_case(model: Model, initial: State, corrector: str = "auto") -> PackedCase:
    """Pack a case and its initial state into the kernel's arrays (docs/kernel.md)."""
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
    offsets = model.mesh.offsets
    rail_dof = layout.rail_dof
    carry = layout.carry(offsets, sv.reinjection_interval)
    bands, fac = pack_track(tr, a)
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
    out = np.empty((abi.N_OUT, n_out, nw))
    out[abi.O_FORCE, 0] = initial.f
    out[abi.O_WHEEL, 0] = initial.q[wdofs]
    out[abi.O_ETA, 0] = model.irregularity(x0)
    out[abi.O_RAIL, 0] = rail_deflection_at(initial.origin + offsets, initial.u[ridx], x0)
    points = pack_points(cfg.track, np.asarray(cfg.output.observation_points, dtype=float))
    npt = points.shape[1]
    obs = np.zeros((n_out, abi.N_OBS_POINT * npt + 3 * len(cars)))
    ground = None
    if discrete and npt:
        ground = sleeper_ground_force(points, initial.origin + offsets, layout, initial.u,
                                      initial.v)  # fmt: skip
    obs[0] = observation_row(
        points[abi.PT_X], initial.origin + offsets, initial.u[ridx], initial.v[ridx],
        initial.a[ridx], initial.qdd, len(cars), cfg.track.foundation, bay, ground,
    )  # fmt: skip
    return PackedCase(
        ictl, par, offsets, rail_dof, carry, bands, fac, vmat, vload, rail, veh, wheel, iwheel,
        cols, out, points, obs, x0, ridx, stride, n_out, repack, a,
    )  # fmt: skip


def pack_track(tr: TrackMatrices, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The kernel's ``bands`` (M, C by diagonals) and ``fac`` of one set of track matrices."""
    bands = np.stack([backend.band_diagonals(tr.M), backend.band_diagonals(tr.C)])
    return bands, _factor(tr.K + a[0] * tr.M + a[1] * tr.C)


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


def check_irregularity(eta: np.ndarray, model: Model, t: np.ndarray) -> None:
    """Refuse a non-finite irregularity before the kernel sees it."""
    bad = ~np.isfinite(eta)
    if bad.any():
        k, j = np.argwhere(bad)[0]
        raise NonFiniteError(
            f"the irregularity under wheel {j + 1} is {eta[k, j]} at t = {t[k]:.6g} s (car "
            f"centre at x = {model.speed * t[k]:.4g} m); check the irregularity settings"
        )


def failure(status: int, ictl: np.ndarray, par: np.ndarray, model: Model) -> Exception:
    """The SolverError that a kernel status other than OK stands for, saying where."""
    sv = model.config.solver
    t, x = par[abi.P_FAIL_TIME], par[abi.P_FAIL_X]
    k = int(ictl[abi.I_STEP])
    if status == abi.NOT_CONVERGED:
        return ConvergenceError(
            f"Newton-Raphson on the contact forces did not converge at t = {t:.6g}"
            f" s (step {k}, car centre at x = {x:.4g} m): residual "
            f"{par[abi.P_FAIL_RESIDUAL]:.3e} N > tolerance {par[abi.P_TOL]:.3e} N after "
            f"{sv.max_iterations} iterations; reduce solver.time_step or raise "
            f"solver.max_iterations"
        )
    if status == abi.OUT_OF_MESH:
        return MeshError(
            f"a wheel at x = {x:.4g} m left the rail mesh at t = {t:.6g} s;"
            f" lengthen track.mesh.window_length or track.mesh.end_margin"
        )
    if status == abi.NON_FINITE:
        return NonFiniteError(
            f"the contact forces or the wheel displacements became NaN or infinite at "
            f"t = {t:.6g} s (step {k}, car centre at x = {x:.4g} m); likely cause: an "
            f"irregularity too large for the contact (amplitude {model.amplitude_mm:g} mm), an "
            f"extreme contact.hertz_constant, or a solver.time_step too coarse for the speed"
        )
    return SolverError(f"the time-stepping kernel returned status {status} at step {k}")


def integrate_reference(
    model: Model, n_steps: int | None = None, static: StaticState | None = None
) -> RunResult:
    """Monolithic Newmark / Newton-Raphson (paper Fig. 2) in numpy/scipy, fixed mesh only.

    Every iteration assembles the full tangent ``A + Σ_i k_t,i b_i b_iᵀ`` of the coupled
    system and solves for the increment of all DOFs; the iteration stops when the contact
    forces change by less than ``solver.tolerance * P0``. Output every step.
    """
    if model.window:
        raise ValueError("integrate_reference works on a fixed mesh (solver.mode = 'fixed')")
    sv = model.config.solver
    if static is None:
        static = static_equilibrium(model)
    n_steps = model.n_steps if n_steps is None else int(n_steps)
    nm = NewmarkConstants(model.time_step, sv.newmark_alpha, sv.newmark_delta)
    a0, a1, a2, a3, a4, a5 = nm.array
    M, C, K = coupled_matrices(model)
    Aeff = (K + a0 * M + a1 * C).tocsc()
    F = gravity_vector(model)
    P0 = model.vehicle.static_wheel_load
    tol = sv.tolerance * P0
    kh = model.hertz_constant
    X = np.concatenate([static.rail, static.vehicle])
    Vv = np.zeros_like(X)
    Aa = np.zeros_like(X)
    f = static.contact_force.copy()
    d = model.vehicle.wheel_offsets
    nd = model.track.K.shape[1]
    ridx = model.track_layout.rail_dofs
    hist = {k: np.empty((n_steps + 1, 4)) for k in ("f", "w", "r", "eta")}
    hist["f"][0] = f
    hist["w"][0] = static.vehicle[WHEEL_DOFS]
    hist["r"][0] = rail_deflection_at(model.mesh.nodes, static.rail[ridx], d)
    hist["eta"][0] = model.irregularity(d)
    iterations = 0
    for k in range(1, n_steps + 1):
        t = k * model.time_step
        pos = model.speed * t + d
        if pos.min() < model.mesh.nodes[0] or pos.max() > model.mesh.nodes[-1]:
            raise MeshError(f"a wheel left the rail mesh at t = {t:.6g} s")
        B = train_contact_vectors(model, pos)
        Bs = sp.csc_array(B)
        eta = model.irregularity(pos)
        rhs = F + M @ (a0 * X + a2 * Vv + a3 * Aa) + C @ (a1 * X + a4 * Vv + a5 * Aa)
        Xn = X.copy()
        for _ in range(sv.max_iterations):
            delta = B @ Xn + eta
            f_old = hertz_force(delta, kh)
            R = Aeff @ Xn + B.T @ f_old - rhs
            kt = 1.5 * kh * np.sqrt(np.maximum(delta, 0.0))
            J = (Aeff + Bs.T @ sp.diags_array(kt) @ Bs).tocsc()
            Xn = Xn - splu(J).solve(R)
            f = hertz_force(B @ Xn + eta, kh)
            iterations += 1
            if np.max(np.abs(f - f_old)) < tol:
                break
        else:
            raise ConvergenceError(
                f"reference Newton-Raphson did not converge at t = {t:.6g} s (step {k})"
            )
        An = a0 * (Xn - X) - a2 * Vv - a3 * Aa
        Vv = Vv + model.time_step * ((1 - sv.newmark_delta) * Aa + sv.newmark_delta * An)
        Aa, X = An, Xn
        hist["f"][k] = f
        hist["w"][k] = X[nd + WHEEL_DOFS]
        hist["r"][k] = B[:, :nd] @ X[:nd]
        hist["eta"][k] = eta
    return RunResult(
        time=np.arange(n_steps + 1) * model.time_step,
        contact_force=hist["f"],
        wheel_displacement=hist["w"],
        rail_displacement_at_wheel=hist["r"],
        irregularity_at_wheel=hist["eta"],
        max_contact_force=hist["f"].max(axis=0),
        min_contact_force=hist["f"].min(axis=0),
        loss_fraction=(hist["f"][1:] <= 0).mean(axis=0),
        newton_iterations=iterations,
        n_steps=n_steps,
        static=static,
    )
