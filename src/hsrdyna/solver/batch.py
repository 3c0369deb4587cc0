"""Batched time integration: the cases that share everything but their irregularity advance
together in one kernel (:func:`hsrdyna.kernels.batch.advance_batch`).

A study batch holds groups of cases of one speed and one set of physics (``study.batches``,
``study.batch_key``): within a group the irregularity (its kind, wavelength, amplitude, seed,
defects) is all that differs. Such
cases have the same mesh, time step, track and vehicle matrices and the same wheel positions
at every step, so their windows shift at the same steps and one factorisation and one set of
cached inverse columns serve them all; the batched kernel advances their states side by
side, each with its own contact Newton iteration. :func:`batch_groups` decides which cases
can share a kernel: those whose packed operators (:func:`hsrdyna.solver.packing.pack_case`) are
identical. The run lengths may differ (the rough zone of a sinusoid ends at a whole number
of half wavelengths): a case leaves the batch at its last step.

Every case gets bitwise the result of the one-at-a-time kernel
(:func:`hsrdyna.solver.newmark.integrate`, the reference): the kernel runs the same operations
per case, and this driver calls it at the same steps (it splits the run wherever the
one-at-a-time driver would start a new call, and samples the irregularity in the same
chunks). ``tests/test_batch.py`` checks it. When any case fails (a Newton iteration that
does not converge, a NaN, a wheel off the mesh), the whole group is run again one case at a
time, so that each case raises, or succeeds, exactly as on its own.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hsrdyna.errors import SolverError
from hsrdyna.kernels import abi
from hsrdyna.kernels import loader as backend
from hsrdyna.model.build import Model
from hsrdyna.solver.chunks import call_starts, irregularity_chunk, snapshot, swap_track
from hsrdyna.solver.equilibrium import StaticState, static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import PackedCase, pack_case, snapshot_steps
from hsrdyna.solver.state import RunResult, Snapshot, State, rest_state

__all__ = ["batch_groups", "integrate_batch", "integrate_many"]

#: the packed arrays that must be equal for cases to share the batched kernel
_SHARED = (
    "par",
    "offsets",
    "rail_dof",
    "carry",
    "bands",
    "fac",
    "vmat",
    "vload",
    "iwheel",
    "points",
    "x0",
    "ridx",
)


def _shared_digest(pk: PackedCase, model: Model) -> str:
    """A digest of everything the cases of one kernel call must share."""
    h = hashlib.sha256()
    for name in _SHARED:
        arr = np.ascontiguousarray(getattr(pk, name))
        h.update(name.encode())
        h.update(str(arr.shape).encode())
        h.update(arr.tobytes())
    h.update(
        repr(
            (
                pk.stride,
                sorted(pk.repack.items()),
                model.window,
                model.time_step,
                model.speed,
                model.config.output.snapshot_times,
            )
        ).encode()
    )
    return h.hexdigest()


def batch_groups(models: Sequence[Model], max_size: int | None = None) -> list[list[int]]:
    """Indices of ``models`` grouped into sets that one batched kernel call can advance.

    Two cases share a group when their packed operators, mesh, time step, speed, output
    stride and snapshot times are identical: then they differ only in their irregularity and
    initial state, which the batched kernel carries per case. Groups keep the input order;
    ``max_size`` caps their size.
    """
    groups: dict[str, list[int]] = {}
    for i, model in enumerate(models):
        pk = pack_case(model, _zero_state(model))
        groups.setdefault(_shared_digest(pk, model), []).append(i)
    out: list[list[int]] = []
    for idx in groups.values():
        step = len(idx) if not max_size else max_size
        out.extend(idx[k : k + step] for k in range(0, len(idx), step))
    return sorted(out)


def _zero_state(model: Model) -> State:
    """A stand-in state (zeros) for packing the shared operators, which do not depend on
    the state."""
    n = model.track_layout.n_dof
    nv = (model.vehicle.gravity_load if model.train is None else model.train.gravity_load).size
    nw = (model.vehicle.wheel_offsets if model.train is None else model.train.wheel_offsets).size
    z = np.zeros(n)
    zv = np.zeros(nv)
    return State(z, z, z, zv, zv, zv, np.zeros(nw), model.mesh.origin)


def integrate_many(
    models: Sequence[Model],
    statics: Sequence[StaticState | None] | None = None,
    chunk_steps: int = 20000,
    max_batch: int | None = None,
) -> list[RunResult | SolverError]:
    """Run many cases, batching those that can share a kernel (:func:`batch_groups`).

    Returns one entry per model, in order: its RunResult, or the SolverError it raised on
    its own (the other cases are not affected).
    """
    statics = list(statics) if statics is not None else [None] * len(models)
    results: list[RunResult | SolverError | None] = [None] * len(models)
    for group in batch_groups(models, max_batch):
        runs = integrate_batch([models[i] for i in group], [statics[i] for i in group], chunk_steps)
        for i, run in zip(group, runs, strict=True):
            results[i] = run
    return results  # type: ignore[return-value]


def integrate_batch(
    models: Sequence[Model],
    statics: Sequence[StaticState | None] | None = None,
    chunk_steps: int = 20000,
    lanes: bool = True,
) -> list[RunResult | SolverError]:
    """Run cases that share everything but their irregularity in one batched kernel.

    Parameters
    ----------
    models : sequence of Model
        One group of :func:`batch_groups` (ValueError otherwise).
    statics : sequence of StaticState or None, optional
        Each case's initial equilibrium; solved when not given.
    chunk_steps : int
        Steps per call of the one-at-a-time kernel that this run reproduces.
    lanes : bool
        Let the kernel run the cases as SIMD lanes where it can
        (:func:`hsrdyna.kernels.lanes.lanes_apply`); False forces the case-by-case path
        (tests, benchmarks). Both give bitwise the one-at-a-time results.

    Returns
    -------
    list of RunResult or SolverError
        Per case, in order: the result, bitwise that of :func:`hsrdyna.solver.newmark.integrate`,
        or the SolverError that case raises on its own (the group is then run one case at a
        time).
    """
    models = list(models)
    if not models:
        return []
    statics = list(statics) if statics is not None else [None] * len(models)
    try:
        statics = [
            s if s is not None else static_equilibrium(m)
            for m, s in zip(models, statics, strict=True)
        ]
        return _run_batch(models, statics, chunk_steps, lanes)
    except (SolverError, _BatchFailed):
        return _one_at_a_time(models, statics, chunk_steps)


@dataclass(frozen=True)
class _Meta:
    """What a finished case's RunResult needs of its packing."""

    n_out: int
    stride: int


