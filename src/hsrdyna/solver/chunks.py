"""The chunk loop of a run: where the compiled kernel is called, what each call is given and
what happens between two calls. One definition, used by the one-at-a-time driver
(:func:`hsrdyna.solver.newmark.integrate`) and the batched one
(:func:`hsrdyna.solver.batch.integrate_batch`), so that a case of a batch is called at the
same steps, with the same irregularity chunks, as on its own (and so gets bitwise the same
result).

A run of ``n_steps`` is cut at every snapshot step, at every step after which the moving
window's track changes (track sections) and at the end; between two cuts it goes in calls of
at most ``chunk_steps`` steps (the bound of the irregularity chunk's memory). Before each call
the irregularity under every wheel is sampled for the steps of the call and checked; after a
call that ends where the track changes the new track's operators are packed in and the cached
inverse columns dropped.
"""

from __future__ import annotations

import numpy as np

from hsrdyna.errors import NonFiniteError
from hsrdyna.kernels import abi
from hsrdyna.kernels.loader import load_kernels
from hsrdyna.model.build import Model
from hsrdyna.physics.irregularity.random_profile import EVAL_BLOCK, RandomProfile
from hsrdyna.physics.supports import assemble_track
from hsrdyna.physics.track import Mesh
from hsrdyna.solver.packing import pack_track, snapshot_steps
from hsrdyna.solver.state import Snapshot

__all__ = [
    "call_starts",
    "check_irregularity",
    "irregularity_chunk",
    "snapshot",
    "swap_track",
]


def call_starts(model: Model, repack: dict[int, float], chunk_steps: int) -> dict[int, int]:
    """The steps at which a run calls the kernel, each with the call's number of steps, in
    order (``repack``: the steps after which the track changes,
    :func:`hsrdyna.solver.packing.track_segments`)."""
    snaps = snapshot_steps(model)
    bounds = {*(k for k in snaps if k > 0), *(k for k in repack if k < model.n_steps)}
    starts: dict[int, int] = {}
    step = 0
    for target in sorted({*bounds, model.n_steps}):
        while step < target:
            m = min(chunk_steps, target - step)
            starts[step] = m
            step += m
    return starts


def check_irregularity(eta: np.ndarray, model: Model, t: np.ndarray) -> None:
    """Refuse a non-finite irregularity before the kernel sees it."""
    bad = ~np.isfinite(eta)
    if bad.any():
        k, j = np.argwhere(bad)[0]
        raise NonFiniteError(
            f"the irregularity under wheel {j + 1} is {eta[k, j]} at t = {t[k]:.6g} s (car "
            f"centre at x = {model.speed * t[k]:.4g} m); check the irregularity settings"
        )


def irregularity_chunk(model: Model, step: int, m: int, x0: np.ndarray) -> np.ndarray:
    """The irregularity [m] under the wheels (offsets ``x0`` [m] from the car centre) at steps
    ``step + 1 .. step + m``, shape (m, wheels), checked to be finite."""
    t_new = (step + 1 + np.arange(m)) * model.time_step
    x = model.speed * t_new[:, None] + x0
    if isinstance(model.irregularity, RandomProfile) and x.size > EVAL_BLOCK:
        # the random profile by the kernel module's compiled loop: numpy's operations one
        # for one (hsrdyna.kernels.profile), a few times faster on a long run's chunk
        eta = np.empty(x.shape)
        load_kernels().hermite_profile(
            *model.irregularity.hermite_arguments(), x.reshape(-1), eta.reshape(-1)
        )
    else:
        eta = model.irregularity(x)
    check_irregularity(eta, model, t_new)
    return eta


def snapshot(model: Model, step: int, origin: float, offsets, rail_disp, ridx) -> Snapshot:
    """The rail snapshot at ``step``: the node positions and the rail DOFs' displacements."""
    return Snapshot(step * model.time_step, origin + offsets, rail_disp[ridx])


def swap_track(
    model: Model, origin: float, a: np.ndarray, iwheel: np.ndarray, chains: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """The kernel's ``bands`` and ``fac`` of the window's track at mesh origin ``origin`` [m]
    (``chains``: the factor's form, that of the one it replaces,
    :func:`hsrdyna.solver.packing.pack_track`), and the cached inverse columns in ``iwheel``
    (and a train's column store) dropped: they belong to the old matrix."""
    mesh = Mesh(model.mesh.offsets, origin)
    bands, fac = pack_track(assemble_track(mesh, model.config.track)[0], a, chains)
    iwheel[abi.IW_COLS] = -1
    iwheel[abi.N_WHEEL_I :] = -1
    return bands, fac
