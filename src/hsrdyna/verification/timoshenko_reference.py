"""An independent time-domain solution of the Timoshenko rail under the moving vehicle, to check
the solver's Timoshenko path (docs/timoshenko.md, "Against an independent time-domain
solution").

It shares no rail, contact or integration code with the kernel or with
:mod:`hsrdyna.solver`:

* the rail is a Timoshenko beam of **linear** two-node elements (``w`` and ``θ`` both
  linear) with **one-point (reduced) shear integration**, not the IIE element; consistent
  translational and rotary mass, consistent Kelvin foundation, on a long **fixed uniform**
  mesh (no moving window, no re-injection);
* the contact force acts on the rail through the linear element's shape functions (no
  in-element compliance: a linear element follows the kink under the load by itself as
  ``h → 0``);
* the time integration is its own average-acceleration Newmark on scipy sparse matrices
  (``scipy.sparse.linalg.splu``); the Hertz contact is solved each step by Newton on the
  wheel forces through the contact flexibility of the rail and of the vehicle (Schur
  complement), to ``1e-10 P0``.

What it takes from the package is the input of the problem, not its solution: the vehicle's
10-DOF matrices and gravity load, the Hertz constant, the static wheel load and the
irregularity each wheel feels (``Model.irregularity``: the sinusoid or the wheel flat).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from hsrdyna.model.build import Model

__all__ = [
    "ReferenceRun",
    "add_discrete_supports",
    "graded_nodes",
    "linear_timoshenko_rail",
    "timoshenko_reference_run",
]

WHEELS = np.array([6, 7, 8, 9])


@dataclass(frozen=True)
class ReferenceRun:
    """Result of :func:`timoshenko_reference_run`.

    Attributes
    ----------
    time : ndarray (n + 1,)
        Time [s], from 0 (static equilibrium) every step.
    contact_force : ndarray (n + 1, 4)
        Wheel-rail contact forces [N], compressive positive.
    static_wheel_load : float
        P0 [N].
    n_dofs : int
        Rail DOFs of the fixed mesh.
    """

    time: np.ndarray
    contact_force: np.ndarray
    static_wheel_load: float
    n_dofs: int


def linear_timoshenko_rail(
    nodes: np.ndarray,
    ei: float,
    kga: float,
    m: float,
    rho_i: float,
    k_f: float,
    c_f: float,
) -> tuple[sp.csc_array, sp.csc_array, sp.csc_array]:
    """Global ``M, C, K`` of linear Timoshenko elements on a Kelvin layer.

    DOFs ``(w_i, θ_i)`` of node ``i`` at ``2i, 2i + 1`` [m, rad], ``θ`` with the sign of
    ``dw/dx``. Per element of length ``h``: bending ``EI/h`` on ``θ``; shear ``κGA h b bᵀ``
    with the mid-element shear strain ``b·u = (w₂ − w₁)/h − (θ₁ + θ₂)/2`` (one-point
    integration, no shear locking); mass ``m h/6 [[2, 1], [1, 2]]`` on ``w`` and
    ``ρI h/6 [[2, 1], [1, 2]]`` on ``θ``; foundation ``k_f h/6 [[2, 1], [1, 2]]`` and
    ``c_f h/6 [[2, 1], [1, 2]]`` on ``w``.

    Parameters
    ----------
    nodes : ndarray (n_nodes,)
        Increasing node positions [m].
    ei, kga : float
        Bending [N m^2] and shear [N] stiffness.
    m, rho_i : float
        Mass [kg/m] and rotary inertia [kg m] per unit length.
    k_f, c_f : float
        Foundation stiffness [N/m^2] and damping [N s/m^2] per unit length.
    """
    h = np.diff(np.asarray(nodes, dtype=float))
    ne = h.size
    z = np.zeros(ne)
    lin = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6
    w, t = [0, 2], [1, 3]
    b = np.stack([-1 / h, np.full(ne, -0.5), 1 / h, np.full(ne, -0.5)], axis=1)
    ke = (kga * h)[:, None, None] * b[:, :, None] * b[:, None, :]
    ke[np.ix_(np.arange(ne), t, t)] += (ei / h)[:, None, None] * np.array(
        [[1.0, -1.0], [-1.0, 1.0]]
    )
    ke[np.ix_(np.arange(ne), w, w)] += (k_f * h)[:, None, None] * lin
    me = np.zeros((ne, 4, 4))
    me[np.ix_(np.arange(ne), w, w)] = (m * h + z)[:, None, None] * lin
    me[np.ix_(np.arange(ne), t, t)] = (rho_i * h)[:, None, None] * lin
    ce = np.zeros((ne, 4, 4))
    ce[np.ix_(np.arange(ne), w, w)] = (c_f * h)[:, None, None] * lin
    dofs = 2 * np.arange(ne)[:, None] + np.arange(4)[None, :]
    rows = np.repeat(dofs, 4, axis=1).ravel()
    cols = np.tile(dofs, (1, 4)).ravel()
    n = 2 * (ne + 1)

    def glob(e: np.ndarray) -> sp.csc_array:
        return sp.csc_array((e.ravel(), (rows, cols)), shape=(n, n))

    return glob(me), glob(ce), glob(ke)


def add_discrete_supports(
    mats: tuple[sp.csc_array, sp.csc_array, sp.csc_array],
    rail_dofs: np.ndarray,
    pad: tuple[float, float],
    sleeper_mass: float,
    ballast: tuple[float, float],
    ballast_mass: float,
    subgrade: tuple[float, float],
) -> tuple[sp.csc_array, sp.csc_array, sp.csc_array]:
    """Append a support per rail seat: rail ``w`` – pad – sleeper mass – ballast – ballast
    mass – subgrade – ground (no shear coupling of the ballast masses).

    Parameters
    ----------
    mats : (M, C, K)
        The rail's matrices.
    rail_dofs : ndarray of int
        The rail deflection DOF of every seat.
    pad, ballast, subgrade : (stiffness [N/m], damping [N s/m])
    sleeper_mass, ballast_mass : float
        [kg].

    Returns
    -------
    (M, C, K) with the sleeper and ballast DOFs after the rail's: seat j's sleeper at
    ``n + 2j``, its ballast mass at ``n + 2j + 1``.
    """
    n = mats[0].shape[0]
    ns = len(rail_dofs)
    zs = n + 2 * np.arange(ns)
    zb = zs + 1
    size = n + 2 * ns

    def spring(i: np.ndarray, j: np.ndarray | None, val: float) -> list[tuple]:
        """(rows, cols, values) of a spring ``val`` between DOFs i and j (None: ground)."""
        out = [(i, i, np.full(ns, val))]
        if j is not None:
            out += [(j, j, np.full(ns, val)), (i, j, np.full(ns, -val)), (j, i, np.full(ns, -val))]
        return out

    parts = [
        spring(zs, None, sleeper_mass) + spring(zb, None, ballast_mass),
        spring(rail_dofs, zs, pad[1]) + spring(zs, zb, ballast[1]) + spring(zb, None, subgrade[1]),
        spring(rail_dofs, zs, pad[0]) + spring(zs, zb, ballast[0]) + spring(zb, None, subgrade[0]),
    ]
    out = []
    for mat, extra in zip(mats, parts, strict=True):
        coo = mat.tocoo()
        rows = np.concatenate([coo.row] + [e[0] for e in extra])
        cols = np.concatenate([coo.col] + [e[1] for e in extra])
        vals = np.concatenate([coo.data] + [e[2] for e in extra])
        out.append(sp.csc_array((vals, (rows, cols)), shape=(size, size)))
    return out[0], out[1], out[2]


def graded_nodes(
    x_min: float, x_max: float, bay: float, h: float, h_coarse: float, fine: list
) -> np.ndarray:
    """Nodes at every ``x_min + j bay`` (so the sleepers of a lattice of spacing ``bay`` can
    be nodes), each bay cut into equal elements of at most ``h`` [m] where the bay meets one
    of the ``fine`` intervals ``(a, b)`` [m], else of at most ``h_coarse``."""
    edges = x_min + bay * np.arange(int(round((x_max - x_min) / bay)) + 1)
    pts = [edges[:1]]
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        size = h if any(a < hi and b > lo for lo, hi in fine) else h_coarse
        k = max(1, int(np.ceil(bay / size - 1e-9)))
        pts.append(a + (b - a) * np.arange(1, k + 1) / k)
    return np.concatenate(pts)


def timoshenko_reference_run(
    model: Model,
    h: float,
    dt: float,
    t_end: float,
    margin: float = 6.0,
    h_coarse: float | None = None,
) -> ReferenceRun:
    """Integrate the vehicle on the linear-element Timoshenko rail from static equilibrium.

    Parameters
    ----------
    model : Model
        The case (its vehicle, Hertz constant, irregularity, speed, rail, foundation and
        sleeper parameters; its mesh, track matrices and time step are not used). Continuous
        or discrete track (uniform, no sections, no ballast shear coupling).
    h : float
        Element length [m] where the wheels run (from 0.5 m behind each wheel's start to
        0.5 m past its end).
    dt : float
        Time step [s].
    t_end : float
        End of the run [s].
    margin : float
        Rail beyond the first and last wheel's path [m] (the mesh ends are free).
    h_coarse : float, optional
        Element length elsewhere [m]; default ``min(0.04, 4 h)``.

    Returns
    -------
    ReferenceRun
    """
    cfg = model.config
    tr = cfg.track
    if tr.sections:
        raise ValueError("track.sections: the reference has uniform track only")
    discrete = tr.support == "discrete"
    sl = tr.sleepers
    if discrete and (sl.ballast_shear_stiffness or sl.ballast_shear_damping):
        raise ValueError("track.sleepers.ballast_shear_*: the reference has no shear coupling")
    r = tr.rail
    ei = r.youngs_modulus * r.second_moment_of_area
    kga = r.shear_coefficient * r.shear_modulus * r.area
    rho_i = r.mass_per_length * r.second_moment_of_area / r.area
    veh = model.vehicle
    d = np.asarray(veh.wheel_offsets, dtype=float)
    v = float(model.speed)
    travel = v * t_end
    bay = sl.spacing if discrete else 0.6
    x_min = sl.first + bay * np.floor((d.min() - margin - sl.first) / bay)
    x_max = sl.first + bay * np.ceil((d.max() + travel + margin - sl.first) / bay)
    fine = [(x - 0.5, x + travel + 0.5) for x in d]
    hc = min(0.04, 4 * h) if h_coarse is None else h_coarse
    nodes = graded_nodes(x_min, x_max, bay, h, hc, fine)
    fnd = tr.foundation
    k_f, c_f = (0.0, 0.0) if discrete else (fnd.stiffness, fnd.damping)
    M, C, K = linear_timoshenko_rail(nodes, ei, kga, r.mass_per_length, rho_i, k_f, c_f)
    n_rail = M.shape[0]
    if discrete:
        seat = np.flatnonzero(np.abs(((nodes - sl.first) / bay + 0.5) % 1.0 - 0.5) < 1e-6)
        M, C, K = add_discrete_supports(
            (M, C, K),
            2 * seat,
            (sl.pad_stiffness, sl.pad_damping),
            sl.sleeper_mass,
            (sl.ballast_stiffness, sl.ballast_damping),
            sl.ballast_mass,
            (sl.subgrade_stiffness, sl.subgrade_damping),
        )
    n = M.shape[0]
    kh = float(model.hertz_constant)
    P0 = float(veh.static_wheel_load)

    def locate(pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The rail ``w`` DOFs of each wheel's element ends (4, 2) and their linear weights."""
        e = np.searchsorted(nodes, pos, side="right") - 1
        if e.min() < 0 or e.max() >= nodes.size - 1:
            raise ValueError("a wheel left the reference mesh")
        xi = (pos - nodes[e]) / (nodes[e + 1] - nodes[e])
        return np.stack([2 * e, 2 * e + 2], axis=1), np.stack([1 - xi, xi], axis=1)

    # static equilibrium: each wheel carries P0 (checked below on the vehicle's wheel rows)
    eta = model.irregularity(d)
    idx, wts = locate(d)
    load = np.zeros(n)
    np.add.at(load, idx.ravel(), -P0 * wts.ravel())
    u = splu(K.tocsc()).solve(load)
    d0 = (P0 / kh) ** (2.0 / 3.0)
    q = np.zeros(10)
    q[WHEELS] = (u[idx] * wts).sum(axis=1) + eta - d0
    free = np.setdiff1d(np.arange(10), WHEELS)
    g = veh.gravity_load
    q[free] = np.linalg.solve(
        veh.K[np.ix_(free, free)], g[free] - veh.K[np.ix_(free, WHEELS)] @ q[WHEELS]
    )
    wheel_res = veh.K[WHEELS] @ q - g[WHEELS] - P0
    if np.abs(wheel_res).max() > 1e-8 * P0:
        raise ValueError("the static wheel loads are not P0 (an asymmetric vehicle)")

    alpha, delta = 0.25, 0.5
    a0, a1 = 1 / (alpha * dt**2), delta / (alpha * dt)
    lu = splu((K + a0 * M + a1 * C).tocsc())
    av = veh.K + a0 * veh.M + a1 * veh.C
    av_inv = np.linalg.inv(av)
    gv = av_inv[np.ix_(WHEELS, WHEELS)]
    ud, ua = np.zeros(n), np.zeros(n)
    qd, qa = np.zeros(10), np.zeros(10)
    f = np.full(4, P0)
    n_steps = int(np.ceil(t_end / dt - 1e-9))
    out = np.empty((n_steps + 1, 4))
    out[0] = f
    tol = 1e-10 * P0
    rhs = np.zeros((n, 5))
    cols = np.array([[1, 1], [2, 2], [3, 3], [4, 4]])
    for k in range(1, n_steps + 1):
        pos = v * k * dt + d
        idx, wts = locate(pos)
        eta = model.irregularity(pos)
        # Newmark (average acceleration) effective loads of the rail and of the vehicle
        br = M @ (a0 * u + dt * a0 * ud + (0.5 / alpha - 1) * ua) + C @ (
            a1 * u + (delta / alpha - 1) * ud + dt * (0.5 * delta / alpha - 1) * ua
        )
        bv = (
            g
            + veh.M @ (a0 * q + dt * a0 * qd + (0.5 / alpha - 1) * qa)
            + veh.C @ (a1 * q + (delta / alpha - 1) * qd + dt * (0.5 * delta / alpha - 1) * qa)
        )
        rhs[:] = 0.0
        rhs[:, 0] = br
        rhs[idx, cols] = wts
        sol = lu.solve(rhs)
        u_star, phi = sol[:, 0], sol[:, 1:]
        q_star = av_inv @ bv
        d_star = (u_star[idx] * wts).sum(axis=1) - q_star[WHEELS] + eta
        G = np.einsum("jk,jkl->jl", wts, phi[idx]) + gv
        for _ in range(60):
            pen = d_star - G @ f
            kt = 1.5 * kh * np.sqrt(np.maximum(pen, 0.0))
            res = f - kh * np.maximum(pen, 0.0) ** 1.5
            step = np.linalg.solve(np.eye(4) + kt[:, None] * G, res)
            f = f - step
            if np.abs(step).max() < tol:
                break
        else:
            raise RuntimeError(f"the reference contact did not converge at step {k}")
        un = u_star - phi @ f
        qn = q_star + av_inv[:, WHEELS] @ f
        uan = a0 * (un - u) - a0 * dt * ud - (0.5 / alpha - 1) * ua
        qan = a0 * (qn - q) - a0 * dt * qd - (0.5 / alpha - 1) * qa
        ud = ud + dt * ((1 - delta) * ua + delta * uan)
        qd = qd + dt * ((1 - delta) * qa + delta * qan)
        u, ua, q, qa = un, uan, qn, qan
        out[k] = f
    return ReferenceRun(np.arange(n_steps + 1) * dt, out, P0, n_rail)
