"""Implicit Newmark time integration of the coupled vehicle-track system (paper §2.2.1).

Two solvers of the same discrete equations:

* :func:`integrate` — the fast path. The linear rail and vehicle operators are factorised once
  (``K + a0 M + a1 C``: banded Cholesky for the rail, a 10×10 inverse for the vehicle). Each
  step predicts both subsystems without contact, then solves only the four contact forces by
  Newton-Raphson through the flexibility of rail + vehicle at the contact points, and corrects
  the states with them. This is exact (the coupled step is linear apart from the four Hertz
  laws), O(number of DOFs) per step, and runs in the compiled kernel of :mod:`hsrdyna.kernels`.
  In mode window the mesh pattern is shifted and the rail state re-injected (
  :func:`hsrdyna.kernels.reinject`) whenever the train has moved one re-injection interval.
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

from . import backend
from .contact import hertz_force
from .coupling import contact_vectors, coupled_matrices, gravity_vector
from .equilibrium import StaticState, static_equilibrium
from .errors import ConvergenceError, MeshError
from .model import Model
from .track import hermite_shape
from .vehicle import WHEEL_DOFS

__all__ = [
    "NewmarkConstants",
    "RunResult",
    "Snapshot",
    "State",
    "integrate",
    "integrate_reference",
    "rail_deflection_at",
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
    newton_iterations: int = 0
    reinjections: int = 0
    n_steps: int = 0
    stride: int = 1
    static: StaticState | None = None
    final: State | None = None


def _stride(model: Model) -> int:
    si = model.config.output.sample_interval
    return 1 if si is None else max(1, round(si / model.time_step))


def _snapshot_steps(model: Model) -> list[int]:
    steps = {round(t / model.time_step) for t in model.config.output.snapshot_times}
    return sorted(k for k in steps if 0 <= k <= model.n_steps)


def rail_deflection_at(nodes: np.ndarray, rail: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Rail deflection [m] at positions x [m] by Hermite interpolation; NaN outside the mesh."""
    x = np.asarray(x, dtype=float)
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    L = nodes[e + 1] - nodes[e]
    N, _ = hermite_shape((x - nodes[e]) / L, L)
    dofs = 2 * e[:, None] + np.arange(4)
    w = np.einsum("pk,pk->p", N, rail[dofs])
    return np.where((x >= nodes[0]) & (x <= nodes[-1]), w, np.nan)


