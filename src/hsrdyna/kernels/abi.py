"""The binary interface of the time-stepping kernel: packed-array layout, status codes and the
ahead-of-time signatures, each defined once.

:func:`hsrdyna.kernels.step.advance` takes a few packed arrays instead of one argument per
quantity. This module names the rows and slots of those arrays, the status codes the kernel
returns, and the parameter table from which the ``numba.pycc`` signature strings are derived.
It imports neither numba nor anything else from the package, so that :mod:`hsrdyna.kernels.loader`
(which must not load numba) and the kernel source itself can both use it. ``docs/kernel.md``
describes the layout in prose.

Sizes: ``n`` track DOFs (today all of them rail DOFs), ``n_nodes`` rail nodes, ``nw`` wheels,
``ncar`` vehicle blocks of ``nq`` DOFs each (``nv = ncar * nq``), half-bandwidth ``bw`` of the
symmetric banded track matrices (3 for Hermite beam elements), ``n_out`` recorded samples.
"""

from __future__ import annotations

__all__ = [
    "OK",
    "NOT_CONVERGED",
    "OUT_OF_MESH",
    "NON_FINITE",
    "STATUS_NAMES",
    "ADVANCE_PARAMS",
    "ADVANCE_RETURN",
    "ADVANCE_BATCH_PARAMS",
    "REINJECT_PARAMS",
    "REINJECT_RETURN",
    "PROFILE_PARAMS",
    "PROFILE_RETURN",
    "signature",
]

# --- status codes returned by advance()
#: the four-chain track factor's width (hsrdyna.solver.chains): the kernels tell the form by it
CHAIN_COLS = 4

OK = 0  #: all steps done
NOT_CONVERGED = 1  #: the contact Newton iteration of a step did not converge
OUT_OF_MESH = 2  #: a wheel left the rail mesh
NON_FINITE = 3  #: a contact force, the contact residual or a wheel displacement is NaN or inf
STATUS_NAMES = {
    OK: "ok",
    NOT_CONVERGED: "not converged",
    OUT_OF_MESH: "out of mesh",
    NON_FINITE: "non-finite",
}

# --- ictl: int64 control and counters (inputs, then in/out counters, then outputs)
I_N_STEPS = 0  #: steps to advance in this call
I_STEP0 = 1  #: global index of the step the state refers to
I_MAXIT = 2  #: Newton iteration limit per step
I_STRIDE = 3  #: record every I_STRIDE-th global step
I_WINDOW = 4  #: 1: the mesh travels with the train (re-injection), 0: fixed mesh
I_OUT_N = 5  #: in/out: next free row of the output block
I_NEWTON = 6  #: in/out: Newton iterations, accumulated
I_REINJECTIONS = 7  #: in/out: window shifts, accumulated
I_STEP = 8  #: out: global step reached (the failing step on an error)
I_FAIL_ITER = 9  #: out: Newton iterations of the failing step
N_ICTL = 10
I_FAIL_CASE = 10  #: batched kernel, out: the case that failed (-1: all, a wheel off the mesh)
I_NO_LANES = 11  #: batched kernel, in: 1 runs the case-by-case path even where the lane kernel
#: applies (hsrdyna.kernels.lanes; tests and benchmarks), 0 chooses automatically
N_ICTL_BATCH = 12

# --- par: float64 parameters (SI) and the mesh origin (in/out), then failure information
P_DT = 0  #: time step [s]
P_SPEED = 1  #: train speed [m/s]
P_A0 = 2  #: Newmark constants a0..a5 at P_A0 .. P_A0 + 5
P_GAMMA = 8  #: Newmark delta (gamma)
P_CM_RATIO = 9  #: c/m when the track damping is that multiple of its mass matrix, else -1
P_HERTZ = 10  #: Hertz constant K_H [N/m^1.5]
P_TOL = 11  #: Newton tolerance on the contact residual [N]
P_SHIFT = 12  #: window shift (re-injection interval) [m]
P_ORIGIN = 13  #: in/out: absolute position of the mesh pattern's reference point [m]
P_FAIL_TIME = 14  #: out: time of the failing step [s]
P_FAIL_RESIDUAL = 15  #: out: contact residual of the failing step [N]
P_FAIL_X = 16  #: out: car-centre (or, out of mesh, wheel) position of the failing step [m]
P_CORRECTOR = 17  #: 0: rail correction from the cached columns; 1: one banded solve (trains)
P_FOUND_K = 18  #: foundation stiffness per length k [N/m^2] (ground force at points)
P_FOUND_C = 19  #: foundation damping per length c [N s/m^2] (ground force at points)
P_BAY = 20  #: bay length [m]: continuous track integrates the ground force over it; a point
#: is recorded while the bay centred on it lies inside the window
P_DISCRETE = 21  #: 1: discrete track (ground force = the nearest sleeper's subgrade force), 0: not
P_EI = 22  #: Timoshenko rail: bending stiffness EI [N m^2] (element shear parameter Phi)
P_KGA = 23  #: Timoshenko rail: shear stiffness kappa G A [N]; 0: Euler-Bernoulli (Hermite)
N_PAR = 24

