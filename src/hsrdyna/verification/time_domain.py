"""Time domain (:func:`hsrdyna.simulate`) against frequency domain (:mod:`hsrdyna.steady.analytic`).

At a small irregularity amplitude the non-linear time-domain solution must reproduce the
linearised frequency-domain steady state. :func:`time_domain_amplitudes` fits the excitation
harmonic to the contact force of a time-domain run; :func:`td_fd_comparison` compares it with
:func:`hsrdyna.steady.coupled.linear_steady_state` over a grid of speeds and wavelengths, and
:func:`td_fd_setting` does so at one discretisation setting of the sensitivity study;
:func:`time_domain_check` runs every setting and checks the result.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from hsrdyna import steady
from hsrdyna.config.loader import Config
from hsrdyna.physics.vehicle import wheel_offsets
from hsrdyna.units import kmh_to_m_per_s
from hsrdyna.verification.settings import VerificationSettings
from hsrdyna.verification.solver_checks import TdFdCheck, td_fd_check

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "TD_FD_TOLERANCE",
    "TD_FD_COLUMNS",
    "fit_harmonic",
    "time_domain_amplitudes",
    "td_fd_comparison",
    "td_fd_setting",
    "td_fd_discretisations",
    "td_fd_label",
    "time_domain_check",
]

#: relative tolerance on the dynamic force amplitude [1]
TD_FD_TOLERANCE = 0.01
#: columns of :func:`td_fd_setting`'s table
TD_FD_COLUMNS: tuple[str, ...] = (
    "fine_element_size",
    "time_step",
    "speed_kmh",
    "wavelength_m",
    "amplitude_mm",
    "wheel",
    "frequency_Hz",
    "F_fd_N",
    "F_td_N",
    "rel_diff",
    "phase_diff_deg",
    "n_periods",
    "tolerance",
    "pass",
)


def fit_harmonic(time: np.ndarray, signal: np.ndarray, omega: float) -> tuple[float, complex]:
    """Least-squares fit of ``c0 + A cos(Omega t) + B sin(Omega t)`` to a signal.

    Parameters
    ----------
    time : array
        t [s].
    signal : array
        Samples (any unit).
    omega : float
        Omega [rad/s].

    Returns
    -------
    c0 : float
        Mean level.
    amplitude : complex
        ``B + iA``: the complex amplitude X with ``A cos + B sin = Im[X exp(i Omega t)]``
        (the convention of :mod:`hsrdyna.steady.analytic`).
    """
    basis = np.column_stack([np.ones_like(time), np.cos(omega * time), np.sin(omega * time)])
    (c0, a, b), *_ = np.linalg.lstsq(basis, signal, rcond=None)
    return float(c0), complex(b, a)


def time_domain_amplitudes(
    ds: Any, cfg: Config, speed_kmh: float, wavelength_m: float, skip: float = 20.0
) -> tuple[np.ndarray, int]:
    """Complex dynamic force amplitudes of the 4 wheels from a time-domain result.

    Fits :func:`fit_harmonic` at ``Omega = 2 pi V / lambda`` to ``contact_force(time, wheel)``
    over the times when every wheel is at least ``skip`` metres inside the rough zone and the
    leading wheel has not left it (car centre at ``x = V t``, wheel offsets from the config).

    Parameters
    ----------
    ds : xarray.Dataset
        Result of :func:`hsrdyna.simulate`.
    cfg : Config
        The configuration it was run with.
    speed_kmh : float
        V [km/h].
    wavelength_m : float
        lambda [m].
    skip : float
        Distance [m] every wheel must be inside the rough zone before the fit starts.

    Returns
    -------
    amplitudes : ndarray of complex, shape (4,)
        [N], in the :mod:`hsrdyna.steady.analytic` phase convention.
    n_periods : int
        Excitation periods inside the fit window.

    Raises
    ------
    ValueError
        If the fit window holds fewer than 10 periods, or the result's wheel offsets differ
        from the config's.
    """
    V = kmh_to_m_per_s(speed_kmh)
    omega = 2 * np.pi * V / wavelength_m
    d = wheel_offsets(cfg.vehicle)
    if "wheel_offset" in ds.coords and not np.allclose(ds["wheel_offset"].values, d):
        raise ValueError("the result's wheel offsets differ from the config's")
    x0, L = cfg.irregularity.rough_start, cfg.irregularity.rough_length
    t = np.asarray(ds["time"].values, dtype=float)
    sel = (V * t + d.min() >= x0 + skip) & (V * t + d.max() <= x0 + L)
    n_periods = (
        int(np.floor((t[sel].max() - t[sel].min()) * omega / (2 * np.pi))) if sel.any() else 0
    )
    if n_periods < 10:
        raise ValueError(
            f"only {n_periods} excitation periods with every wheel {skip:g} m inside the rough "
            f"zone of {L:g} m: lengthen irregularity.rough_length"
        )
    force = np.asarray(ds["contact_force"].transpose("time", "wheel").values, dtype=float)
    amps = np.array([fit_harmonic(t[sel], force[sel, i], omega)[1] for i in range(force.shape[1])])
    return amps, n_periods


_DEFAULTS = VerificationSettings()


def td_fd_comparison(
    cfg: Config,
    speeds_kmh: Sequence[float] = _DEFAULTS.td_fd_speeds_kmh,
    wavelengths_m: Sequence[float] = _DEFAULTS.td_fd_wavelengths_m,
    amplitude_mm: float = _DEFAULTS.td_fd_amplitude_mm,
    overrides: Mapping[str, Any] | None = None,
    wheels: Sequence[int] = (1, 4),
    tolerance: float = TD_FD_TOLERANCE,
) -> pd.DataFrame:
    """Time-domain (:func:`hsrdyna.simulate`) vs frequency-domain dynamic force amplitudes.

    Parameters
    ----------
    cfg : Config
        Base configuration.
    speeds_kmh, wavelengths_m : sequences
        Grid [km/h], [m].
    amplitude_mm : float
        Irregularity amplitude [mm] (small: the linearisation must hold).
    overrides : mapping, optional
        Dotted-key overrides of the time-domain runs (default: those of
        :class:`~.settings.VerificationSettings`); the frequency-domain solution uses the same
        config.
    wheels : sequence of int
        Wheels compared (1 = leading).
    tolerance : float
        Relative tolerance on the amplitude [1].

    Returns
    -------
    pandas.DataFrame
        One row per case and wheel: ``speed_kmh, wavelength_m, amplitude_mm, wheel,
        frequency_Hz, F_fd_N, F_td_N, rel_diff, phase_diff_deg, n_periods, tolerance, pass``.
    """
    import pandas as pd

    from hsrdyna.simulation import simulate

    run_cfg = cfg.replace(_DEFAULTS.td_fd_overrides if overrides is None else overrides)
    rows = []
    for V in speeds_kmh:
        for lam in wavelengths_m:
            ds = simulate(
                run_cfg, speed_kmh=V, wavelength_m=lam, amplitude_mm=amplitude_mm, progress=False
            )
            td, n_periods = time_domain_amplitudes(ds, run_cfg, V, lam)
            fd = steady.linear_steady_state(run_cfg, V, lam, amplitude_mm).force
            for w in wheels:
                i = w - 1
                rel = abs(abs(td[i]) - abs(fd[i])) / abs(fd[i])
                rows.append(
                    {
                        "speed_kmh": V,
                        "wavelength_m": lam,
                        "amplitude_mm": amplitude_mm,
                        "wheel": w,
                        "frequency_Hz": kmh_to_m_per_s(V) / lam,
                        "F_fd_N": abs(fd[i]),
                        "F_td_N": abs(td[i]),
                        "rel_diff": rel,
                        "phase_diff_deg": float(np.degrees(np.angle(td[i] / fd[i]))),
                        "n_periods": n_periods,
                        "tolerance": tolerance,
                        "pass": bool(rel <= tolerance),
                    }
                )
    return pd.DataFrame(rows)


def td_fd_setting(
    cfg: Config,
    settings: VerificationSettings,
    fine_element_size: float,
    time_step_factor: float,
) -> pd.DataFrame:
    """:func:`td_fd_comparison` at one discretisation setting of the sensitivity study.

    Parameters
    ----------
    cfg : Config
        The configuration (its mesh and time step are the defaults).
    settings : VerificationSettings
        Grid, amplitude and overrides of the check.
    fine_element_size : float
        h [m] of the runs.
    time_step_factor : float
        Time step as a fraction of ``cfg.solver.time_step`` [1].

    Returns
    -------
    pandas.DataFrame
        Columns :data:`TD_FD_COLUMNS`: the setting (``fine_element_size`` [m], ``time_step``
        [s]) and the columns of :func:`td_fd_comparison`.
    """
    time_step = cfg.solver.time_step * time_step_factor
    overrides = {
        **settings.td_fd_overrides,
        "track.mesh.fine_element_size": fine_element_size,
        "solver.time_step": time_step,
    }
    df = td_fd_comparison(
        cfg,
        settings.td_fd_speeds_kmh,
        settings.td_fd_wavelengths_m,
        settings.td_fd_amplitude_mm,
        overrides=overrides,
    )
    df.insert(0, "time_step", time_step)
    df.insert(0, "fine_element_size", fine_element_size)
    return df[list(TD_FD_COLUMNS)]


def td_fd_discretisations(
    cfg: Config, settings: VerificationSettings
) -> tuple[tuple[float, float], ...]:
    """(fine element size [m], time-step factor [1]) of every setting to run, in order.

    The settings' sensitivity list, with the configured mesh and time step (factor 1) first
    if the list lacks them: that setting decides the check.
    """
    h0 = cfg.track.mesh.fine_element_size
    pairs = tuple(settings.td_fd_sensitivity)
    if not any(np.isclose(h, h0) and f == 1.0 for h, f in pairs):
        pairs = ((h0, 1.0), *pairs)
    return pairs


def td_fd_label(fine_element_size: float, time_step_factor: float) -> str:
    """File-name label of a discretisation setting, e.g. ``h0.25_dt1``."""
    return f"h{fine_element_size:g}_dt{time_step_factor:g}"


def time_domain_check(cfg: Config, settings: VerificationSettings | None = None) -> TdFdCheck:
    """Run every setting of :func:`td_fd_discretisations` and check them (minutes on a core).

    The workflow runs the settings as separate jobs instead and calls
    :func:`~hsrdyna.verification.solver_checks.td_fd_check` on the joined table.
    """
    import pandas as pd

    settings = settings or VerificationSettings()
    table = pd.concat(
        [td_fd_setting(cfg, settings, h, f) for h, f in td_fd_discretisations(cfg, settings)],
        ignore_index=True,
    )
    return td_fd_check(table, cfg, settings)