def _factor(ab: np.ndarray) -> np.ndarray:
    """Cholesky factor of a banded SPD matrix, packed for the kernel's solve."""
    if ab.shape[0] != 4:
        raise ValueError("the compiled kernel expects bandwidth 3 (Hermite beam elements)")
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

    Raises
    ------
    ConvergenceError
        A step's contact Newton iteration did not converge.
    MeshError
        A wheel left the mesh.
    """
    cfg = model.config
    sv = cfg.solver
    if initial is None:
        if static is None:
            static = static_equilibrium(model)
        initial = State(
            u=static.rail, v=np.zeros_like(static.rail), a=np.zeros_like(static.rail),
            q=static.vehicle, qd=np.zeros(10), qdd=np.zeros(10), f=static.contact_force,
            origin=model.mesh.origin,
        )  # fmt: skip
    nm = NewmarkConstants(model.time_step, sv.newmark_alpha, sv.newmark_delta)
    a = nm.array
    tr, hv = model.track, model.vehicle
    kern = backend.load_kernels()
    fac = _factor(tr.K + a[0] * tr.M + a[1] * tr.C)
    Md, Cd = backend.band_diagonals(tr.M), backend.band_diagonals(tr.C)
    cm_ratio = _proportional(tr.C, tr.M)
    Avinv = np.linalg.inv(hv.K + a[0] * hv.M + a[1] * hv.C)
    n = model.mesh.n_dof
    stride = _stride(model)
    n_out = model.n_steps // stride + 1
    out = {k: np.empty((n_out, 4)) for k in ("f", "w", "r", "eta")}
    x0 = hv.wheel_offsets
    out["f"][0] = initial.f
    out["w"][0] = initial.q[WHEEL_DOFS]
    out["eta"][0] = model.irregularity(x0)
    out["r"][0] = rail_deflection_at(initial.origin + model.mesh.offsets, initial.u, x0)
    out_n = np.array([1])
    u, v, acc = initial.u.copy(), initial.v.copy(), initial.a.copy()
    q, qd, qdd = initial.q.copy(), initial.qd.copy(), initial.qdd.copy()
    f = initial.f.copy()
    elem = np.zeros(4, dtype=np.int64)
    cols = np.zeros((4, 4, n))
    col_base = -np.ones(4, dtype=np.int64)
    fmax = f.copy()
    fmin = f.copy()
    loss = np.zeros(4, dtype=np.int64)
    stats = np.zeros(2, dtype=np.int64)
    info = np.zeros(4)
    origin = np.array([initial.origin])
    offsets = model.mesh.offsets
    P0 = hv.static_wheel_load
    snaps = _snapshot_steps(model)
    snapshots: list[Snapshot] = []
    if snaps and snaps[0] == 0:
        snapshots.append(Snapshot(0.0, origin[0] + offsets, u.copy()))
    step = 0
    bounds = sorted({*(k for k in snaps if k > 0), model.n_steps})
    for target in bounds:
        while step < target:
            m = min(chunk_steps, target - step)
            t_new = (step + 1 + np.arange(m)) * model.time_step
            eta = model.irregularity(model.speed * t_new[:, None] + x0)
            status, k = kern.advance(
                m, step, model.time_step, model.speed, a, sv.newmark_delta,
                Md, Cd, cm_ratio, fac, hv.M, hv.C, Avinv, hv.gravity_load, WHEEL_DOFS, x0,
                model.hertz_constant, sv.tolerance * P0, sv.max_iterations,
                offsets, origin, model.window, sv.reinjection_interval,
                eta,
                u, v, acc, q, qd, qdd, f, elem, cols, col_base,
                stride, out["f"], out["w"], out["r"], out["eta"], out_n,
                fmax, fmin, loss, stats, info,
            )  # fmt: skip
            if status == backend.NOT_CONVERGED:
                raise ConvergenceError(
                    f"Newton-Raphson on the contact forces did not converge at t = {info[0]:.6g}"
                    f" s (step {k}, car centre at x = {info[2]:.4g} m): residual "
                    f"{info[1]:.3e} N > tolerance {sv.tolerance * P0:.3e} N after "
                    f"{sv.max_iterations} iterations; reduce solver.time_step or raise "
                    f"solver.max_iterations"
                )
            if status == backend.OUT_OF_MESH:
                raise MeshError(
                    f"a wheel at x = {info[2]:.4g} m left the rail mesh at t = {info[0]:.6g} s;"
                    f" lengthen track.mesh.window_length or track.mesh.end_margin"
                )
            step = k
            if progress is not None:
                progress(step, model.n_steps)
        if snaps and step in snaps:
            snapshots.append(Snapshot(step * model.time_step, origin[0] + offsets, u.copy()))
    k_out = int(out_n[0])
    assert k_out == n_out, (k_out, n_out)
    return RunResult(
        time=np.arange(n_out) * stride * model.time_step,
        contact_force=out["f"],
        wheel_displacement=out["w"],
        rail_displacement_at_wheel=out["r"],
        irregularity_at_wheel=out["eta"],
        max_contact_force=fmax,
        min_contact_force=fmin,
        loss_fraction=loss / max(model.n_steps, 1),
        snapshots=snapshots,
        newton_iterations=int(stats[0]),
        reinjections=int(stats[1]),
        n_steps=model.n_steps,
        stride=stride,
        static=static,
        final=State(u, v, acc, q, qd, qdd, f, float(origin[0])),
    )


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
    nd = model.mesh.n_dof
    hist = {k: np.empty((n_steps + 1, 4)) for k in ("f", "w", "r", "eta")}
    hist["f"][0] = f
    hist["w"][0] = static.vehicle[WHEEL_DOFS]
    hist["r"][0] = rail_deflection_at(model.mesh.nodes, static.rail, d)
    hist["eta"][0] = model.irregularity(d)
    iterations = 0
    for k in range(1, n_steps + 1):
        t = k * model.time_step
        pos = model.speed * t + d
        if pos.min() < model.mesh.nodes[0] or pos.max() > model.mesh.nodes[-1]:
            raise MeshError(f"a wheel left the rail mesh at t = {t:.6g} s")
        B = contact_vectors(model.mesh, pos)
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
