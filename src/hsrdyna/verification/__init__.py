"""Verification: every independent reference beside the code that it checks.

Modules, in the order data flows through them:

- :mod:`~hsrdyna.verification.settings` - what the solver studies run (cases, the
  time-domain grid and its refinements); :func:`read_settings` for a YAML file.
- :mod:`~hsrdyna.verification.tables` - the tables' file names and the column contract of
  the comparison tables (:data:`COMPARISON_COLUMNS`), CSV read/write.
- :mod:`~hsrdyna.verification.studies` - the solver studies behind the tables: DAF
  convergence in dt and mesh, moving window vs fixed mesh, window parameters (one case each).
- :mod:`~hsrdyna.verification.time_domain` - time domain vs frequency domain: harmonic fit,
  one table per discretisation setting.
- :mod:`~hsrdyna.verification.checks` - the checks as pure functions returning frozen
  dataclasses of tables, tolerances and pass flags: Winkler vs FE, moving load vs Frýba,
  receptance, vehicle eigenfrequencies, time vs frequency domain, the study tables.
- :mod:`~hsrdyna.verification.figures` - the report's figures (matplotlib only here).
- :mod:`~hsrdyna.verification.timoshenko_reference` - an independent time-domain solution of
  the vehicle on a Timoshenko rail (linear elements, fixed mesh, its own Newmark and contact),
  to check the solver's Timoshenko path (tests/test_timoshenko_reference.py).
- :mod:`~hsrdyna.verification.report` - Markdown sections from the named check results, and
  the report file (:func:`write_report`).

Nothing above ``report`` imports it or matplotlib. The workflow (``snakemake --cores 2
verification``, rules in ``workflow/rules/verification.smk``) runs the studies into
``docs/data/*.csv`` and renders ``docs/verification.md``; :func:`write_report` regenerates the
report from existing tables.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hsrdyna.config.loader import Config
    from hsrdyna.verification.beam_checks import fe_static_deflection  # noqa: F401
    from hsrdyna.verification.settings import (  # noqa: F401
        VerificationCase,
        VerificationSettings,
        read_settings,
    )
    from hsrdyna.verification.tables import COMPARISON_COLUMNS  # noqa: F401
    from hsrdyna.verification.time_domain import (  # noqa: F401
        fit_harmonic,
        td_fd_comparison,
        time_domain_amplitudes,
    )
    from hsrdyna.verification.vehicle_checks import hand_eigenfrequencies  # noqa: F401

#: where each public name lives; imported on first use (PEP 562), so that the workflow, which
#: reads only the settings and the file names, does not import the checks (scipy.signal, ...)
_MODULE_OF = {
    "fe_static_deflection": "hsrdyna.verification.beam_checks",
    "VerificationCase": "hsrdyna.verification.settings",
    "VerificationSettings": "hsrdyna.verification.settings",
    "read_settings": "hsrdyna.verification.settings",
    "COMPARISON_COLUMNS": "hsrdyna.verification.tables",
    "fit_harmonic": "hsrdyna.verification.time_domain",
    "td_fd_comparison": "hsrdyna.verification.time_domain",
    "time_domain_amplitudes": "hsrdyna.verification.time_domain",
    "hand_eigenfrequencies": "hsrdyna.verification.vehicle_checks",
}


def __getattr__(name: str) -> object:
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


__all__ = [
    "COMPARISON_COLUMNS",
    "VerificationCase",
    "VerificationSettings",
    "fe_static_deflection",
    "fit_harmonic",
    "hand_eigenfrequencies",
    "read_settings",
    "td_fd_comparison",
    "time_domain_amplitudes",
    "write_report",
]


def write_report(
    outdir: str | Path = "docs", cfg: Config | None = None, time_domain: bool = True
) -> Path:
    """Regenerate ``<outdir>/verification.md`` and ``<outdir>/figures/verification_*.png``.

    The tables of the solver studies are read from ``<outdir>/data/`` (sections 6 and 7); the
    closed-form checks run here, and the time-domain comparison (section 5, minutes on one
    core) too unless ``time_domain`` is False. See :func:`.report.write_report`.

    Parameters
    ----------
    outdir : path
        Documentation directory.
    cfg : Config, optional
        Configuration (default: the built-in defaults).
    time_domain : bool
        Run the time-domain comparison.

    Returns
    -------
    Path
        The report written.
    """
    from hsrdyna.verification import report

    return report.write_report(outdir, cfg, time_domain)
