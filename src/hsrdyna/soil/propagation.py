"""Ground-borne vibration at surface receivers by superposition of point-load responses.

Model (one-way): sources ``j`` are vertical point loads ``F_j(t)`` [N], positive **down**, on
the surface at ``(x_j, 0)``; receivers are surface points ``(x_r, y_r)``, ``y_r ≥ 0``. With
``H(r, f)`` [m/N] the surface Green's function (vertical displacement, positive down, for a
unit downward harmonic load, ``e^{+iωt}``), the receiver velocity, positive **up** like every
displacement in hsrdyna, is

    ``V_r(f) = -iω Σ_j H(r_rj, f) F_j(f)``,  ``r_rj = sqrt((x_r - x_j)² + y_r²)``,

evaluated with real FFTs of the zero-padded forces (:func:`propagate_to_receivers`). This
module does not compute ``H``: it takes either a callable ``green(distance_m, frequency_hz)
-> complex (n_distance, n_frequency)`` evaluated at the exact distances and FFT frequencies,
or a :class:`GreenGrid` on a distance grid and a regular frequency grid from 0 Hz, which is
interpolated (:func:`interpolate_green`).

No wrap-around: the circular convolution of the FFT equals the linear one when the padded
record is longer than the record plus the duration of the longest impulse response. The
record is extended by :func:`record_extension` ``= r_max / c_min + t_decay`` (the slowest wave
from the farthest source, then the decay of the soil's response) and rounded up to a fast FFT
length; the forces are taken as zero after the record. What of the impulse response is still
left beyond the extension is measured and returned (:func:`tail_fraction`).

The table and its interpolation are in :mod:`hsrdyna.soil.green_grid`. Frequencies above the
table's last one are not extrapolated: the response is low-passed by a cosine taper (1 below
``taper · f_max``, 0 at ``f_max``) and the share of the force spectrum above the taper's start is
returned, or, with ``above_table="refuse"``, a record whose Nyquist frequency exceeds the table
is refused.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.fft as sfft
import scipy.sparse as sps

from hsrdyna.soil.green_grid import (
    GreenFunction,
    GreenGrid,
    _slowness,
    _TableInterpolator,
    as_green,
    frequency_weights,
    interpolate_green,
    interpolation_error_estimate,
    lagrange_weights,
    tabulate_green,
)

__all__ = [
    "GreenGrid",
    "ReceiverResponse",
    "tabulate_green",
    "lagrange_weights",
    "frequency_weights",
    "interpolate_green",
    "interpolation_error_estimate",
    "record_extension",
    "as_green",
    "automatic_decay_time",
    "lowpass_taper",
    "tail_fraction",
    "propagate_to_receivers",
]


@dataclass(frozen=True)
class ReceiverResponse:
    """Result of :func:`propagate_to_receivers`.

    Attributes
    ----------
    time_s : ndarray (n_total,)
        Sample times of the extended record [s] (``t0 + n dt``).
    velocity : ndarray (n_total, n_receiver)
        Vertical surface velocity [m/s], positive up.
    n_record : int
        Samples of the given record; the rest is the extension.
    extension_s : float
        By how much the record was extended [s] (the rule rounded up to a fast FFT length).
    required_extension_s : float
        What the rule asked for [s].
    max_distance_m : ndarray (n_receiver,)
        Largest source distance of each receiver [m].
    tail_fraction : ndarray (n_receiver,)
        Share of the energy of the velocity impulse response at each receiver's largest
        distance that arrives after the extension (NaN when not checked).
    lowpass_hz : tuple of float or None
        ``(start, end)`` of the cosine taper applied, or None.
    force_fraction_above_lowpass : float
        Share of the forces' spectral energy above the taper's start (0 without taper).
    interpolation_error : tuple of float
        :func:`interpolation_error_estimate` of the table (distance, frequency); NaN for a
        callable (evaluated exactly).
    """

    time_s: np.ndarray
    velocity: np.ndarray
    n_record: int
    extension_s: float
    required_extension_s: float
    max_distance_m: np.ndarray
    tail_fraction: np.ndarray
    lowpass_hz: tuple[float, float] | None
    force_fraction_above_lowpass: float
    interpolation_error: tuple[float, float]


def record_extension(max_distance_m: float, c_min: float, decay_time_s: float) -> float:
    """How long to extend a record so that no response wraps around [s].

    ``r_max / c_min + t_decay``: the slowest wave from the farthest source reaches the
    receiver after ``r_max / c_min``; the soil's response then dies out in ``t_decay``.

    Parameters
    ----------
    max_distance_m : float
        Largest source-receiver distance [m].
    c_min : float
        Lowest wave speed of the soil [m/s].
    decay_time_s : float
        Decay time of the soil's response after the slowest arrival [s], ``≥ 0``.
    """
    if not (np.isfinite(max_distance_m) and max_distance_m >= 0):
        raise ValueError(f"max_distance_m must be finite and >= 0 [m], got {max_distance_m!r}")
    if not (np.isfinite(c_min) and c_min > 0):
        raise ValueError(f"c_min must be finite and > 0 [m/s], got {c_min!r}")
    if not (np.isfinite(decay_time_s) and decay_time_s >= 0):
        raise ValueError(f"decay_time_s must be finite and >= 0 [s], got {decay_time_s!r}")
    return float(max_distance_m) / float(c_min) + float(decay_time_s)


def lowpass_taper(frequency_hz: np.ndarray, start_hz: float, end_hz: float) -> np.ndarray:
    """Cosine taper: 1 below ``start_hz``, ``cos²`` down to 0 at ``end_hz``, 0 above."""
    f = np.asarray(frequency_hz, dtype=float)
    s = np.clip((f - start_hz) / max(end_hz - start_hz, 1e-300), 0.0, 1.0)
    return np.cos(0.5 * np.pi * s) ** 2


def _green_on_grid(
    green: GreenGrid | GreenFunction, r: np.ndarray, f: np.ndarray, interp: object | None
) -> np.ndarray:
    """H at distances r (n_u,) on the FFT frequencies f (n_f,) -> (n_f, n_u)."""
    if isinstance(green, GreenGrid):
        return interp(r)
    h = np.asarray(green(r, f), dtype=complex)
    if h.shape != (r.size, f.size):
        raise ValueError(
            f"green(distance_m, frequency_hz) must return shape {(r.size, f.size)}, got {h.shape}"
        )
    if not np.all(np.isfinite(h)):
        raise ValueError("green(distance_m, frequency_hz) returned NaN or infinite values")
    return h.T


def _band(
    green: GreenGrid | GreenFunction,
    f_max_hz: float | None,
    taper: float,
    nyq: float,
    above_table: str,
) -> tuple[float | None, float | None]:
    """(taper start, taper end) or (None, None) when no low-pass is needed."""
    f_top = green.f_max if isinstance(green, GreenGrid) else f_max_hz
    if f_top is None or f_top >= nyq:
        return None, None
    if above_table == "refuse":
        raise ValueError(
            f"the record's Nyquist frequency {nyq} Hz exceeds the Green's function's last "
            f"frequency {f_top} Hz (above_table='refuse'); resample the forces or allow "
            f"above_table='lowpass'"
        )
    if not 0 < taper < 1:
        raise ValueError(f"taper must lie in (0, 1), got {taper!r}")
    return taper * f_top, f_top


def tail_fraction(
    green: GreenGrid | GreenFunction,
    distance_m: float,
    dt: float,
    extension_s: float,
    lowpass_hz: tuple[float, float] | None = None,
    phase_speed_m_s: float | np.ndarray | None = None,
) -> float:
    """Share of the velocity impulse response's energy that arrives after ``extension_s``.

    The impulse response ``irfft(iω H(r, f))`` at ``r = distance_m`` on a record of
    ``8 × extension_s``; the energy in ``[extension_s, 4 extension_s]`` over that in
    ``[0, 4 extension_s]`` (the last half of the periodic record holds what a non-causal
    damping law puts before ``t = 0`` and is left out). A table is interpolated as by
    :func:`interpolate_green` with ``phase_speed_m_s``.
    """
    n = sfft.next_fast_len(max(int(np.ceil(8 * extension_s / dt)), 64), real=True)
    f = sfft.rfftfreq(n, dt)
    keep = f <= (lowpass_hz[1] if lowpass_hz else np.inf)
    if isinstance(green, GreenGrid):
        keep &= f <= green.f_max
    interp = (
        _TableInterpolator(green, f[keep], _slowness(green, phase_speed_m_s))
        if isinstance(green, GreenGrid)
        else None
    )
    spec = np.zeros(f.size, dtype=complex)
    h = _green_on_grid(green, np.array([float(distance_m)]), f[keep], interp)[:, 0]
    spec[keep] = 2j * np.pi * f[keep] * h
    if lowpass_hz:
        spec *= lowpass_taper(f, *lowpass_hz)
    hv = sfft.irfft(spec, n)
    e = hv[: n // 2] ** 2
    m = int(np.ceil(extension_s / dt))
    total = e.sum()
    return float(e[m:].sum() / total) if total > 0 else 0.0


def automatic_decay_time(
    green: GreenGrid | GreenFunction,
    max_distance_m: float,
    c_min: float,
    dt: float,
    lowpass_hz: tuple[float, float] | None = None,
    tail_tolerance: float = 1e-6,
    longest_s: float = 10.0,
    phase_speed_m_s: float | np.ndarray | None = None,
) -> float:
    """The smallest decay time of :func:`record_extension` whose tail is small enough [s].

    Tries ``t_decay = 0.05 · 2^k`` s, ``k = 0, 1, ...`` until :func:`tail_fraction` at
    ``max_distance_m`` with the extension ``r_max / c_min + t_decay`` is at most
    ``tail_tolerance``; refuses a soil that still rings after ``longest_s``.
    """
    if not (0 < tail_tolerance < 1):
        raise ValueError(f"tail_tolerance must lie in (0, 1), got {tail_tolerance!r}")
    decay = 0.05
    while decay <= longest_s:
        ext = record_extension(max_distance_m, c_min, decay)
        tail = tail_fraction(green, max_distance_m, dt, ext, lowpass_hz, phase_speed_m_s)
        if tail <= tail_tolerance:
            return decay
        decay *= 2
    raise ValueError(
        f"the soil's response at {max_distance_m:.6g} m still holds more than "
        f"tail_tolerance = {tail_tolerance} of its energy after {longest_s} s of decay; "
        f"give decay_time_s or extension_s explicitly"
    )


def propagate_to_receivers(
    force: np.ndarray,
    dt: float,
    source_x: np.ndarray,
    receiver_x: np.ndarray,
    receiver_y: np.ndarray,
    green: GreenGrid | GreenFunction | object,
    *,
    c_min: float,
    decay_time_s: float | Literal["auto"] = 0.5,
    extension_s: float | None = None,
    tail_tolerance: float = 1e-6,
    phase_speed_m_s: float | np.ndarray | Literal["c_min"] | None = "c_min",
    f_max_hz: float | None = None,
    above_table: Literal["lowpass", "refuse"] = "lowpass",
    taper: float = 0.8,
    t0: float = 0.0,
    check_tail: bool = True,
    max_interpolation_error: float = 1e-2,
    max_chunk_bytes: int = 64 * 2**20,
) -> ReceiverResponse:
    """Surface velocity at receivers from vertical point loads on the track centreline.

    Parameters
    ----------
    force : ndarray (n_time, n_source)
        Vertical loads [N], positive down, sampled at ``dt`` from ``t0``; zero after the
        record.
    dt : float
        Sample interval [s].
    source_x : ndarray (n_source,)
        Source positions along the track [m] (at ``y = 0``).
    receiver_x, receiver_y : ndarray (n_receiver,)
        Receiver positions [m]; ``receiver_y ≥ 0``; no receiver on a source.
    green : GreenGrid, table or callable
        ``H(r, f)`` [m/N] (positive down, ``e^{+iωt}``); a table (a :class:`GreenGrid` or the
        table of :func:`hsrdyna.soil.green_table`, see :func:`as_green`) is interpolated
        (module docstring), a callable ``green(distance_m, frequency_hz)`` is evaluated at the
        exact distances and FFT frequencies.
    c_min : float
        Lowest wave speed of the soil [m/s] (for :func:`record_extension`).
    decay_time_s : float or "auto"
        Decay time of the soil's response [s] (for :func:`record_extension`); ``"auto"``:
        :func:`automatic_decay_time` with ``tail_tolerance`` at the largest distance.
    extension_s : float, optional
        Extension of the record [s] instead of the rule.
    tail_tolerance : float
        For ``decay_time_s="auto"``: the largest share of the impulse response's energy
        allowed beyond the extension.
    phase_speed_m_s : float, ndarray (n_table_frequency,), "c_min" or None
        For a table: the reference phase speed taken out before interpolating (see
        :func:`interpolate_green`); ``"c_min"`` (default): ``c_min``; None: none.
    f_max_hz : float, optional
        For a callable: the highest frequency it is valid for [Hz] (default: all FFT
        frequencies). A table's is its last frequency.
    above_table : {"lowpass", "refuse"}
        When the Nyquist frequency exceeds the Green's function's: taper the response to 0
        over ``[taper f_max, f_max]`` (stated in the result), or refuse.
    taper : float
        Start of the taper as a fraction of ``f_max``.
    t0 : float
        Time of the first sample [s].
    check_tail : bool
        Measure :func:`tail_fraction` at each receiver's largest distance.
    max_interpolation_error : float
        Largest allowed :func:`interpolation_error_estimate` of a table (in distance or in
        frequency) over the distances and frequencies used; above it the table is refused.
    max_chunk_bytes : int
        Memory bound of one block of source spectra (sources are processed in chunks).

    Returns
    -------
    ReceiverResponse
    """
    force = np.asarray(force, dtype=float)
    if force.ndim != 2 or force.shape[0] < 2:
        raise ValueError(f"force must be (n_time, n_source) with n_time >= 2, got {force.shape}")
    if not np.all(np.isfinite(force)):
        raise ValueError("force must be finite (it holds NaN or infinite values)")
    dt = float(dt)
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be finite and > 0 [s], got {dt!r}")
    sx = np.atleast_1d(np.asarray(source_x, dtype=float))
    rx = np.atleast_1d(np.asarray(receiver_x, dtype=float))
    ry = np.atleast_1d(np.asarray(receiver_y, dtype=float))
    if sx.shape != (force.shape[1],) or not np.all(np.isfinite(sx)):
        raise ValueError(
            f"source_x must be finite with one entry per force column ({force.shape[1]}), "
            f"got shape {sx.shape}"
        )
    if rx.shape != ry.shape or rx.ndim != 1 or rx.size == 0:
        raise ValueError(
            f"receiver_x and receiver_y must be 1-D of one length, got {rx.shape} and {ry.shape}"
        )
    if not (np.all(np.isfinite(rx)) and np.all(np.isfinite(ry))) or np.any(ry < 0):
        raise ValueError(f"receiver_y must be finite and >= 0 [m], got {ry.tolist()}")
    if above_table not in ("lowpass", "refuse"):
        raise ValueError(f"above_table must be 'lowpass' or 'refuse', got {above_table!r}")
    green = as_green(green)
    dist = np.hypot(rx[:, None] - sx[None, :], ry[:, None])  # (n_receiver, n_source)
    if np.any(dist <= 0):
        r_bad = int(np.nonzero((dist <= 0).any(axis=1))[0][0])
        raise ValueError(
            f"receiver {r_bad} at ({rx[r_bad]}, {ry[r_bad]}) m lies on a source "
            f"(distance 0: H is singular there)"
        )
    if isinstance(green, GreenGrid):
        lo, hi = green.distance_m[0], green.distance_m[-1]
        out = (dist < lo) | (dist > hi)
        if np.any(out):
            r_bad, j_bad = (int(a[0]) for a in np.nonzero(out))
            raise ValueError(
                f"receiver {r_bad}: source {j_bad} at distance {dist[r_bad, j_bad]:.6g} m lies "
                f"outside the Green's function table [{lo}, {hi}] m"
            )

    r_max = dist.max(axis=1)
    if isinstance(phase_speed_m_s, str):
        if phase_speed_m_s != "c_min":
            raise ValueError(
                f"phase_speed_m_s must be a speed [m/s], 'c_min' or None, got {phase_speed_m_s!r}"
            )
        phase_speed_m_s = c_min
    lp = _band(green, f_max_hz, taper, 0.5 / dt, above_table)
    lowpass = None if lp[0] is None else (float(lp[0]), float(lp[1]))
    if extension_s is not None:
        required = float(extension_s)
    elif isinstance(decay_time_s, str):
        if decay_time_s != "auto":
            raise ValueError(f"decay_time_s must be a time [s] or 'auto', got {decay_time_s!r}")
        decay = automatic_decay_time(
            green,
            float(r_max.max()),
            c_min,
            dt,
            lowpass,
            tail_tolerance,
            phase_speed_m_s=phase_speed_m_s,
        )
        required = record_extension(float(r_max.max()), c_min, decay)
    else:
        required = record_extension(float(r_max.max()), c_min, decay_time_s)
    if not (np.isfinite(required) and required >= 0):
        raise ValueError(f"extension_s must be finite and >= 0 [s], got {extension_s!r}")
    n_t, n_s = force.shape
    n_fft = sfft.next_fast_len(n_t + int(np.ceil(required / dt)), real=True)
    f = sfft.rfftfreq(n_fft, dt)
    n_f = f.size
    keep = f <= (lowpass[1] if lowpass else np.inf)
    fk = f[keep]
    interp = None
    interp_err = (np.nan, np.nan)
    if isinstance(green, GreenGrid):
        interp = _TableInterpolator(green, fk, _slowness(green, phase_speed_m_s))
        interp_err = interpolation_error_estimate(
            green, dist.ravel(), float(fk[-1]), phase_speed_m_s
        )
        if max(interp_err) > max_interpolation_error:
            raise ValueError(
                f"the Green's function table is too coarse for these distances and "
                f"frequencies: estimated interpolation error {interp_err[0]:.3g} in distance "
                f"(step {np.diff(green.distance_m).max():.4g} m) and {interp_err[1]:.3g} in "
                f"frequency (step {green.frequency_hz[1]:.4g} Hz) > max_interpolation_error = "
                f"{max_interpolation_error}; refine the table"
            )

    chunk = max(1, int(max_chunk_bytes // (16 * n_f)))
    u = np.zeros((int(keep.sum()), rx.size), dtype=complex)  # Σ_j H F_j (down) per receiver
    e_all = 0.0
    e_above = 0.0
    for j0 in range(0, n_s, chunk):
        fj = sfft.rfft(force[:, j0 : j0 + chunk], n=n_fft, axis=0)
        if lowpass:
            p = np.abs(fj) ** 2
            e_all += float(p.sum())
            e_above += float(p[f >= lowpass[0]].sum())
        fj = fj[keep]
        for r in range(rx.size):
            # group the sources of this chunk by distance: equal distances share one H
            d_u, inv = np.unique(np.round(dist[r, j0 : j0 + chunk], 9), return_inverse=True)
            group = sps.csr_matrix(
                (np.ones(inv.size), (inv, np.arange(inv.size))), shape=(d_u.size, inv.size)
            )
            g = np.asarray(group @ fj.T).T  # (n_keep, n_u): force summed per distance
            h = _green_on_grid(green, d_u, fk, interp)  # (n_keep, n_u)
            u[:, r] += np.einsum("fu,fu->f", h, g)
    spec = np.zeros((n_f, rx.size), dtype=complex)
    spec[keep] = -2j * np.pi * fk[:, None] * u  # velocity up = iω (−H F_down)
    if lowpass:
        spec *= lowpass_taper(f, *lowpass)[:, None]
    v = sfft.irfft(spec, n_fft, axis=0)
    ext = (n_fft - n_t) * dt
    tail = np.full(rx.size, np.nan)
    if check_tail:
        tail = np.array(
            [tail_fraction(green, float(rm), dt, ext, lowpass, phase_speed_m_s) for rm in r_max]
        )
    return ReceiverResponse(
        time_s=t0 + dt * np.arange(n_fft),
        velocity=v,
        n_record=n_t,
        extension_s=ext,
        required_extension_s=required,
        max_distance_m=r_max,
        tail_fraction=tail,
        lowpass_hz=lowpass,
        force_fraction_above_lowpass=(e_above / e_all) if e_all > 0 else 0.0,
        interpolation_error=interp_err,
    )