# --- wheel: float64 (N_WHEEL_F, nw) per-wheel data
W_OFFSET = 0  #: wheel position relative to the train's reference point [m] (input)
W_FORCE = 1  #: contact force [N] (state)
W_FMAX = 2  #: running maximum of the contact force [N]
W_FMIN = 3  #: running minimum of the contact force [N]
N_WHEEL_F = 4
W_FPREV = 4  #: batched kernel: the previous step's contact force [N] (trains' Newton start)
N_WHEEL_F_BATCH = 5

# --- iwheel: int64 (N_WHEEL_I, nw) per-wheel indices and counters
IW_CAR = 0  #: vehicle block (car) the wheel belongs to (input)
IW_DOF = 1  #: the wheel's DOF inside its car's block (input)
IW_ELEM = 2  #: rail element under the wheel (state: search start)
IW_COLS = 3  #: element whose inverse columns are cached in cols[j], -1 for none (state)
IW_LOSS = 4  #: steps out of contact, accumulated
IW_SLOT = 5  #: column set of cols[j] holding the current element's columns (0 for one car)
N_WHEEL_I = 6
#: rows N_WHEEL_I + s (s <= S): element whose columns are in column set s of cols (-1
#: empty); trains keep S + 1 sets per wheel, a single car S = 0 (one set, row unused)

# --- carry: int64 (n,) how each track DOF is mapped when the window shifts
CARRY_RAIL = -2  #: a rail DOF: Hermite (Timoshenko: IIE) re-injection at its node's new position
CARRY_REST = -1  #: a DOF entering the window: starts at rest
#: any k >= 0: the DOF takes the old DOF k's values (travels with its sleeper)

# --- rail / veh state blocks: rows
S_DISP, S_VEL, S_ACC = 0, 1, 2  #: rows of rail (3, n) and veh (3, nv)

# --- vmat (3, ncar, nq, nq): vehicle operators per car
V_MASS, V_DAMPING, V_INVERSE = 0, 1, 2  #: M, C and (K + a0 M + a1 C)^-1

# --- out (N_OUT, n_out, nw): recorded histories
O_FORCE = 0  #: contact force [N]
O_WHEEL = 1  #: wheel displacement [m]
O_RAIL = 2  #: rail deflection under the wheel [m]
O_ETA = 3  #: irregularity under the wheel [m]
N_OUT = 4

# --- points: float64 (N_POINT_F, n_points) per observation point
PT_X = 0  #: position x fixed on the track [m]
PT_SLEEPER = 1  #: discrete track: position of the sleeper nearest to x [m] (else unused)
PT_KF = 2  #: discrete track: that sleeper's subgrade stiffness k_f [N/m]
PT_CF = 3  #: discrete track: that sleeper's subgrade damping c_f [N s/m]
N_POINT_F = 4

# --- obs (n_out, 3 n_points + 3 n_cars): observation histories, column blocks in this order
OBS_DISP = 0  #: block 0: rail displacement at each point [m] (0 outside the window)
OBS_ACC = 1  #: block 1: rail acceleration at each point [m/s^2]
OBS_GROUND = 2  #: block 2: ground force at each point [N], downward: over the bay centred on
#: it (continuous track) or -(k_f z_b + c_f dz_b/dt) of its nearest sleeper (discrete track)
N_OBS_POINT = 3  #: point blocks; then the car bodies (n_cars) and the bogies (2 n_cars)

_I8, _F8 = "i8", "f8"
_F1, _F2, _F3, _F4, _I1, _I2 = (
    "f8[::1]",
    "f8[:, ::1]",
    "f8[:, :, ::1]",
    "f8[:, :, :, ::1]",
    "i8[::1]",
    "i8[:, ::1]",
)

