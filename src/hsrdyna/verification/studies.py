"""The solver studies behind the verification tables: DAF convergence and the moving window.

Each function runs one case of :class:`~hsrdyna.verification.settings.VerificationSettings`
(so that the workflow can run the cases as parallel jobs) and returns its rows; the tables are
these rows one case below the other, in the settings' order (:mod:`.tables` names the files).

* :func:`convergence_case`: the DAF of wheels 1 and 4 at the default settings against a run
  with dt/4 and half the fine element size (tolerance 1 %), and the whole refinement ladder
  (2 dt; 2 h; default; dt/2; dt/4 and h/2), so that the choice of the default is visible.
* :func:`window_vs_fixed_case`: the moving window against one long fixed mesh at the same dt:
  DAF of every wheel (tolerance 0.5 %) and the RMS difference of the contact-force histories
  relative to P0 (tolerance 1 %).
* :func:`window_parameters_case`: the window length, re-injection interval and fine-zone
  margin varied one at a time; largest DAF change (tolerance 0.2 %, information).
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.verification.settings import VerificationCase
from hsrdyna.verification.tables import comparison_row

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "CONVERGENCE_TOLERANCE",
    "WINDOW_DAF_TOLERANCE",
    "WINDOW_RMS_TOLERANCE",
    "WINDOW_PARAMETER_TOLERANCE",
    "convergence_ladder",
    "convergence_case",
    "window_variants",
    "window_vs_fixed_case",
    "window_parameters_case",
    "run_case",
]

#: DAF at the default dt and mesh vs dt/4 and h/2 [1]
CONVERGENCE_TOLERANCE = 0.01
#: DAF with the moving window vs the fixed mesh [1]
WINDOW_DAF_TOLERANCE = 0.005
#: RMS contact-force difference, window vs fixed mesh, relative to P0 [1]
WINDOW_RMS_TOLERANCE = 0.01
#: DAF change when one window parameter is varied [1]
WINDOW_PARAMETER_TOLERANCE = 0.002


def run_case(cfg: Config, allow_unresolved: bool = False, **case: float) -> Any:
    """One run of :func:`hsrdyna.simulate` for a verification study (no progress bar):
    ``case`` its keyword arguments (``speed_kmh``, and ``wavelength_m``, ``amplitude_mm`` for a
    sinusoid). ``allow_unresolved``: a configuration beyond the resolution limits (e.g. a
    workflow test's coarse time step) runs anyway, with a warning."""
    from hsrdyna.simulation import simulate

    if allow_unresolved:
        cfg = cfg.replace({"solver.allow_unresolved": True})
    return simulate(cfg, progress=False, **case)


def convergence_ladder(cfg: Config) -> tuple[tuple[float, float], ...]:
    """(time step [s], fine element size [m]) of the refinement ladder, coarse to fine.

    The default is the third entry, the refined reference the last (dt/4, h/2).
    """
    dt0, h0 = cfg.solver.time_step, cfg.track.mesh.fine_element_size
    return ((2 * dt0, h0), (dt0, 2 * h0), (dt0, h0), (dt0 / 2, h0), (dt0 / 4, h0 / 2))


def convergence_case(
    cfg: Config, case: VerificationCase, tolerance: float = CONVERGENCE_TOLERANCE
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """DAF convergence of one case in time step and element size.

    Parameters
    ----------
    cfg : Config
        The default settings.
    case : VerificationCase
        The case.
    tolerance : float
        Bound on the DAF difference, default vs refined [1].

    Returns
    -------
    comparison : DataFrame
        Comparison rows (:data:`~.tables.COMPARISON_COLUMNS`) of wheels 1 and 4, default vs
        the finest rung of the ladder.
    ladder : DataFrame
        One row per rung: ``speed_kmh, wavelength_m, amplitude_mm, time_step [s],
        fine_element_size [m], daf_1, daf_4, contact_loss_fraction_1 [1], wall_s [s]`` (the
        wall time of that run, the only column that is not reproducible).
    """
    import pandas as pd

    ladder = convergence_ladder(cfg)
    results, rows = {}, []
    for dt, h in ladder:
        c = cfg.replace(
            {
                "solver.time_step": dt,
                "track.mesh.fine_element_size": h,
                "track.mesh.coarse_element_size": max(1.0, h),
                # the ladder's coarse rungs are the point of the study: run them even where
                # they break a resolution limit (docs/limits.md)
                "solver.allow_unresolved": True,
            }
        )
        t = time.perf_counter()
        ds = run_case(c, **case.kwargs)
        results[(dt, h)] = ds
        rows.append(
            {
                **case.kwargs,
                "time_step": dt,
                "fine_element_size": h,
                "daf_1": float(ds.daf.sel(wheel=1)),
                "daf_4": float(ds.daf.sel(wheel=4)),
                "contact_loss_fraction_1": float(ds.contact_loss_fraction.sel(wheel=1)),
                "wall_s": time.perf_counter() - t,
            }
        )
    default, refined = results[ladder[2]], results[ladder[-1]]
    comparison = [
        comparison_row(
            case.kwargs,
            w,
            float(default.daf.sel(wheel=w)),
            float(refined.daf.sel(wheel=w)),
            tolerance,
        )
        for w in (1, 4)
    ]
    return pd.DataFrame(comparison), pd.DataFrame(rows)


def window_vs_fixed_case(cfg: Config, case: VerificationCase) -> pd.DataFrame:
    """The moving window against one long fixed mesh at the same dt, for one case.

    Returns
    -------
    DataFrame
        Comparison rows (:data:`~.tables.COMPARISON_COLUMNS`; default = window, refined =
        fixed mesh) of every wheel, with ``rms_force_diff_rel_P0`` (RMS over time of the
        contact-force difference / P0 [1]) and ``rms_tolerance``.
    """
    import pandas as pd

    win = run_case(cfg, **case.kwargs)
    fix = run_case(cfg.replace({"solver.mode": "fixed"}), **case.kwargs)
    p0 = float(win.static_wheel_load[0])
    rms = np.sqrt(((win.contact_force - fix.contact_force) ** 2).mean("time")) / p0
    rows = [
        comparison_row(
            case.kwargs,
            int(w),
            float(win.daf.sel(wheel=w)),
            float(fix.daf.sel(wheel=w)),
            WINDOW_DAF_TOLERANCE,
            rms_force_diff_rel_P0=float(rms.sel(wheel=w)),
            rms_tolerance=WINDOW_RMS_TOLERANCE,
        )
        for w in win.wheel.values
    ]
    return pd.DataFrame(rows)


def window_variants(cfg: Config) -> dict[str, dict[str, float]]:
    """Name -> overrides of the window-parameter variants of :func:`window_parameters_case`.

    A shorter window or margin shows how much margin the default has; a longer one, and a
    halved re-injection interval, are refinements. The shorter window needs a shorter end
    margin to leave room for the fine zone.
    """
    m, s = cfg.track.mesh, cfg.solver
    return {
        "window_length x2": {"track.mesh.window_length": 2 * m.window_length},
        "window_length x0.75": {
            "track.mesh.window_length": 0.75 * m.window_length,
            "track.mesh.end_margin": 10.0,
        },
        "reinjection_interval x2": {"solver.reinjection_interval": 2 * s.reinjection_interval},
        "reinjection_interval x0.5": {"solver.reinjection_interval": s.reinjection_interval / 2},
        "fine_zone_margin x2": {"track.mesh.fine_zone_margin": 2 * m.fine_zone_margin},
        "fine_zone_margin x0.5": {"track.mesh.fine_zone_margin": m.fine_zone_margin / 2},
    }


def window_parameters_case(cfg: Config, case: VerificationCase) -> pd.DataFrame:
    """Largest DAF change over the wheels when one window parameter is varied, for one case.

    Returns
    -------
    DataFrame
        One row per variant of :func:`window_variants`: ``speed_kmh, wavelength_m,
        amplitude_mm, variant, max_daf_rel_diff [1], tolerance [1]``.
    """
    import pandas as pd

    ref = run_case(cfg, **case.kwargs)
    rows = []
    for name, overrides in window_variants(cfg).items():
        ds = run_case(cfg.replace(overrides), **case.kwargs)
        rows.append(
            {
                **case.kwargs,
                "variant": name,
                "max_daf_rel_diff": float(np.abs(ds.daf / ref.daf - 1).max()),
                "tolerance": WINDOW_PARAMETER_TOLERANCE,
            }
        )
    return pd.DataFrame(rows)
