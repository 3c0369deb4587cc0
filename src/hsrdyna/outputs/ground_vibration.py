"""Measures of ground-borne vibration at receivers (running RMS, VdB, KB_F,max, band levels).

Pure functions on uniformly sampled velocity histories ``v`` [m/s], time along the first axis
(``v[n, ...]`` is the velocity at ``t_n = t_0 + n dt``), any number of receivers on the other
axes. The record is taken as starting at rest: nothing before its first sample.

Running RMS (exponential averaging)
-----------------------------------
``v_rms(t) = sqrt((1/τ) ∫_{t_0}^{t} v²(s) e^{-(t-s)/τ} ds)``. Discretisation: ``w = v²`` is
taken piecewise linear between the samples; the integral is then exact and obeys the
recursion (:func:`exponential_average_coefficients`)

    ``I_n = a I_{n-1} + b_0 w_n + b_1 w_{n-1}``,  ``I_0 = 0``,
    ``a = e^{-h/τ}``, ``b_0 = 1 - (τ/h)(1 - a)``, ``b_1 = (τ/h)(1 - a) - a``, ``h = dt``,

run with :func:`scipy.signal.lfilter`. The only error is the linear interpolation of ``v²``
between samples, second order in ``dt``: measured on a 40 Hz Hann-windowed tone burst
(``τ = 0.125 s``) against a brute-force quadrature of the definition, the largest error
relative to the peak running RMS is 5.8e-4, 1.1e-5, 2.7e-6, 6.7e-7, 1.7e-7 at
``dt`` = 1/250, 1/500, 1/1000, 1/2000, 1/4000 s (``tests/test_ground_vibration.py``).

KB weighting (DIN 4150-2:1999)
------------------------------
``|H_KB(f)| = 1 / sqrt(1 + (f_0/f)²)``, ``f_0 = 5.6 Hz``: the first-order high-pass
``H(s) = s / (s + 2π f_0)``, discretised by the bilinear transform prewarped at ``f_0``
(``s = K (1 - z⁻¹)/(1 + z⁻¹)``, ``K = 2π f_0 / tan(π f_0 dt)``). The digital filter's
response at ``f`` is the analogue one at ``f_w = K tan(π f dt) / (2π)``: exact at 0, at
``f_0`` and in the limit ``f → 1/(2dt)`` (gain 1); in between, over 1–200 Hz, the largest
magnitude error is 1.0e-4, 2.5e-5, 1.0e-6 at ``dt`` = 1, 0.5, 0.1 ms (second order;
:func:`kb_digital_response`).

Levels
------
``VdB = 20 log10(v_rms,max / 2.54e-8 m/s)`` (re 1 µin/s; FTA, Transit Noise and Vibration
Impact Assessment Manual, 2018); ``KB_F,max`` [mm/s]: the maximum of the running RMS with
``τ = 0.125 s`` of the KB-weighted velocity (DIN 4150-2:1999); one-third-octave band levels of
the whole record re 1e-9 m/s by :func:`hsrdyna.outputs.octave.third_octave_levels`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from scipy.signal import lfilter

from hsrdyna.outputs.octave import third_octave_levels

__all__ = [
    "VDB_REFERENCE",
    "VELOCITY_LEVEL_REFERENCE",
    "KB_CORNER_HZ",
    "TAU_SLOW",
    "TAU_FAST",
    "DEFAULT_CRITERION_VDB",
    "ONE_WAY_ASSUMPTION",
    "exponential_average_coefficients",
    "running_rms",
    "running_rms_max",
    "vdb",
    "kb_filter_coefficients",
    "kb_digital_response",
    "kb_weighting",
    "kb_f_max",
    "velocity_band_levels",
    "vdb_margin",
    "receiver_measures",
    "receiver_measures_from_response",
]

VDB_REFERENCE = 2.54e-8  #: reference of VdB: 1 micro-inch per second [m/s]
VELOCITY_LEVEL_REFERENCE = 1e-9  #: reference of the band levels [m/s]
KB_CORNER_HZ = 5.6  #: corner frequency f_0 of DIN 4150-2's KB weighting [Hz]
TAU_SLOW = 1.0  #: time constant "slow" of the running RMS [s] (FTA)
TAU_FAST = 0.125  #: time constant "fast" of the running RMS [s] (DIN 4150-2 KB_F)
DEFAULT_CRITERION_VDB = 72.0  #: FTA criterion, residences, frequent events [VdB]
ONE_WAY_ASSUMPTION = (
    "one-way coupling: the track is solved on its own supports and the soil only receives the "
    "ground forces (no feedback of the soil on the track); valid while the train speed is small "
    "against the lowest wave speed of the soil"
)


def _check_dt(dt: float, name: str = "dt") -> float:
    dt = float(dt)
    if not np.isfinite(dt) or dt <= 0:
        raise ValueError(f"{name} must be a finite positive time step [s], got {dt!r}")
    return dt


def _check_signal(v: np.ndarray, name: str = "v") -> np.ndarray:
    v = np.asarray(v, dtype=float)
    if v.ndim == 0 or v.shape[0] < 2:
        raise ValueError(
            f"{name} must be sampled with time along the first axis and at least 2 samples, "
            f"got shape {v.shape}"
        )
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite; it holds NaN or infinite values")
    return v


def exponential_average_coefficients(dt: float, tau: float) -> tuple[float, float, float]:
    """Coefficients ``(a, b0, b1)`` of the exact recursion of the exponential average.

    ``I_n = a I_{n-1} + b0 w_n + b1 w_{n-1}`` is exactly
    ``(1/τ) ∫_{t_0}^{t_n} w(s) e^{-(t_n - s)/τ} ds`` for ``w`` linear between the samples.

    Parameters
    ----------
    dt : float
        Sample interval [s].
    tau : float
        Time constant [s].
    """
    dt = _check_dt(dt)
    tau = _check_dt(tau, "tau")
    x = dt / tau
    a = float(np.exp(-x))
    one_minus_a = float(-np.expm1(-x))
    q = one_minus_a / x  # (τ/h)(1 − a), accurate for small x
    return a, 1.0 - q, q - a


def running_rms(v: np.ndarray, dt: float, tau: float) -> np.ndarray:
    """Exponential running RMS ``sqrt((1/τ) ∫_{t_0}^{t} v²(s) e^{-(t-s)/τ} ds)``.

    Parameters
    ----------
    v : ndarray (n_time, ...)
        Sampled history (any unit; m/s for velocities), time along the first axis, zero
        before the first sample.
    dt : float
        Sample interval [s].
    tau : float
        Time constant [s] (1 s "slow", 0.125 s "fast").

    Returns
    -------
    ndarray, shape of ``v``
        The running RMS at every sample, in ``v``'s unit; 0 at the first sample.
    """
    v = _check_signal(v)
    a, b0, b1 = exponential_average_coefficients(dt, tau)
    w = v * v
    y = lfilter([b0, b1], [1.0, -a], w, axis=0)
    # lfilter starts with w_{-1} = 0, i.e. it adds the ramp from 0 to w_0 over the step
    # before t_0; that contribution b0 w_0 a^n is removed so that I_0 = 0 exactly.
    decay = a ** np.arange(v.shape[0], dtype=float)
    y -= b0 * w[0] * decay.reshape((-1,) + (1,) * (v.ndim - 1))
    return np.sqrt(np.clip(y, 0.0, None))


def running_rms_max(v: np.ndarray, dt: float, tau: float = TAU_SLOW) -> np.ndarray:
    """Maximum over time of :func:`running_rms` (default ``τ = 1 s``, "slow").

    Returns
    -------
    ndarray, shape ``v.shape[1:]``
        In ``v``'s unit [m/s].
    """
    return running_rms(v, dt, tau).max(axis=0)


def vdb(rms: np.ndarray | float) -> np.ndarray:
    """Velocity level ``20 log10(rms / 2.54e-8 m/s)`` [VdB re 1 µin/s, FTA 2018].

    ``rms`` [m/s] must be finite and ``≥ 0``; 0 gives ``-inf``.
    """
    rms = np.asarray(rms, dtype=float)
    if not np.all(np.isfinite(rms)) or np.any(rms < 0):
        raise ValueError(f"rms must be finite and >= 0 [m/s], got {rms!r}")
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(rms / VDB_REFERENCE)


def kb_filter_coefficients(dt: float, f0: float = KB_CORNER_HZ) -> tuple[np.ndarray, np.ndarray]:
    """Digital KB filter ``(b, a)``: ``H(s) = s/(s + 2π f0)``, bilinear prewarped at ``f0``.

    Parameters
    ----------
    dt : float
        Sample interval [s]; ``f0 < 1/(2 dt)`` required.
    f0 : float
        Corner frequency [Hz] (5.6 Hz in DIN 4150-2).
    """
    dt = _check_dt(dt)
    if not (np.isfinite(f0) and 0 < f0 < 0.5 / dt):
        raise ValueError(f"f0 must lie in (0, 1/(2 dt)) = (0, {0.5 / dt}) Hz, got {f0!r}")
    w0 = 2 * np.pi * f0
    k = w0 / np.tan(w0 * dt / 2)
    b = np.array([k, -k]) / (k + w0)
    a = np.array([1.0, (w0 - k) / (k + w0)])
    return b, a


def kb_digital_response(frequency_hz: np.ndarray, dt: float) -> np.ndarray:
    """Complex response of the digital KB filter of :func:`kb_filter_coefficients` at
    ``frequency_hz`` [Hz] (to check it against ``1/sqrt(1 + (f0/f)²)``)."""
    b, a = kb_filter_coefficients(dt)
    z1 = np.exp(-2j * np.pi * np.asarray(frequency_hz, dtype=float) * dt)
    return (b[0] + b[1] * z1) / (a[0] + a[1] * z1)


def kb_weighting(v: np.ndarray, dt: float) -> np.ndarray:
    """KB-weighted history (DIN 4150-2:1999), same unit and shape as ``v``.

    ``v`` is filtered along the first axis, from rest, by :func:`kb_filter_coefficients`.
    """
    v = _check_signal(v)
    b, a = kb_filter_coefficients(dt)
    return lfilter(b, a, v, axis=0)


def kb_f_max(v: np.ndarray, dt: float) -> np.ndarray:
    """DIN 4150-2's ``KB_F,max`` [mm/s] of a velocity ``v`` [m/s] (time first).

    The maximum over time of the running RMS (``τ = 0.125 s``) of the KB-weighted velocity.
    """
    return 1e3 * running_rms_max(kb_weighting(v, dt), dt, TAU_FAST)


def velocity_band_levels(
    v: np.ndarray, dt: float, f_min: float = 1.0, f_max: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """One-third-octave band levels of the whole record [dB re 1e-9 m/s].

    Parameters
    ----------
    v : ndarray (n_time,) or (n_time, n_receiver)
        Velocity [m/s].
    dt : float
        Sample interval [s].
    f_min, f_max : float
        Bands fully inside ``[f_min, f_max]`` [Hz] (``f_max`` default: 0.8 × Nyquist), as
        :func:`hsrdyna.outputs.octave.third_octave_levels` (the mean is not removed: a velocity has
        no static part).

    Returns
    -------
    centre : ndarray (n_band,)
        Exact mid-band frequencies [Hz].
    level : ndarray (n_band,) or (n_band, n_receiver)
        Band levels [dB]; NaN where the band is narrower than ``1 / record length``.
    """
    v = _check_signal(v)
    dt = _check_dt(dt)
    if v.ndim > 2:
        raise ValueError(f"v must be (n_time,) or (n_time, n_receiver), got shape {v.shape}")
    cols = v.reshape(v.shape[0], -1)
    levels = []
    centre = np.empty(0)
    for k in range(cols.shape[1]):
        sp = third_octave_levels(
            cols[:, k], 1.0 / dt, VELOCITY_LEVEL_REFERENCE, f_min, f_max, detrend=False
        )
        levels.append(sp.level)
        centre = sp.centre
    level = np.array(levels).T
    return centre, level[:, 0] if v.ndim == 1 else level


def vdb_margin(receiver_vdb: np.ndarray, criterion_vdb: float = DEFAULT_CRITERION_VDB):
    """Margin ``receiver_vdb − criterion_vdb`` [dB] (positive: the criterion is exceeded)."""
    if not np.isfinite(criterion_vdb):
        raise ValueError(f"criterion_vdb must be finite [VdB], got {criterion_vdb!r}")
    return np.asarray(receiver_vdb, dtype=float) - float(criterion_vdb)


def receiver_measures(
    time: np.ndarray,
    velocity: np.ndarray,
    receiver_x: np.ndarray,
    receiver_y: np.ndarray,
    criterion_vdb: float = DEFAULT_CRITERION_VDB,
    f_min: float = 1.0,
    f_max: float | None = None,
) -> xr.Dataset:
    """The receivers' variables of a case file, with CF attributes.

    Parameters
    ----------
    time : ndarray (n_time,)
        Uniform sample times [s].
    velocity : ndarray (n_time, n_receiver)
        Vertical surface velocity at the receivers [m/s], positive up.
    receiver_x, receiver_y : ndarray (n_receiver,)
        Receiver position along the track and distance from the centreline [m].
    criterion_vdb : float
        Criterion [VdB] (FTA: 72 VdB, residences, frequent events).
    f_min, f_max : float
        Range of the one-third-octave bands [Hz] (see :func:`velocity_band_levels`).

    Returns
    -------
    xarray.Dataset
        ``receiver_velocity(time, receiver)``, ``receiver_running_rms_max(receiver)``,
        ``receiver_vdb(receiver)``, ``receiver_vdb_margin(receiver)``,
        ``receiver_kb_f_max(receiver)``, ``receiver_velocity_band_level(band, receiver)``,
        coordinates ``time``, ``band``, ``receiver_x(receiver)``, ``receiver_y(receiver)``.
    """
    time = np.asarray(time, dtype=float)
    v = _check_signal(velocity, "velocity")
    if v.ndim == 1:
        v = v[:, None]
    rx = np.atleast_1d(np.asarray(receiver_x, dtype=float))
    ry = np.atleast_1d(np.asarray(receiver_y, dtype=float))
    if time.ndim != 1 or time.size != v.shape[0]:
        raise ValueError(
            f"time must be 1-D with one entry per velocity sample ({v.shape[0]}), "
            f"got shape {time.shape}"
        )
    steps = np.diff(time)
    dt = float(steps.mean())
    if dt <= 0 or not np.allclose(steps, dt, rtol=1e-6, atol=0):
        raise ValueError("time must be uniformly increasing (one sample interval)")
    if v.ndim != 2 or rx.shape != (v.shape[1],) or ry.shape != (v.shape[1],):
        raise ValueError(
            f"velocity must be (n_time, n_receiver) with receiver_x and receiver_y of length "
            f"n_receiver; got {v.shape}, {rx.shape}, {ry.shape}"
        )
    if np.any(ry < 0) or not np.all(np.isfinite(rx)) or not np.all(np.isfinite(ry)):
        raise ValueError(f"receiver_y must be finite and >= 0 [m], got {ry!r}")
    rms = running_rms_max(v, dt, TAU_SLOW)
    level = vdb(rms)
    kb = kb_f_max(v, dt)
    centre, bands = velocity_band_levels(v, dt, f_min, f_max)
    r = ("receiver",)
    data = {
        "receiver_velocity": xr.Variable(
            ("time", "receiver"), v,
            attrs={"units": "m s-1", "long_name": "vertical surface velocity at the receiver",
                   "positive": "up", "comment": ONE_WAY_ASSUMPTION},
        ),
        "receiver_running_rms_max": xr.Variable(
            r, rms,
            attrs={"units": "m s-1",
                   "long_name": "maximum of the exponential running RMS of the velocity",
                   "time_constant": f"{TAU_SLOW} s (slow)"},
        ),
        "receiver_vdb": xr.Variable(
            r, level,
            attrs={"units": "dB", "long_name": "vibration velocity level (FTA VdB)",
                   "reference_value": "2.54e-8 m s-1 (1 micro-inch per second)",
                   "comment": "20 log10(receiver_running_rms_max / 2.54e-8 m s-1); FTA Transit "
                              "Noise and Vibration Impact Assessment Manual (2018)"},
        ),
        "receiver_vdb_margin": xr.Variable(
            r, vdb_margin(level, criterion_vdb),
            attrs={"units": "dB", "long_name": "receiver_vdb minus the criterion",
                   "criterion_vdb": float(criterion_vdb),
                   "comment": "positive: the criterion is exceeded"},
        ),
        "receiver_kb_f_max": xr.Variable(
            r, kb,
            attrs={"units": "mm s-1", "long_name": "DIN 4150-2 KB_F,max",
                   "comment": "KB weighting 1/sqrt(1+(5.6 Hz/f)^2) (bilinear, prewarped at "
                              "5.6 Hz), running RMS with tau = 0.125 s, maximum over time"},
        ),
        "receiver_velocity_band_level": xr.Variable(
            ("band", "receiver"), bands,
            attrs={"units": "dB", "long_name": "one-third-octave band level of the velocity",
                   "reference_value": "1e-9 m s-1",
                   "comment": "10 log10(band mean square / reference^2); periodogram of the "
                              "whole record integrated over IEC 61260-1 base-10 bands; NaN "
                              "where the band is narrower than 1 / record length"},
        ),
    }  # fmt: skip
    coords = {
        "time": xr.Variable(("time",), time, attrs={"units": "s", "long_name": "time"}),
        "band": xr.Variable(
            ("band",), centre,
            attrs={"units": "Hz", "long_name": "exact mid-band frequency (IEC 61260-1 base 10)"},
        ),
        "receiver_x": xr.Variable(
            r, rx, attrs={"units": "m", "long_name": "receiver position along the track"}
        ),
        "receiver_y": xr.Variable(
            r, ry, attrs={"units": "m", "long_name": "receiver distance from the track centreline"}
        ),
    }  # fmt: skip
    return xr.Dataset(data, coords=coords)


def receiver_measures_from_response(
    response,
    receiver_x: np.ndarray,
    receiver_y: np.ndarray,
    criterion_vdb: float = DEFAULT_CRITERION_VDB,
    f_min: float = 1.0,
    f_max: float | None = None,
) -> xr.Dataset:
    """:func:`receiver_measures` of the extended record of a propagation result, with what the
    propagation did stated.

    Parameters
    ----------
    response : hsrdyna.soil.propagation.ReceiverResponse
        (or any object with ``time_s``, ``velocity``, ``n_record``, ``extension_s``,
        ``tail_fraction``, ``lowpass_hz``, ``force_fraction_above_lowpass``).
    receiver_x, receiver_y, criterion_vdb, f_min, f_max
        As :func:`receiver_measures`.

    Returns
    -------
    xarray.Dataset
        The variables of :func:`receiver_measures` over the whole extended record, plus
        ``receiver_tail_fraction(receiver)`` (the share of the impulse response's energy at
        the receiver's farthest source beyond the extension: what the record leaves out);
        the extension, the low-pass and the share of the force spectrum above it in the
        attributes of ``receiver_velocity``.
    """
    ds = receiver_measures(
        response.time_s, response.velocity, receiver_x, receiver_y, criterion_vdb, f_min, f_max
    )
    attrs = ds["receiver_velocity"].attrs
    attrs["record_extension_s"] = float(response.extension_s)
    attrs["record_extension"] = (
        f"the record of the forces ({response.n_record} samples) was extended by "
        f"{response.extension_s:.6g} s (forces zero after it) so that no response wraps "
        f"around; the measures are over the extended record"
    )
    if response.lowpass_hz is None:
        attrs["lowpass"] = "none"
    else:
        lo, hi = response.lowpass_hz
        attrs["lowpass"] = (
            f"cosine taper {lo:.6g}-{hi:.6g} Hz (the Green's function's last frequency); "
            f"{response.force_fraction_above_lowpass:.3g} of the forces' spectral energy lies "
            f"above {lo:.6g} Hz"
        )
    ds["receiver_tail_fraction"] = xr.Variable(
        ("receiver",), np.asarray(response.tail_fraction, dtype=float),
        attrs={"units": "1",
               "long_name": "share of the velocity impulse response energy beyond the record",
               "comment": "at the receiver's farthest source; NaN: not checked"},
    )  # fmt: skip
    return ds
