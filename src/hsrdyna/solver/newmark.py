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
* :func:`hsrdyna.solver.reference.integrate_reference` — the paper's Fig. 2 written plainly:
  Newton-Raphson on the whole monolithic system with its full tangent (``A + Σ k_t b bᵀ``)
  refactorised every iteration, in numpy/scipy. Slow; kept to verify the fast path (fixed
  mesh only).

Newmark constants follow the paper's eq. 14 with ``alpha`` (β in most texts) and ``delta``
(γ): ``a0 = 1/(α dt²)``, ``a1 = δ/(α dt)``, ``a2 = 1/(α dt)``, ``a3 = 1/(2α) - 1``,
``a4 = δ/α - 1``, ``a5 = dt/2 (δ/α - 2)``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from hsrdyna.errors import ConvergenceError, MeshError, NonFiniteError, SolverError
from hsrdyna.kernels import abi
from hsrdyna.kernels import loader as backend
from hsrdyna.model.build import Model
from hsrdyna.solver.chunks import call_starts, irregularity_chunk, snapshot, swap_track
from hsrdyna.solver.equilibrium import StaticState, static_equilibrium
from hsrdyna.solver.packing import pack_case, sample_stride, snapshot_steps
from hsrdyna.solver.state import RunResult, Snapshot, State, rest_state

__all__ = ["integrate", "failure"]


def integrate(
    model: Model,
    static: StaticState | None = None,
    progress: Callable[[int, int], None] | None = None,
    chunk_steps: int = 20000,
    initial: State | None = None,
    corrector: str = "auto",
    sink: Callable[[int, np.ndarray, np.ndarray], None] | None = None,
    chains: bool | None = None,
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
    chains : bool, optional
        The track solve's factor: four chains side by side (:mod:`hsrdyna.solver.chains`)
        or one-sided; None: four chains for a train on discrete track (the corrector
        ``"solve"``), else one-sided. Both give the same solution to
        round-off; the choice is there for the tests that check it.
    sink : callable(first, out, obs), optional
        Hand the recorded samples on call by call instead of holding them (the process's
        memory then does not grow with the run's length): after each call of the kernel,
        ``sink(first, out, obs)`` receives the samples ``first, first + 1, ...`` of the run
        as ``out`` (``abi.N_OUT``, k, wheels) (rows ``abi.O_FORCE``, ``O_WHEEL``, ``O_RAIL``,
        ``O_ETA``: contact force [N], wheel displacement [m], rail displacement under the
        wheel [m], irregularity [m]) and ``obs`` (k, observation columns); both are views of
        a buffer reused by the next call (copy or write them out). The samples are the
        same numbers as without a sink; the returned histories (``time``,
        ``contact_force``, ..., ``observation``) are then empty (0 samples), the extremes,
        counts and final state are as without.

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
    if initial is None:
        if static is None:
            static = static_equilibrium(model)
        initial = rest_state(model, static)
    stride = sample_stride(model)
    rows = None if sink is None else chunk_steps // stride + 2  # a call's samples (+ row 0)
    pk = pack_case(model, initial, corrector, out_rows=rows, chains=chains)
    first = 0  # with a sink: the run's index of the buffer's row 0
    kern = backend.load_kernels()
    ictl, par, offsets, rail_dof, carry = pk.ictl, pk.par, pk.offsets, pk.rail_dof, pk.carry
    bands, fac, vmat, vload, rail, veh = pk.bands, pk.fac, pk.vmat, pk.vload, pk.rail, pk.veh
    wheel, iwheel, cols, out, points, obs = pk.wheel, pk.iwheel, pk.cols, pk.out, pk.points, pk.obs
    x0, ridx, stride, n_out, repack, a = pk.x0, pk.ridx, pk.stride, pk.n_out, pk.repack, pk.a
    snaps = set(snapshot_steps(model))
    snapshots: list[Snapshot] = []
    if 0 in snaps:
        snapshots.append(snapshot(model, 0, par[abi.P_ORIGIN], offsets, rail[abi.S_DISP], ridx))
    for step, m in call_starts(model, repack, chunk_steps).items():
        eta = irregularity_chunk(model, step, m, x0)
        ictl[abi.I_N_STEPS] = m
        ictl[abi.I_STEP0] = step
        status = kern.advance(
            *(ictl, par, offsets, rail_dof, carry, bands, fac, vmat, vload, eta, rail, veh),
            *(wheel, iwheel, cols, out, points, obs),
        )
        if status != abi.OK:
            raise failure(status, ictl, par, model)
        if sink is not None:
            k = int(ictl[abi.I_OUT_N])
            sink(first, out[:, :k], obs[:k])
            first += k
            ictl[abi.I_OUT_N] = 0
        step = int(ictl[abi.I_STEP])
        if progress is not None:
            progress(step, model.n_steps)
        if step in snaps:
            snapshots.append(snapshot(model, step, par[abi.P_ORIGIN], offsets, rail[0], ridx))
        if step in repack:  # the window's track changes at the next step's shift
            bands, fac = swap_track(model, repack[step], a, iwheel, fac.shape[1] == abi.CHAIN_COLS)
    k_out = int(ictl[abi.I_OUT_N]) + first
    assert k_out == n_out, (k_out, n_out)
    if sink is not None:  # the histories went to the sink
        n_out = 0
        out = out[:, :0]
        obs = obs[:0]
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
