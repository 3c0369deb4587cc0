"""The critical speed of the track on the soil against a soil parameter of a study.

matplotlib is imported inside the functions.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["critical_speed_axis_figure", "draw_critical_speed_figure"]


def critical_speed_axis_figure(rows: Sequence[Mapping[str, Any]], key: str) -> Any:
    """Critical speed and ``c_min`` [km/h] against the study axis ``key``, with the study's
    highest speed.

    Parameters
    ----------
    rows : sequence of mappings
        :func:`hsrdyna.study.critical.critical_speed_rows` (``settings`` holding ``key``).
        With other soil axes too, one line per combination of their values.
    key : str
        A numeric soil axis of the study (dotted key).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    from hsrdyna.study.table import axis_column

    if not rows or any(key not in r["settings"] for r in rows):
        raise ValueError(f"key = {key!r}: not a soil axis of these rows")
    groups: dict[tuple, list[Mapping[str, Any]]] = {}
    for r in rows:
        other = tuple((k, v) for k, v in r["settings"].items() if k != key)
        groups.setdefault(other, []).append(r)
    _, unit = axis_column(key)
    fig = Figure(figsize=(6.5, 4.0), layout="tight")
    ax = fig.subplots()
    for i, (other, group) in enumerate(groups.items()):
        group = sorted(group, key=lambda r: r["settings"][key])
        x = np.array([r["settings"][key] for r in group], dtype=float)
        v = np.array(
            [np.nan if r["critical_speed_kmh"] is None else r["critical_speed_kmh"] for r in group]
        )
        c = np.array([r["c_min_m_s"] * 3.6 for r in group])
        tag = ", ".join(f"{k} = {val:g}" for k, val in other)
        suffix = f" ({tag})" if tag else ""
        ax.plot(x, v, "o-", color=f"C{i}", label=f"critical speed{suffix}")
        ax.plot(x, c, "s:", color=f"C{i}", ms=4, label=f"$c_{{min}}${suffix}")
    ax.axhline(
        rows[0]["v_max_kmh"],
        color="k",
        ls="--",
        lw=1,
        label=f"study's highest speed {rows[0]['v_max_kmh']:g} km/h",
    )
    ax.set_xlabel(f"{key} [{unit}]" if unit else key)
    ax.set_ylabel("speed [km/h]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def draw_critical_speed_figure(
    rows_json: str | Path, key: str, outputs: Sequence[str | Path]
) -> list[Path]:
    """The workflow step: draw :func:`critical_speed_axis_figure` from the rows' JSON
    (:func:`hsrdyna.study.critical.write_critical_speeds`) to ``outputs``."""
    from hsrdyna.plot.save import save_figure
    from hsrdyna.study.critical import read_critical_speeds

    return save_figure(critical_speed_axis_figure(read_critical_speeds(rows_json), key), outputs)
