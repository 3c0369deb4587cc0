"""The state of a run and what it gives: the Newmark constants (paper eq. 14), the state of
the rail and the vehicle at one step, a rail snapshot and the :class:`RunResult` of a case.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hsrdyna.model.build import Model
from hsrdyna.solver.equilibrium import StaticState

__all__ = ["NewmarkConstants", "RunResult", "Snapshot", "State", "rest_state"]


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


def rest_state(model: Model, static: StaticState) -> State:
    """The state at rest in the static equilibrium ``static``, on the mesh at t = 0."""
    nv0 = static.vehicle.size
    return State(
        u=static.rail,
        v=np.zeros_like(static.rail),
        a=np.zeros_like(static.rail),
        q=static.vehicle,
        qd=np.zeros(nv0),
        qdd=np.zeros(nv0),
        f=static.contact_force,
        origin=model.mesh.origin,
    )
