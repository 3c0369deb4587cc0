"""Timoshenko rail: the interdependent interpolation element and its closed-form references.

The rail is a Timoshenko beam (shear deformation and rotary inertia) of bending stiffness
``EI`` [N m^2], shear stiffness ``kappa G A`` [N], mass per length ``m`` [kg/m] and rotary
inertia per length ``rho I = m I / A`` [kg m]. With ``w`` the deflection [m] (positive upward)
and ``theta`` the rotation of the cross-section [rad] (positive as ``dw/dx``; ``theta = dw/dx``
only in the Euler-Bernoulli limit), shear force ``Q = kappa G A (w' - theta)`` and bending
moment ``M = EI theta'``, the equations of motion on a Kelvin foundation (``k_f`` [N/m^2],
``c_f`` [N s/m^2]) under a distributed upward load ``q`` [N/m] are::

    m w_tt   = kappa G A (w'' - theta') - k_f w - c_f w_t + q
    rhoI th_tt = EI theta'' + kappa G A (w' - theta)

Finite element: the two-node interdependent interpolation element (IIE) of Friedman &
Kosmatka (1993, Computers & Structures 47(3), 473-481). DOFs per node ``(w, theta)``, element
DOF order ``(w1, theta1, w2, theta2)``, the order of :mod:`hsrdyna.physics.track` (global
DOF ``2 i`` is ``w`` of node ``i``, ``2 i + 1`` its rotation). The shape functions are the
exact static solution of the homogeneous beam (cubic ``w``, quadratic ``theta``, coupled through
``Phi = 12 EI / (kappa G A h^2)``); stiffness, consistent mass (translational ``m ∫N_wᵀN_w``
and rotary ``rhoI ∫N_thᵀN_th``) and the consistent foundation ``k_f ∫N_wᵀN_w`` follow from
them in closed form (:func:`iie_unit_matrices`). ``Phi = 0`` gives the Hermite element of
:mod:`hsrdyna.physics.track` exactly.

Closed forms: the frequencies of a simply supported span (:func:`simply_supported_frequencies`,
the pinned-pinned mode between rigid supports), the dispersion relation on a Winkler
foundation (:func:`dispersion_frequencies`, :func:`bending_wavenumber`), the wavenumber-domain
dynamic stiffness (:func:`timoshenko_dynamic_stiffness`), the receptance of the infinite beam
on a Kelvin foundation under a harmonic (or static) point load by residues
(:func:`point_load_receptance`) and the in-element compliance that restores the shear
deflection an element misses under a point load between its nodes
(:func:`in_element_compliance`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from scipy.linalg import solve_banded

__all__ = [
    "BANDWIDTH",
    "TimoshenkoRail",
    "shear_parameter",
    "iie_shape",
    "iie_shape_derivatives",
    "iie_unit_matrices",
    "element_matrices",
    "assemble",
    "interpolation_vector",
    "rail_deflection_at",
    "simply_supported_frequencies",
    "pinned_pinned_frequency",
    "euler_bernoulli_pinned_pinned_frequency",
    "dispersion_frequencies",
    "bending_wavenumber",
    "timoshenko_dynamic_stiffness",
    "point_load_receptance",
    "in_element_compliance",
    "MASS_KINDS",
    "bloch_frequencies",
    "harmonic_point_receptance",
]

BANDWIDTH = 3  #: upper half-bandwidth of the rail-only banded matrices (as hsrdyna.physics.track)


@dataclass(frozen=True)
class TimoshenkoRail:
    """Timoshenko rail parameters (UIC60 defaults for the shear values).

    Attributes
    ----------
    youngs_modulus : float
        E [Pa].
    second_moment_of_area : float
        I [m^4].
    mass_per_length : float
        m [kg/m].
    shear_modulus : float
        G [Pa] (8.1e10, steel).
    shear_coefficient : float
        kappa [-] (0.4, UIC60 vertical bending).
    area : float
        Cross-section A [m^2] (7.687e-3 = 60.34 kg/m / 7850 kg/m^3).

    Raises
    ------
    ValueError
        If any value is not a positive finite number; the message names the config key
        ``track.rail.<name>``.
    """

    youngs_modulus: float
    second_moment_of_area: float
    mass_per_length: float
    shear_modulus: float = 8.1e10
    shear_coefficient: float = 0.4
    area: float = 7.687e-3

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            ok = isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)
            if not ok or not math.isfinite(float(v)) or float(v) <= 0.0:
                raise ValueError(f"track.rail.{f.name} = {v!r}: must be a positive finite number")

    @property
    def bending_stiffness(self) -> float:
        """EI [N m^2]."""
        return self.youngs_modulus * self.second_moment_of_area

    @property
    def shear_stiffness(self) -> float:
        """kappa G A [N]."""
        return self.shear_coefficient * self.shear_modulus * self.area

    @property
    def rotary_inertia(self) -> float:
        """Rotary inertia per length rho I = m I / A [kg m]."""
        return self.mass_per_length * self.second_moment_of_area / self.area


def _positive(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} = {value!r}: must be a positive finite number")
    return v


def _nonnegative(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name} = {value!r}: must be a finite number >= 0")
    return v


def shear_parameter(rail: TimoshenkoRail, length: float) -> float:
    """``Phi = 12 EI / (kappa G A h^2)`` [-] of an element of length ``h`` [m]."""
    h = _positive("element length", length)
    return 12.0 * rail.bending_stiffness / (rail.shear_stiffness * h * h)


def iie_shape(
    xi: np.ndarray | float, length: np.ndarray | float, phi: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray]:
    """IIE shape functions of deflection and rotation at local coordinate ``xi``.

    ``w(xi) = N_w(xi) @ q`` [m] and ``theta(xi) = N_th(xi) @ q`` [rad] for the element DOFs
    ``q = (w1, theta1, w2, theta2)``::

        N_w  = [(1 - xi)(1 + Phi + xi - 2 xi^2),  h xi (1 - xi)(2 - 2 xi + Phi) / 2,
                xi (Phi + 3 xi - 2 xi^2),         -h xi (1 - xi)(2 xi + Phi) / 2] / (1 + Phi)
        N_th = [-6 xi (1 - xi) / h,  (1 - xi)(1 + Phi - 3 xi),
                 6 xi (1 - xi) / h,  xi (3 xi - 2 + Phi)] / (1 + Phi)

    Parameters
    ----------
    xi : float or array
        ``(x - x_left) / h`` in [0, 1].
    length : float
        Element length h [m].
    phi : float
        Shear parameter Phi (:func:`shear_parameter`; 0 gives the Hermite functions).
        ``length`` and ``phi`` may be arrays broadcasting with ``xi`` (one element per point).

    Returns
    -------
    N_w, N_th : ndarray, shape (..., 4)
    """
    xi = np.asarray(xi, dtype=float)
    h, phi = np.asarray(length, dtype=float), np.asarray(phi, dtype=float)
    d = (1.0 + phi)[..., None]
    u = 1.0 - xi
    Nw = np.stack(
        [
            u * (1.0 + phi + xi - 2.0 * xi * xi),
            h * xi * u * (2.0 - 2.0 * xi + phi) / 2.0,
            xi * (phi + 3.0 * xi - 2.0 * xi * xi),
            -h * xi * u * (2.0 * xi + phi) / 2.0,
        ],
        axis=-1,
    )
    Nt = np.stack(
        [
            -6.0 * xi * u / h,
            u * (1.0 + phi - 3.0 * xi),
            6.0 * xi * u / h,
            xi * (3.0 * xi - 2.0 + phi),
        ],
        axis=-1,
    )
    return Nw / d, Nt / d


def iie_shape_derivatives(
    xi: np.ndarray | float, length: np.ndarray | float, phi: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray]:
    """x-derivatives ``dN_w/dx`` [1/m, 1] and ``dN_th/dx`` [1/m^2, 1/m] of :func:`iie_shape`."""
    xi = np.asarray(xi, dtype=float)
    h, phi = np.asarray(length, dtype=float), np.asarray(phi, dtype=float)
    d = (1.0 + phi)[..., None]
    x2 = xi * xi
    dNw = np.stack(
        [
            (-phi - 6.0 * xi + 6.0 * x2) / h,
            (2.0 + phi - 2.0 * (4.0 + phi) * xi + 6.0 * x2) / 2.0,
            (phi + 6.0 * xi - 6.0 * x2) / h,
            (-phi + 2.0 * (phi - 2.0) * xi + 6.0 * x2) / 2.0,
        ],
        axis=-1,
    )
    dNt = np.stack(
        [
            (12.0 * xi - 6.0) / (h * h),
            (6.0 * xi - 4.0 - phi) / h,
            (6.0 - 12.0 * xi) / (h * h),
            (6.0 * xi - 2.0 + phi) / h,
        ],
        axis=-1,
    )
    return dNw / d, dNt / d


def iie_unit_matrices(length: float, phi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closed-form unit matrices of the IIE of length ``h`` [m] and shear parameter ``Phi``.

    Returns
    -------
    NwNw : ndarray (4, 4)
        ``∫ N_wᵀN_w dx`` [m]; times m: translational mass, times k_f or c_f: foundation::

            h / (210 (1+Phi)^2) *
            [[70P2+147P+78,      (35P2+77P+44) h/4,  35P2+63P+27,        -(35P2+63P+26) h/4],
             [ .,                (7P2+14P+8) h²/4,   (35P2+63P+26) h/4,  -(7P2+14P+6) h²/4],
             [ .,                 .,                 70P2+147P+78,       -(35P2+77P+44) h/4],
             [ .,                 .,                  .,                  (7P2+14P+8) h²/4]]

    NtNt : ndarray (4, 4)
        ``∫ N_thᵀN_th dx`` [1/m]; times rho I: rotary mass::

            1 / (30 (1+Phi)^2 h) *
            [[36,  -(15P-3) h,        -36,        -(15P-3) h],
             [ .,  (10P2+5P+4) h²,   (15P-3) h,  (5P2-5P-1) h²],
             [ .,   .,                36,         (15P-3) h],
             [ .,   .,                 .,         (10P2+5P+4) h²]]

    Kunit : ndarray (4, 4)
        Stiffness per EI [1/m^3], ``∫ (N_th'ᵀN_th' + (kGA/EI)(N_w' - N_th)ᵀ(N_w' - N_th)) dx``::

            1 / (h³ (1+Phi)) *
            [[12, 6h, -12, 6h], [6h, (4+P)h², -6h, (2-P)h²],
             [-12, -6h, 12, -6h], [6h, (2-P)h², -6h, (4+P)h²]]

    (P = Phi, P2 = Phi^2; Friedman & Kosmatka 1993, eqs. 21-23.)
    """
    h, p = float(length), float(phi)
    p2 = p * p
    a, b, c = 70 * p2 + 147 * p + 78, (35 * p2 + 77 * p + 44) * h / 4, 35 * p2 + 63 * p + 27
    e, g = (35 * p2 + 63 * p + 26) * h / 4, (7 * p2 + 14 * p + 8) * h * h / 4
    r = (7 * p2 + 14 * p + 6) * h * h / 4
    NwNw = (
        h
        / (210.0 * (1 + p) ** 2)
        * np.array([[a, b, c, -e], [b, g, e, -r], [c, e, a, -b], [-e, -r, -b, g]])
    )
    s, t, v = (15 * p - 3) * h, (10 * p2 + 5 * p + 4) * h * h, (5 * p2 - 5 * p - 1) * h * h
    NtNt = (
        1.0
        / (30.0 * (1 + p) ** 2 * h)
        * np.array([[36, -s, -36, -s], [-s, t, s, v], [-36, s, 36, s], [-s, v, s, t]])
    )
    Kunit = (
        1.0
        / (h**3 * (1 + p))
        * np.array(
            [
                [12, 6 * h, -12, 6 * h],
                [6 * h, (4 + p) * h * h, -6 * h, (2 - p) * h * h],
                [-12, -6 * h, 12, -6 * h],
                [6 * h, (2 - p) * h * h, -6 * h, (4 + p) * h * h],
            ]
        )
    )
    return NwNw, NtNt, Kunit


