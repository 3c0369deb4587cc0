"""Surface flexibility of a layered soil in the wavenumber domain (direct stiffness method).

For a unit vertical point load on the surface (positive down) the vertical surface displacement
(positive down) in the 2-D horizontal wavenumber domain depends on the radial wavenumber
``k = |k_vec|`` only; the space-domain Green's function is its Hankel transform

    H(r, omega) = 1/(2 pi) int_0^inf  Hhat(k, omega) J0(k r) k dk.

With this normalisation the static homogeneous half-space gives ``Hhat = (1 - nu)/(mu k)``
(Boussinesq). ``Hhat(k, omega)`` is also the plane-strain response ``u_z`` to a surface
pressure ``exp(-i k x)`` (the P-SV problem of Kausel & Roesset 1981).

Method: the exact P-SV layer stiffness matrices (4x4 per layer, 2x2 for the half-space) of the
direct stiffness method, condensed from the bottom to the surface, vectorised over (k, omega).
Every layer's wave field is written with exponentials that decay away from the face they are
referred to (down-going waves referred to the top, up-going ones to the bottom), so only
``exp(-nu h)`` with ``Re nu >= 0`` occurs: no overflow for thick layers or large ``k``.
"""

from __future__ import annotations

import cmath
from typing import Any

import numpy as np

from hsrdyna.soil.layers import Layer, Soil

__all__ = ["surface_flexibility", "STATIC_OFFSET"]

#: At ``omega -> 0`` the P and SV solutions of a layer coincide (``nu_p = nu_s = k``). The
#: frequency used inside each layer's stiffness matrix is floored at ``omega^2 >= STATIC_OFFSET
#: (k C_s)^2`` of that layer (the moduli keep the value of the true ``omega``: real at 0), which
#: changes ``Hhat`` by a relative ``O(STATIC_OFFSET)`` and costs ``O(1/STATIC_OFFSET)`` in
#: round-off: both ~1e-7..1e-9 (measured in tests/test_soil_flexibility.py).
STATIC_OFFSET = 1.0e-7