class _BatchFailed(Exception):
    """A case of the batch failed: run the group one case at a time."""


def _one_at_a_time(models, statics, chunk_steps) -> list[RunResult | SolverError]:
    out: list[RunResult | SolverError] = []
    for model, static in zip(models, statics, strict=True):
        try:
            out.append(integrate(model, static=static, chunk_steps=chunk_steps))
        except SolverError as exc:
            out.append(exc)
    return out


def _lanes_vectorised(kind: str) -> bool:
    """Whether the lane kernel runs as SIMD code: always in the ahead-of-time build (built with
    LLVM's SLP vectoriser), under numba's JIT only with ``NUMBA_SLP_VECTORIZE=1`` (numba's
    default is off; the lane loops then run scalar, slower than the case-by-case path)."""
    return kind == "aot" or os.environ.get("NUMBA_SLP_VECTORIZE", "0") not in ("", "0")


def _run_batch(
    models: list[Model], statics: list[StaticState], chunk_steps: int, lanes: bool = True
):
    packs = [pack_case(m, rest_state(m, s)) for m, s in zip(models, statics, strict=True)]
    ref, model0 = packs[0], models[0]
    key = _shared_digest(ref, model0)
    for pk, m in zip(packs[1:], models[1:], strict=True):
        if _shared_digest(pk, m) != key:
            raise ValueError(
                "integrate_batch: the cases do not share their operators; group "
                "them with hsrdyna.solver.batch.batch_groups"
            )
    kern = backend.load_batch_kernels()
    B = len(models)
    nw = ref.x0.size
    n_out_max = max(pk.n_out for pk in packs)
    starts = [call_starts(m, pk.repack, chunk_steps) for m, pk in zip(models, packs, strict=True)]
    snaps = [set(snapshot_steps(m)) for m in models]
    ends = [m.n_steps for m in models]
    events = sorted({*(k for s in starts for k in s), *ends})
    # --- the batch's arrays (layout: kernel_abi.ADVANCE_BATCH_PARAMS)
    ictl = np.zeros(abi.N_ICTL_BATCH, dtype=np.int64)
    ictl[: abi.N_ICTL] = ref.ictl
    ictl[abi.I_NO_LANES] = 0 if lanes and _lanes_vectorised(kern.kind) else 1
    par = ref.par.copy()
    bands, fac = ref.bands, ref.fac
    iwheel = ref.iwheel.copy()
    cols = np.zeros_like(ref.cols)
    rail = np.ascontiguousarray(np.stack([pk.rail for pk in packs], axis=1))
    veh = np.ascontiguousarray(np.stack([pk.veh for pk in packs], axis=1))
    wheel = np.zeros((abi.N_WHEEL_F_BATCH, B, nw))
    wheel[: abi.N_WHEEL_F] = np.stack([pk.wheel for pk in packs], axis=1)
    loss = np.zeros((B, nw), dtype=np.int64)
    newton = np.zeros(B, dtype=np.int64)
    out = np.zeros((abi.N_OUT, B, n_out_max, nw))
    obs = np.zeros((B, n_out_max, ref.obs.shape[1]))
    for b, pk in enumerate(packs):
        out[:, b, 0] = pk.out[:, 0]
        obs[b, 0] = pk.obs[0]
    # the cases' own packed arrays are in the batch's now: keep only what _result reads
    packs = [_Meta(pk.n_out, pk.stride) for pk in packs]
    active = list(range(B))  # batch lane -> case
    snapshots: list[list[Snapshot]] = [[] for _ in models]
    for b in active:
        if snaps[b] and min(snaps[b]) == 0:
            snapshots[b].append(
                snapshot(model0, 0, par[abi.P_ORIGIN], ref.offsets, rail[abi.S_DISP, b], ref.ridx)
            )
    chunk_eta: list[tuple[int, np.ndarray] | None] = [None] * B
    results: list[RunResult | None] = [None] * B
    step = 0
    for target in events:
        if not active:
            break
        if target <= step:
            continue
        m = target - step
        etas = []
        for lane, c in enumerate(active):
            if step in starts[c]:  # the one-at-a-time driver starts a call here
                eta_c = irregularity_chunk(models[c], step, starts[c][step], ref.x0)
                chunk_eta[c] = (step, eta_c)
                wheel[abi.W_FPREV, lane] = wheel[abi.W_FORCE, lane]
            c0, eta_c = chunk_eta[c]
            etas.append(eta_c[step - c0 : step - c0 + m])
        eta = np.ascontiguousarray(np.stack(etas, axis=1))
        ictl[abi.I_N_STEPS] = m
        ictl[abi.I_STEP0] = step
        status = kern.advance_batch(
            ictl,
            par,
            ref.offsets,
            ref.rail_dof,
            ref.carry,
            bands,
            fac,
            ref.vmat,
            ref.vload,
            eta,
            rail,
            veh,
            wheel,
            iwheel,
            loss,
            newton,
            cols,
            out,
            ref.points,
            obs,
        )
        if status != abi.OK:
            raise _BatchFailed(status)
        step = int(ictl[abi.I_STEP])
        for lane, c in enumerate(active):
            if step in snaps[c]:
                origin = par[abi.P_ORIGIN]
                disp = rail[abi.S_DISP, lane]
                snapshots[c].append(snapshot(model0, step, origin, ref.offsets, disp, ref.ridx))
        if step in ref.repack:  # the window's track changes at the next step's shift
            chains = fac.shape[1] == abi.CHAIN_COLS
            bands, fac = swap_track(model0, ref.repack[step], ref.a, iwheel, chains)
        done = [lane for lane, c in enumerate(active) if ends[c] == step]
        if done:
            for lane in done:
                c = active[lane]
                results[c] = _result(
                    models[c],
                    packs[c],
                    statics[c],
                    lane,
                    ictl,
                    par,
                    rail,
                    veh,
                    wheel,
                    loss,
                    newton,
                    out,
                    obs,
                    snapshots[c],
                )
            keep = [lane for lane in range(len(active)) if lane not in done]
            active = [active[lane] for lane in keep]
            rail = np.ascontiguousarray(rail[:, keep])
            veh = np.ascontiguousarray(veh[:, keep])
            wheel = np.ascontiguousarray(wheel[:, keep])
            loss = np.ascontiguousarray(loss[keep])
            newton = np.ascontiguousarray(newton[keep])
            out = np.ascontiguousarray(out[:, keep])
            obs = np.ascontiguousarray(obs[keep])
    assert all(r is not None for r in results)
    return results