MASS_KINDS = ("consistent", "averaged")


def element_matrices(
    rail: TimoshenkoRail, length: float, mass: str = "consistent"
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass [kg], stiffness [N/m] and foundation unit matrix ``∫N_wᵀN_w`` [m] of one IIE.

    ``K = EI Kunit`` (bending and shear); a Kelvin foundation adds ``k_f NwNw`` to K and
    ``c_f NwNw`` to the damping. ``mass``:

    * ``"consistent"`` (the model's definition): ``M = m ∫N_wᵀN_w + rhoI ∫N_thᵀN_th``;
    * ``"averaged"``: the mean of the consistent and the lumped mass
      ``diag(m h/2, rhoI h/2, m h/2, rhoI h/2)``. Consistent mass over-estimates, lumped mass
      under-estimates the frequencies of shear-dominated elements (large Phi: nearly linear
      fields) by about the same amount, and the mean cancels the leading error (the
      classic higher-order mass of linear elements; Marfurt 1984, Geophysics 49(5)). Offered
      for study: see docs/timoshenko.md for what it buys.
    """
    if mass not in MASS_KINDS:
        raise ValueError(f"mass = {mass!r}: must be one of {MASS_KINDS}")
    NwNw, NtNt, Ku = iie_unit_matrices(length, shear_parameter(rail, length))
    M = rail.mass_per_length * NwNw + rail.rotary_inertia * NtNt
    if mass == "averaged":
        h = float(length)
        lumped = np.diag([rail.mass_per_length, rail.rotary_inertia] * 2) * (h / 2)
        M = 0.5 * (M + lumped)
    return M, rail.bending_stiffness * Ku, NwNw


def assemble(
    offsets: np.ndarray,
    rail: TimoshenkoRail,
    foundation_stiffness: float = 0.0,
    foundation_damping: float = 0.0,
    mass: str = "consistent",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Banded upper-form ``M, C, K`` (shape (4, 2 n_nodes)) of the rail on a Kelvin layer.

    Storage as :func:`hsrdyna.physics.track.assemble`: ``ab[3 + i - j, j] = A[i, j]`` for ``i <= j``
    (the form of :func:`scipy.linalg.solveh_banded`); free ends.

    Parameters
    ----------
    offsets : ndarray (n_nodes,)
        Node positions [m], strictly increasing.
    rail : TimoshenkoRail
    foundation_stiffness, foundation_damping : float
        k_f [N/m^2], c_f [N s/m^2] per unit length (0 for a rail on discrete supports).
    mass : str
        ``"consistent"`` or ``"averaged"`` (:func:`element_matrices`).
    """
    foundation_stiffness = _nonnegative("foundation_stiffness", foundation_stiffness)
    foundation_damping = _nonnegative("foundation_damping", foundation_damping)
    lengths = np.diff(np.asarray(offsets, dtype=float))
    if lengths.size == 0 or np.any(lengths <= 0):
        raise ValueError("offsets: need at least two strictly increasing node positions")
    n = 2 * (lengths.size + 1)
    M = np.zeros((BANDWIDTH + 1, n))
    C = np.zeros_like(M)
    K = np.zeros_like(M)
    unique, which = np.unique(np.round(lengths, 12), return_inverse=True)
    mats = [element_matrices(rail, float(L), mass) for L in unique]
    Me = np.array([m[0] for m in mats])[which]
    Ke = np.array([m[1] for m in mats])[which]
    He = np.array([m[2] for m in mats])[which]
    first = 2 * np.arange(lengths.size)
    for a in range(4):
        for b in range(a, 4):
            rows, cols = first + a, first + b
            band = BANDWIDTH + rows - cols
            np.add.at(M, (band, cols), Me[:, a, b])
            np.add.at(C, (band, cols), foundation_damping * He[:, a, b])
            np.add.at(K, (band, cols), Ke[:, a, b] + foundation_stiffness * He[:, a, b])
    return M, C, K


def _locate(nodes: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    h = nodes[e + 1] - nodes[e]
    return e, h, (x - nodes[e]) / h


def interpolation_vector(
    nodes: np.ndarray, x: float, rail: TimoshenkoRail
) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Global DOFs and IIE weights ``N_w`` that evaluate the deflection at ``x`` [m].

    ``w(x) = weights @ u[dofs]``; the same weights spread a point force onto the nodes.

    Returns
    -------
    dofs : ndarray (4,) int
    weights : ndarray (4,)
    h : float
        Length of the element containing x [m].
    xi : float
        Local coordinate of x in it [-] (for :func:`in_element_compliance`).

    Raises
    ------
    ValueError
        If x lies outside the mesh.
    """
    nodes = np.asarray(nodes, dtype=float)
    if not nodes[0] <= x <= nodes[-1]:
        raise ValueError(f"x = {x} m is outside the mesh [{nodes[0]}, {nodes[-1]}] m")
    e, h, xi = _locate(nodes, np.array([float(x)]))
    Nw, _ = iie_shape(xi[0], h[0], shear_parameter(rail, h[0]))
    return 2 * int(e[0]) + np.arange(4), Nw, float(h[0]), float(xi[0])


def rail_deflection_at(
    nodes: np.ndarray, u: np.ndarray, x: np.ndarray, rail: TimoshenkoRail
) -> tuple[np.ndarray, np.ndarray]:
    """Deflection [m] and cross-section rotation [rad] at ``x`` [m] by the IIE shape functions.

    ``u`` holds the nodal ``(w, theta)`` per node; NaN outside the mesh.
    """
    nodes = np.asarray(nodes, dtype=float)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    e, h, xi = _locate(nodes, x)
    phi = 12.0 * rail.bending_stiffness / (rail.shear_stiffness * h * h)
    Nw, Nt = iie_shape(xi, h, phi)
    dofs = 2 * e[:, None] + np.arange(4)
    inside = (x >= nodes[0]) & (x <= nodes[-1])
    w = np.where(inside, np.einsum("pk,pk->p", Nw, u[dofs]), np.nan)
    t = np.where(inside, np.einsum("pk,pk->p", Nt, u[dofs]), np.nan)
    return w, t


# --------------------------------------------------------------------------------------------
# Closed forms of the continuous beam
def simply_supported_frequencies(
    span: float, rail: TimoshenkoRail, mode: int = 1
) -> tuple[float, float]:
    """The two natural frequencies [Hz] of mode ``n`` of a simply supported Timoshenko span.

    With ``k = n pi / s`` the mode ``w = sin kx``, ``theta = cos kx`` satisfies the end
    conditions exactly, and the frequency equation is the quadratic in ``omega^2`` (Han,
    Benaroya & Wei 1999, J. Sound Vib. 225(5), 935-988, eq. for the hinged-hinged beam)::

        m rhoI omega^4 - (m (EI k^2 + kGA) + rhoI kGA k^2) omega^2 + kGA EI k^4 = 0

    Returns
    -------
    (f_bending, f_shear) : the lower (flexural) and the upper (shear) root [Hz].
    """
    s = _positive("span", span)
    if int(mode) != mode or mode < 1:
        raise ValueError(f"mode = {mode!r}: must be a positive integer")
    w1, w2 = dispersion_frequencies(np.array([mode * np.pi / s]), rail, 0.0)
    return float(w1[0] / (2 * np.pi)), float(w2[0] / (2 * np.pi))


def pinned_pinned_frequency(spacing: float, rail: TimoshenkoRail) -> float:
    """Pinned-pinned frequency [Hz] of a Timoshenko rail on rigid supports ``s`` [m] apart.

    The first flexural mode of a simply supported span of length s (the rail's wave of
    wavelength 2 s with nodes at the supports, which needs no support reaction).
    """
    return simply_supported_frequencies(spacing, rail, 1)[0]


def euler_bernoulli_pinned_pinned_frequency(spacing: float, rail: TimoshenkoRail) -> float:
    """``(pi / (2 s^2)) sqrt(EI / m)`` [Hz], the Euler-Bernoulli pinned-pinned frequency."""
    s = _positive("spacing", spacing)
    return float(np.pi / (2 * s * s) * np.sqrt(rail.bending_stiffness / rail.mass_per_length))


def dispersion_frequencies(
    wavenumber: np.ndarray | float, rail: TimoshenkoRail, foundation_stiffness: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Free waves of the infinite Timoshenko beam on a Winkler foundation: omega [rad/s].

    For each real wavenumber k [rad/m] the two roots of
    ``(kGA k^2 + k_f - m omega^2)(EI k^2 + kGA - rhoI omega^2) = (kGA k)^2``, i.e.
    ``m rhoI W^2 - B W + C = 0`` in ``W = omega^2`` with ``B = m (EI k^2 + kGA) + rhoI (kGA k^2
    + k_f)`` and ``C = kGA EI k^4 + k_f EI k^2 + k_f kGA``.

    Returns
    -------
    omega_bending, omega_shear : ndarray
        The flexural branch (``sqrt(k_f/m)`` at k = 0) and the shear branch (cut-on
        ``sqrt(kGA/rhoI)`` for k_f = 0).
    """
    k = np.asarray(wavenumber, dtype=float)
    kf = _nonnegative("foundation_stiffness", foundation_stiffness)
    EI, a, m, rI = (
        rail.bending_stiffness,
        rail.shear_stiffness,
        rail.mass_per_length,
        (rail.rotary_inertia),
    )
    k2 = k * k
    B = m * (EI * k2 + a) + rI * (a * k2 + kf)
    C = a * EI * k2 * k2 + kf * EI * k2 + kf * a
    disc = np.sqrt(np.maximum(B * B - 4 * m * rI * C, 0.0))
    W2 = (B + disc) / (2 * m * rI)
    W1 = C / (m * rI * W2)  # the small root without cancellation
    return np.sqrt(W1), np.sqrt(W2)


def bending_wavenumber(
    frequency: np.ndarray | float, rail: TimoshenkoRail, foundation_stiffness: float = 0.0
) -> np.ndarray:
    """Real wavenumber [rad/m] of the propagating flexural wave at ``frequency`` [Hz].

    The positive root ``k^2`` of ``kGA EI k^4 + (EI (k_f - m w^2) - kGA rhoI w^2) k^2
    + (k_f - m w^2)(kGA - rhoI w^2) = 0``; NaN where no flexural wave propagates (below
    ``sqrt(k_f/m)``, where the roots ``k^2`` are complex). Above the shear cut-on
    ``sqrt(kGA/rhoI)`` (5.1 kHz for UIC60) a second wave propagates; the larger root, the
    flexural one, is returned. The bending wavelength is ``2 pi / k``.
    """
    om = 2 * np.pi * np.asarray(frequency, dtype=float)
    foundation_stiffness = _nonnegative("foundation_stiffness", foundation_stiffness)
    EI, a, m, rI = (
        rail.bending_stiffness,
        rail.shear_stiffness,
        rail.mass_per_length,
        (rail.rotary_inertia),
    )
    kt = foundation_stiffness - m * om * om
    b = EI * kt - a * rI * om * om
    c = kt * (a - rI * om * om)
    d2 = b * b - 4 * a * EI * c
    disc = np.sqrt(np.maximum(d2, 0.0))
    q = -0.5 * (b + np.where(b >= 0, disc, -disc))  # the two roots without cancellation
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.maximum(q / (a * EI), np.where(q != 0, c / q, -np.inf))
        return np.where((r > 0) & (d2 >= 0), np.sqrt(np.abs(r)), np.nan)


def timoshenko_dynamic_stiffness(
    k: np.ndarray | complex, omega: np.ndarray | complex, rail: TimoshenkoRail
) -> np.ndarray | complex:
    """Wavenumber-domain dynamic stiffness of the free Timoshenko rail [N/m^2].

    The distributed load per unit deflection, ``Q(k, omega) = D W``, for ``w, theta`` varying
    as ``exp(i (k x - omega t))`` (or ``exp(i (omega t - k x))``: only k^2, omega^2 enter)::

        D = kGA k^2 (EI k^2 - rhoI omega^2) / (EI k^2 + kGA - rhoI omega^2) - m omega^2

    after eliminating ``theta`` from the rotation equation. The Euler-Bernoulli limit
    (kGA -> inf, rhoI -> 0) is ``EI k^4 - m omega^2``. A foundation adds ``k_f + i omega c_f``
    (in the sign convention of the caller); complex k or omega are allowed (damping, the
    convected frequency ``Omega - V k`` of a moving load).
    """
    k2 = np.asarray(k) ** 2
    w2 = np.asarray(omega) ** 2
    EI, a, m, rI = (
        rail.bending_stiffness,
        rail.shear_stiffness,
        rail.mass_per_length,
        (rail.rotary_inertia),
    )
    bend = EI * k2 - rI * w2
    out = a * k2 * bend / (bend + a) - m * w2 + 0j
    return out if np.ndim(out) else complex(out)


def point_load_receptance(
    x: np.ndarray | float,
    frequency: float,
    rail: TimoshenkoRail,
    foundation_stiffness: float,
    foundation_damping: float = 0.0,
) -> np.ndarray:
    """Receptance [m/N] of the infinite Timoshenko beam on a Kelvin foundation.

    Deflection at distance ``x`` [m] from a harmonic point force ``P exp(i omega t)``, per unit
    force, **down per down** (positive real part for a static load: ``w = -alpha P`` for a
    downward force P). Residues of ``alpha(x) = (1/2pi) ∫ N(k) e^{ikx} / Q(k) dk``::

        N = EI k^2 + kGA - rhoI w^2
        Q = kGA EI k^4 + (EI Kt - kGA rhoI w^2) k^2 + Kt (kGA - rhoI w^2),
        Kt = k_f + i w c_f - m w^2
        alpha(x) = i sum_{Im k_j > 0} N(k_j) exp(i k_j |x|) / Q'(k_j)

    The roots ``k_j`` must lie off the real axis: a static load (``frequency = 0``) needs
    ``k_f > 0``, a harmonic one above ``sqrt(k_f/m)`` needs ``c_f > 0``.
    """
    kf = _nonnegative("foundation_stiffness", foundation_stiffness)
    cf = _nonnegative("foundation_damping", foundation_damping)
    om = 2 * np.pi * float(frequency)
    if kf == 0 and om == 0:
        raise ValueError("a static load needs foundation_stiffness > 0")
    EI, a, m, rI = (
        rail.bending_stiffness,
        rail.shear_stiffness,
        rail.mass_per_length,
        (rail.rotary_inertia),
    )
    Kt = kf + 1j * om * cf - m * om * om
    c4, c2, c0 = a * EI, EI * Kt - a * rI * om * om, Kt * (a - rI * om * om)
    disc = np.sqrt(c2 * c2 - 4 * c4 * c0 + 0j)
    roots = []
    for r in ((-c2 + disc) / (2 * c4), (-c2 - disc) / (2 * c4)):
        kr = np.sqrt(r + 0j)
        if abs(kr.imag) < 1e-12 * abs(kr):
            raise ValueError(
                f"frequency = {frequency} Hz: a wave propagates undamped; give "
                "foundation_damping > 0"
            )
        roots.append(kr if kr.imag > 0 else -kr)
    xa = np.abs(np.asarray(x, dtype=float))
    out = np.zeros(xa.shape, dtype=complex)
    for kj in roots:
        N = EI * kj * kj + a - rI * om * om
        dQ = 4 * c4 * kj**3 + 2 * c2 * kj
        out = out + 1j * N * np.exp(1j * kj * xa) / dQ
    return out


def in_element_compliance(rail: TimoshenkoRail, h: float, xi: float) -> float:
    """Compliance [m/N] of a Timoshenko element clamped at its nodes under a point load at xi.

    The deflection under a point force at ``xi`` (local coordinate in [0, 1]) of a Timoshenko
    beam of length h [m] with ``w = theta = 0`` at both ends, per unit force::

        c = h^3 p^3 / (3 EI) + h p / (kGA) + h p^2 (1 - 4 p) / (kGA (1 + Phi)),  p = xi (1 - xi)

    (bending + shear + the coupling of shear into the clamped ends' moments; exact). The IIE
    shape functions are exact homogeneous solutions, so on a beam without foundation the
    nodal values under the consistent load ``N_wᵀP`` are exact and the interpolated
    deflection under the load misses exactly ``c P``: the contact point's rail flexibility is
    ``N_w A^-1 N_wᵀ + c``. Zero at the nodes; maximum at mid-element.
    """
    hh = _positive("element length h", h)
    x = float(xi)
    if not (math.isfinite(x) and 0.0 <= x <= 1.0):
        raise ValueError(f"xi = {xi!r}: must be in [0, 1]")
    p = x * (1.0 - x)
    EI, a = rail.bending_stiffness, rail.shear_stiffness
    phi = 12.0 * EI / (a * hh * hh)
    return hh**3 * p**3 / (3 * EI) + hh * p / a + hh * p * p * (1 - 4 * p) / (a * (1 + phi))


# --------------------------------------------------------------------------------------------
# Mesh references (used by the tests and the figures)
def bloch_frequencies(
    mu: np.ndarray,
    h: float,
    rail: TimoshenkoRail,
    foundation_stiffness: float = 0.0,
    mass: str = "consistent",
) -> np.ndarray:
    """Free waves of an infinite uniform IIE mesh: omega [rad/s], shape (len(mu), 2).

    Bloch waves ``q_{j+1} = exp(i mu) q_j`` (``mu = k h`` in [0, pi]); the 2x2 Hermitian
    eigenproblem ``(K11 + K22 + K12 e^{i mu} + K21 e^{-i mu}) q = omega^2 (same with M) q``.
    """
    M, K, H = element_matrices(rail, h, mass)
    K = K + foundation_stiffness * H
    mu = np.atleast_1d(np.asarray(mu, dtype=float))
    out = np.empty((mu.size, 2))
    for i, m_ in enumerate(mu):
        z = np.exp(1j * m_)
        Kr = K[:2, :2] + K[2:, 2:] + K[:2, 2:] * z + K[2:, :2] / z
        Mr = M[:2, :2] + M[2:, 2:] + M[:2, 2:] * z + M[2:, :2] / z
        w2 = np.linalg.eigvals(np.linalg.solve(Mr, Kr)).real
        out[i] = np.sqrt(np.sort(np.abs(w2)))
    return out


def harmonic_point_receptance(
    offsets: np.ndarray,
    rail: TimoshenkoRail,
    x: float,
    frequency: float,
    foundation_stiffness: float,
    foundation_damping: float = 0.0,
    correct: bool = False,
    mass: str = "consistent",
) -> complex:
    """FE point receptance [m/N] (down per down) at ``x`` of the mesh on a Kelvin foundation.

    Solves ``(K + i omega C - omega^2 M) u = N_wᵀ`` and returns ``N_w u``; with ``correct``
    plus :func:`in_element_compliance` at x (the static in-element correction).
    """
    nodes = np.asarray(offsets, dtype=float)
    M, C, K = assemble(nodes, rail, foundation_stiffness, foundation_damping, mass)
    om = 2 * np.pi * float(frequency)
    upper = K - om * om * M + 1j * om * C
    bw, n = BANDWIDTH, upper.shape[1]
    ab = np.zeros((2 * bw + 1, n), dtype=complex)
    ab[: bw + 1] = upper
    for k in range(1, bw + 1):
        ab[bw + k, : n - k] = upper[bw - k, k:]
    dofs, Nw, h, xi = interpolation_vector(nodes, x, rail)
    F = np.zeros(n, dtype=complex)
    F[dofs] = Nw
    u = solve_banded((bw, bw), ab, F)
    out = complex(Nw @ u[dofs])
    if correct:
        out += in_element_compliance(rail, h, xi)
    return out