def _moduli(layer: Layer, damped: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(mu*, (lambda+2mu)*) for omega >= 0 (``damped`` True where omega > 0)."""
    f = 1.0 + 2j * layer.damping_ratio * damped
    return (
        layer.density * layer.shear_wave_speed**2 * f,
        layer.density * layer.compression_wave_speed**2 * f,
    )


def _waves(
    layer: Layer, k: np.ndarray, w2: np.ndarray, damped: np.ndarray
) -> tuple[np.ndarray, ...]:
    """Vertical wavenumbers and moduli of one layer: nu_p, nu_s, mu, lambda, M."""
    mu, m = _moduli(layer, damped)
    k2 = k * k
    # static degeneracy (nu_p = nu_s = k): floor omega^2 at STATIC_OFFSET (k C_s)^2 in this layer
    w2 = np.maximum(w2, STATIC_OFFSET * layer.shear_wave_speed**2 * k2)
    nu_p = np.sqrt(k2 - layer.density * w2 / m + 0j)
    nu_s = np.sqrt(k2 - layer.density * w2 / mu + 0j)
    # principal branch: Re >= 0 (outgoing / decaying with depth for exp(+i omega t))
    return nu_p, nu_s, mu, m - 2.0 * mu, m


def _basis(
    k: np.ndarray,
    nu_p: np.ndarray,
    nu_s: np.ndarray,
    mu: np.ndarray,
    lam: np.ndarray,
    m: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Displacements (Ux, Uz) and stresses (s_xz, s_zz) of the 4 waves at their reference face.

    Waves (last axis): P down, SV down, P up, SV up; each ``exp(-nu |z - z_ref|)``.
    Returns arrays of shape (S, 2, 4): ``U[:, 0] = Ux, U[:, 1] = Uz``, ``S[:, 0] = s_xz,
    S[:, 1] = s_zz``. Horizontal dependence ``exp(-i k x)``.
    """
    ik = 1j * k
    ux = np.stack([-ik, nu_s, -ik, -nu_s], axis=-1)
    uz = np.stack([-nu_p, -ik, nu_p, -ik], axis=-1)
    d = np.stack([-nu_p, -nu_s, nu_p, nu_s], axis=-1)  # d/dz of the exponential factor
    lam_ = lam[..., None]
    m_ = m[..., None]
    mu_ = mu[..., None]
    sxz = mu_ * (d * ux - ik[..., None] * uz)
    szz = -ik[..., None] * lam_ * ux + m_ * d * uz
    return np.stack([ux, uz], axis=-2), np.stack([sxz, szz], axis=-2)


def _inv2(a: np.ndarray) -> np.ndarray:
    """Inverse of a stack of 2x2 matrices (..., 2, 2)."""
    det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    out = np.empty_like(a)
    out[..., 0, 0] = a[..., 1, 1] / det
    out[..., 1, 1] = a[..., 0, 0] / det
    out[..., 0, 1] = -a[..., 0, 1] / det
    out[..., 1, 0] = -a[..., 1, 0] / det
    return out


def _halfspace_stiffness(layer: Layer, k, w2, damped) -> np.ndarray:
    nu_p, nu_s, mu, lam, m = _waves(layer, k, w2, damped)
    u, s = _basis(k, nu_p, nu_s, mu, lam, m)
    dmat = u[..., :2]  # down-going P and SV at the top face
    tmat = -s[..., :2]  # traction applied on the top face (outward normal -z)
    return tmat @ _inv2(dmat)


def _layer_stiffness(layer: Layer, k, w2, damped) -> np.ndarray:
    nu_p, nu_s, mu, lam, m = _waves(layer, k, w2, damped)
    u, s = _basis(k, nu_p, nu_s, mu, lam, m)
    h = float(layer.thickness)  # type: ignore[arg-type]
    e_p = np.exp(-nu_p * h)
    e_s = np.exp(-nu_s * h)
    one = np.ones_like(e_p)
    top = np.stack([one, one, e_p, e_s], axis=-1)[..., None, :]
    bot = np.stack([e_p, e_s, one, one], axis=-1)[..., None, :]
    dmat = np.concatenate([u * top, u * bot], axis=-2)  # rows Ux0, Uz0, Uxh, Uzh
    tmat = np.concatenate([-s * top, s * bot], axis=-2)  # forces on the layer's faces
    # K = T D^-1  <=>  K^T = solve(D^T, T^T)
    return np.swapaxes(
        np.linalg.solve(np.swapaxes(dmat, -1, -2), np.swapaxes(tmat, -1, -2)), -1, -2
    )


def _surface_stiffness(soil: Soil, k, w2, damped) -> np.ndarray:
    kb = _halfspace_stiffness(soil.layers[-1], k, w2, damped)
    for layer in reversed(soil.layers[:-1]):
        kl = _layer_stiffness(layer, k, w2, damped)
        a = kl[..., :2, :2]
        b = kl[..., :2, 2:]
        c = kl[..., 2:, :2]
        d = kl[..., 2:, 2:] + kb
        kb = a - b @ _inv2(d) @ c
    return kb


_NUMBA_MIN_POINTS = 4096
_kernel_cache: list = []


def _right_solve_py(dmat, tmat, kl):  # pragma: no cover - compiled
    # K = T D^-1 as the solution of D^T K^T = T^T (Gaussian elimination with partial
    # pivoting on D^T, as LAPACK's solve in the numpy path: backward stable for K)
    a = dmat.T.copy()
    b = tmat.T.copy()
    n = 4
    for c in range(n):
        p = c
        best = abs(a[c, c])
        for r in range(c + 1, n):
            if abs(a[r, c]) > best:
                best = abs(a[r, c])
                p = r
        if p != c:
            for j in range(n):
                a[c, j], a[p, j] = a[p, j], a[c, j]
                b[c, j], b[p, j] = b[p, j], b[c, j]
        for r in range(c + 1, n):
            fct = a[r, c] / a[c, c]
            if fct != 0:
                for j in range(c, n):
                    a[r, j] -= fct * a[c, j]
                for j in range(n):
                    b[r, j] -= fct * b[c, j]
    for c in range(n - 1, -1, -1):
        for j in range(n):
            acc = b[c, j]
            for q in range(c + 1, n):
                acc -= a[c, q] * b[q, j]
            b[c, j] = acc / a[c, c]
    for r in range(n):
        for j in range(n):
            kl[r, j] = b[j, r]


def _kernel_py(k, w2, damped, thick, cs, cp, rho, beta, eps, out):  # pragma: no cover
    nl = cs.size
    ux = np.empty(4, np.complex128)
    uz = np.empty(4, np.complex128)
    sxz = np.empty(4, np.complex128)
    szz = np.empty(4, np.complex128)
    dmat = np.empty((4, 4), np.complex128)
    tmat = np.empty((4, 4), np.complex128)
    kl = np.empty((4, 4), np.complex128)
    kb = np.empty((2, 2), np.complex128)
    for i in range(k.size):
        kk = k[i]
        ik = 1j * kk
        for layer in range(nl - 1, -1, -1):
            f = 1.0 + 2j * beta[layer] * (1.0 if damped[i] else 0.0)
            mu = rho[layer] * cs[layer] ** 2 * f
            m = rho[layer] * cp[layer] ** 2 * f
            lam = m - 2.0 * mu
            ww = max(w2[i], eps * cs[layer] ** 2 * kk * kk)
            nu_p = cmath.sqrt(kk * kk - rho[layer] * ww / m)
            nu_s = cmath.sqrt(kk * kk - rho[layer] * ww / mu)
            if nu_p.real < 0:
                nu_p = -nu_p
            if nu_s.real < 0:
                nu_s = -nu_s
            ux[0], ux[1], ux[2], ux[3] = -ik, nu_s, -ik, -nu_s
            uz[0], uz[1], uz[2], uz[3] = -nu_p, -ik, nu_p, -ik
            ds = (-nu_p, -nu_s, nu_p, nu_s)
            for q in range(4):
                sxz[q] = mu * (ds[q] * ux[q] - ik * uz[q])
                szz[q] = -ik * lam * ux[q] + m * ds[q] * uz[q]
            if layer == nl - 1:
                # half-space: K = -S_d U_d^-1 (down-going P, SV)
                det = ux[0] * uz[1] - ux[1] * uz[0]
                i00 = uz[1] / det
                i01 = -ux[1] / det
                i10 = -uz[0] / det
                i11 = ux[0] / det
                kb[0, 0] = -(sxz[0] * i00 + sxz[1] * i10)
                kb[0, 1] = -(sxz[0] * i01 + sxz[1] * i11)
                kb[1, 0] = -(szz[0] * i00 + szz[1] * i10)
                kb[1, 1] = -(szz[0] * i01 + szz[1] * i11)
                continue
            h = thick[layer]
            e_p = cmath.exp(-nu_p * h)
            e_s = cmath.exp(-nu_s * h)
            top = (1.0 + 0j, 1.0 + 0j, e_p, e_s)
            bot = (e_p, e_s, 1.0 + 0j, 1.0 + 0j)
            for q in range(4):
                dmat[0, q] = ux[q] * top[q]
                dmat[1, q] = uz[q] * top[q]
                dmat[2, q] = ux[q] * bot[q]
                dmat[3, q] = uz[q] * bot[q]
                tmat[0, q] = -sxz[q] * top[q]
                tmat[1, q] = -szz[q] * top[q]
                tmat[2, q] = sxz[q] * bot[q]
                tmat[3, q] = szz[q] * bot[q]
            _right_solve_jit(dmat, tmat, kl)
            # condense: K_top = A - B (D + Kb)^-1 C
            d00 = kl[2, 2] + kb[0, 0]
            d01 = kl[2, 3] + kb[0, 1]
            d10 = kl[3, 2] + kb[1, 0]
            d11 = kl[3, 3] + kb[1, 1]
            det = d00 * d11 - d01 * d10
            j00 = d11 / det
            j01 = -d01 / det
            j10 = -d10 / det
            j11 = d00 / det
            for a in range(2):
                x0 = kl[a, 2] * j00 + kl[a, 3] * j10
                x1 = kl[a, 2] * j01 + kl[a, 3] * j11
                for b in range(2):
                    kb[a, b] = kl[a, b] - (x0 * kl[2, b] + x1 * kl[3, b])
        out[i] = kb[0, 0] / (kb[0, 0] * kb[1, 1] - kb[0, 1] * kb[1, 0])


def _numba_kernel():
    """The compiled point-by-point kernel (numba, cached on disk), built on first use."""
    if _kernel_cache:
        return _kernel_cache[0]
    from numba import njit

    global _right_solve_jit
    _right_solve_jit = njit(cache=True)(_right_solve_py)
    kernel = njit(cache=True)(_kernel_py)
    _kernel_cache.append(kernel)
    return kernel


_right_solve_jit = None


def _flexibility_numba(soil: Soil, k: np.ndarray, w2: np.ndarray, damped: np.ndarray) -> np.ndarray:
    layers = soil.layers
    thick = np.array([layer.thickness or 0.0 for layer in layers])
    cs = np.array([layer.shear_wave_speed for layer in layers], dtype=float)
    cp = np.array([layer.compression_wave_speed for layer in layers], dtype=float)
    rho = np.array([layer.density for layer in layers], dtype=float)
    beta = np.array([layer.damping_ratio for layer in layers], dtype=float)
    out = np.empty(k.size, dtype=complex)
    _numba_kernel()(
        np.ascontiguousarray(k),
        np.ascontiguousarray(w2),
        np.ascontiguousarray(damped),
        thick,
        cs,
        cp,
        rho,
        beta,
        STATIC_OFFSET,
        out,
    )
    return out


def surface_flexibility(
    soil: Any, wavenumber: Any, angular_frequency: Any, *, backend: str = "auto"
) -> np.ndarray:
    """Vertical surface flexibility ``Hhat(k, omega)`` [m^3/N] of a layered soil.

    Parameters
    ----------
    soil : Soil or list of dict
        The soil (``soil.layers`` of the config, or a :class:`~hsrdyna.soil.Soil`).
    wavenumber : array_like
        Radial horizontal wavenumber ``k >= 0`` [rad/m].
    angular_frequency : array_like
        ``omega`` [rad/s], any sign; broadcast against ``wavenumber`` (numpy rules).
    backend : {"auto", "numpy", "numba"}
        The same equations vectorised with numpy (4x4 solves batched by LAPACK) or compiled
        point by point with numba (about 10x faster; compiled on first use and cached on
        disk). ``"auto"``: numba from 4096 points on.

    Returns
    -------
    numpy.ndarray of complex
        ``Hhat`` with the broadcast shape: the vertical surface displacement (positive down) in
        the horizontal wavenumber domain per unit vertical point load (positive down), time
        dependence ``exp(+i omega t)``, normalised so that
        ``H(r) = 1/(2 pi) int_0^inf Hhat J0(k r) k dk``. ``Hhat(k, -omega) = conj Hhat(k, omega)``.
        At ``k = 0, omega = 0`` the flexibility is infinite and ``inf`` is returned.

    Raises
    ------
    ValueError
        A wavenumber that is negative or not finite, a frequency that is not finite.
    """
    soil = Soil.from_config(soil)
    k = np.asarray(wavenumber, dtype=float)
    w = np.asarray(angular_frequency, dtype=float)
    if not np.all(np.isfinite(k)) or np.any(k < 0.0):
        bad = k[~(np.isfinite(k) & (k >= 0.0))].ravel()[0]
        raise ValueError(f"wavenumber = {bad!r}: finite values >= 0 [rad/m] are required")
    if not np.all(np.isfinite(w)):
        bad = w[~np.isfinite(w)].ravel()[0]
        raise ValueError(f"angular_frequency = {bad!r}: finite values [rad/s] are required")
    k, w = np.broadcast_arrays(k, w)
    shape = k.shape
    k = k.ravel()
    w = w.ravel()
    aw = np.abs(w)
    w2 = aw * aw
    singular = (w2 == 0.0) & (k == 0.0)  # static 1/k
    w2 = np.where(singular, 1.0, w2)  # placeholder; replaced by inf below
    damped = aw > 0.0
    if backend not in ("auto", "numpy", "numba"):
        raise ValueError(f"backend = {backend!r}: 'auto', 'numpy' or 'numba' is required")
    if backend == "numba" or (backend == "auto" and k.size >= _NUMBA_MIN_POINTS):
        out = _flexibility_numba(soil, k, w2, damped)
    else:
        kk = _surface_stiffness(soil, k, w2, damped)
        out = kk[..., 0, 0] / (kk[..., 0, 0] * kk[..., 1, 1] - kk[..., 0, 1] * kk[..., 1, 0])
    out = np.where(w < 0.0, np.conj(out), out)
    out = np.where(singular, np.inf + 0j, out)
    return out.reshape(shape)