def _result(
    model, pk, static, lane, ictl, par, rail, veh, wheel, loss, newton, out, obs, snapshots
) -> RunResult:
    """Case ``lane``'s RunResult, as :func:`hsrdyna.solver.newmark.integrate` returns it."""
    n_out = pk.n_out
    k_out = int(ictl[abi.I_OUT_N])
    assert k_out == n_out, (k_out, n_out)
    u, v, acc = (rail[r, lane].copy() for r in range(3))
    q, qd, qdd = (veh[r, lane].copy() for r in range(3))
    o = out[:, lane, :n_out]
    return RunResult(
        time=np.arange(n_out) * pk.stride * model.time_step,
        contact_force=o[abi.O_FORCE].copy(),
        wheel_displacement=o[abi.O_WHEEL].copy(),
        rail_displacement_at_wheel=o[abi.O_RAIL].copy(),
        irregularity_at_wheel=o[abi.O_ETA].copy(),
        max_contact_force=wheel[abi.W_FMAX, lane].copy(),
        min_contact_force=wheel[abi.W_FMIN, lane].copy(),
        loss_fraction=loss[lane] / max(model.n_steps, 1),
        snapshots=snapshots,
        observation=obs[lane, :n_out].copy(),
        newton_iterations=int(newton[lane]),
        reinjections=int(ictl[abi.I_REINJECTIONS]),
        n_steps=model.n_steps,
        stride=pk.stride,
        static=static,
        final=State(
            u, v, acc, q, qd, qdd, wheel[abi.W_FORCE, lane].copy(), float(par[abi.P_ORIGIN])
        ),
    )