#: advance's parameters in order, with their numba types (C-contiguous arrays) and meaning
ADVANCE_PARAMS: tuple[tuple[str, str, str], ...] = (
    ("ictl", _I1, "(N_ICTL,) control and counters, I_* slots"),
    ("par", _F1, "(N_PAR,) parameters, mesh origin and failure information, P_* slots"),
    ("offsets", _F1, "(n_nodes,) rail node offsets of the mesh pattern [m]"),
    ("rail_dof", _I1, "(n_nodes,) index of node p's deflection DOF (rotation at +1)"),
    ("carry", _I1, "(n,) window-shift map of every track DOF, CARRY_* or an old index"),
    ("bands", _F3, "(2, 2 bw + 1, n) track mass and damping by diagonals"),
    ("fac", _F2, "(n, 2 bw + 1) scaled Cholesky factor of K + a0 M + a1 C"),
    ("vmat", _F4, "(3, ncar, nq, nq) vehicle M, C and inverse effective stiffness, V_*"),
    ("vload", _F1, "(nv,) vehicle gravity load [N]"),
    ("eta", _F2, "(n_steps, nw) irregularity under each wheel at each new step [m]"),
    ("rail", _F2, "(3, n) track state: displacement, velocity, acceleration, S_*"),
    ("veh", _F2, "(3, nv) vehicle state, S_*"),
    ("wheel", _F2, "(N_WHEEL_F, nw) per-wheel floats, W_*"),
    ("iwheel", _I2, "(N_WHEEL_I + S + 1, nw) per-wheel indices and counters, IW_*"),
    ("cols", _F3, "(nw, 4 (S + 1), n) cached columns of the inverse effective track matrix"),
    ("out", _F3, "(N_OUT, n_out, nw) recorded histories, O_*"),
    ("points", _F2, "(N_POINT_F, n_points) observation points fixed on the track, PT_*"),
    ("obs", _F2, "(n_out, 3 n_points + 3 n_cars) observation histories, OBS_* blocks"),
)
ADVANCE_RETURN = _I8  #: the status code

#: advance_batch's parameters: advance's with a case axis (B cases sharing all but the
#: irregularity; hsrdyna.kernels.batch)
ADVANCE_BATCH_PARAMS: tuple[tuple[str, str, str], ...] = (
    ("ictl", _I1, "(N_ICTL_BATCH,) control and counters shared by the cases, I_* slots"),
    ("par", _F1, "(N_PAR,) parameters, mesh origin and failure information, P_* slots"),
    ("offsets", _F1, "(n_nodes,) rail node offsets of the mesh pattern [m]"),
    ("rail_dof", _I1, "(n_nodes,) index of node p's deflection DOF (rotation at +1)"),
    ("carry", _I1, "(n,) window-shift map of every track DOF, CARRY_* or an old index"),
    ("bands", _F3, "(2, 2 bw + 1, n) track mass and damping by diagonals"),
    ("fac", _F2, "(n, 2 bw + 1) scaled Cholesky factor of K + a0 M + a1 C"),
    ("vmat", _F4, "(3, ncar, nq, nq) vehicle M, C and inverse effective stiffness, V_*"),
    ("vload", _F1, "(nv,) vehicle gravity load [N]"),
    ("eta", _F3, "(n_steps, B, nw) irregularity under each wheel of each case [m]"),
    ("rail", _F3, "(3, B, n) track states, S_* rows, case by case"),
    ("veh", _F3, "(3, B, nv) vehicle states, S_* rows"),
    ("wheel", _F3, "(N_WHEEL_F_BATCH, B, nw) per-case wheel floats, W_* and W_FPREV"),
    ("iwheel", _I2, "(N_WHEEL_I + S + 1, nw) shared per-wheel indices, IW_*"),
    ("loss", _I2, "(B, nw) steps out of contact, accumulated"),
    ("newton", _I1, "(B,) Newton iterations of each case, accumulated"),
    ("cols", _F3, "(nw, 4 (S + 1), n) cached columns of the inverse effective track matrix"),
    ("out", _F4, "(N_OUT, B, n_out, nw) recorded histories of each case, O_*"),
    ("points", _F2, "(N_POINT_F, n_points) observation points fixed on the track, PT_*"),
    ("obs", _F3, "(B, n_out, 3 n_points + 3 n_cars) observation histories of each case"),
)

REINJECT_PARAMS: tuple[tuple[str, str, str], ...] = (
    ("offsets", _F1, "(n_nodes,) rail node offsets [m]"),
    ("rail_dof", _I1, "(n_nodes,) index of node p's deflection DOF"),
    ("carry", _I1, "(n,) window-shift map, CARRY_* or an old index"),
    ("old_origin", _F8, "mesh origin before the shift [m]"),
    ("new_origin", _F8, "mesh origin after the shift [m]"),
    ("fields", _F2, "(k, n) fields to map, in place"),
    ("work", _F2, "(k, n) scratch"),
)
REINJECT_RETURN = "void"

PROFILE_PARAMS: tuple[tuple[str, str, str], ...] = (
    ("values", _F1, "(count,) the harmonic sum on the grid s_j = j h [m]"),
    ("slopes", _F1, "(count,) its slope there [m/m]"),
    ("spacing", _F8, "h, the grid spacing [m]"),
    ("start", _F8, "the zone's start on the track [m]"),
    ("length", _F8, "the zone's length [m]"),
    ("taper", _F8, "T, the raised-cosine taper at both ends [m] (0: none)"),
    ("x", _F1, "(m,) track positions [m]"),
    ("out", _F1, "(m,) the profile at x [m], written"),
)
PROFILE_RETURN = "void"


def signature(params: tuple[tuple[str, str, str], ...], returns: str) -> str:
    """The numba signature string ``returns(type, type, ...)`` of a parameter table."""
    return f"{returns}({', '.join(t for _, t, _ in params)})"
