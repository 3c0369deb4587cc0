"""Figures of the track on the soil: rail displacement against speed, and the dynamic
amplification of the coupled solution beside the one-way model.

matplotlib is imported inside the functions (the package does not need it otherwise).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["critical_speed_figure", "amplification_figure"]


def critical_speed_figure(report: Mapping[str, Any], *, title: str | None = None) -> Any:
    """Largest downward rail displacement against speed, critical speed and ``c_min`` marked.

    Parameters
    ----------
    report : mapping
        The :func:`hsrdyna.soil.moving_load.critical_speed_report` object: ``speed_kmh``,
        ``rail_displacement_max_m`` (positive = downward), ``critical_speed_kmh``,
        ``c_min_m_s``.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        Displacement in mm against speed in km/h; vertical lines at the critical speed (of one
        load) and at ``c_min`` (converted to km/h).
    """
    from matplotlib.figure import Figure

    v = np.asarray(report["speed_kmh"], dtype=float)
    u = np.asarray(report["rail_displacement_max_m"], dtype=float) * 1e3
    vcr = float(report["critical_speed_kmh"])
    cmin = float(report["c_min_m_s"]) * 3.6
    fig = Figure(figsize=(7, 4), layout="tight")
    ax = fig.subplots()
    ax.plot(v, u, "o-", ms=3, lw=1.2, label="track on the soil (static wheel loads)")
    ax.axvline(vcr, color="C3", ls="--", lw=1, label=f"critical speed {vcr:.0f} km/h")
    ax.axvline(cmin, color="k", ls=":", lw=1, label=f"$c_{{min}}$ = {cmin:.0f} km/h")
    ax.set_xlabel("train speed [km/h]")
    ax.set_ylabel("largest downward rail displacement [mm]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    return fig


def amplification_figure(
    curves: Sequence[Mapping[str, Any]],
    *,
    speed_ratio_marks: Sequence[tuple[float, str]] = (),
) -> Any:
    """Dynamic amplification of the rail displacement against ``V / c_min``, coupled solution
    beside the one-way model, and what the one-way model misses.

    Parameters
    ----------
    curves : sequence of mappings
        One per soil: ``label``, ``speed_ratio`` (``V / c_min``), ``coupled`` and ``one_way``
        (amplification = displacement / its value at the lowest speed, [1]).
    speed_ratio_marks : sequence of (float, str)
        Vertical lines at these ``V / c_min`` with their labels (e.g. the one-way receivers'
        limit ``ground.max_speed_ratio``).

    Returns
    -------
    matplotlib.figure.Figure
        Left: amplification (solid: coupled, dashed: one-way). Right: the one-way model's
        shortfall ``1 - A_one_way / A_coupled`` [%].
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 4.2), layout="tight")
    ax1, ax2 = fig.subplots(1, 2)
    for i, c in enumerate(curves):
        r = np.asarray(c["speed_ratio"], dtype=float)
        a = np.asarray(c["coupled"], dtype=float)
        b = np.asarray(c["one_way"], dtype=float)
        ax1.plot(r, a, "-", color=f"C{i}", lw=1.5, label=f"{c['label']}: track on the soil")
        ax1.plot(r, b, "--", color=f"C{i}", lw=1.2, label=f"{c['label']}: one-way (Kelvin only)")
        ax2.plot(r, 100 * (1 - b / a), "-", color=f"C{i}", lw=1.5, label=c["label"])
    for ax in (ax1, ax2):
        ax.set_xlabel("$V / c_{min}$")
        ax.grid(alpha=0.3)
        for j, (r, text) in enumerate(speed_ratio_marks):
            ax.axvline(r, color="k", ls=(":", "-.", "--")[j % 3], lw=1, label=text)
    ax1.set_ylabel("rail displacement / its value at low speed [1]")
    ax1.legend(fontsize=7)
    ax2.set_ylabel("one-way model misses  $1 - A_{one\\,way} / A_{coupled}$ [%]")
    ax2.legend(fontsize=8)
    return fig
