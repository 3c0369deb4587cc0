"""The critical speed of each soil of a study, beside the study's highest speed.

The critical speed (:func:`hsrdyna.soil.moving_load.critical_speed`: one unit load on the
track on the soil) depends on the soil (``soil``) and on the track's rail and foundation
(``track.rail``, ``track.foundation``). A study's soils are the distinct combinations of the
values of its axes (``study.axes``) under those keys: one soil for a study without such an
axis. Each is computed once (:func:`critical_speed_rows`), written to the study summary
(:func:`critical_speed_lines`) and, when the study varies the soil, drawn against each soil
axis (:func:`hsrdyna.plot.critical_speed.critical_speed_axis_figure`).
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hsrdyna.fileio import atomic_write
from hsrdyna.markdown import markdown_table

if TYPE_CHECKING:
    from hsrdyna.config import Config

__all__ = [
    "CRITICAL_SPEED_PREFIXES",
    "soil_axes",
    "soil_axis_figure_keys",
    "critical_speed_config",
    "critical_speed_rows",
    "critical_speed_lines",
    "write_critical_speeds",
    "read_critical_speeds",
]

#: the config keys the critical speed depends on (the soil, the rail, the rail's foundation)
CRITICAL_SPEED_PREFIXES = ("soil.", "track.rail.", "track.foundation.")


def soil_axes(cfg: Config) -> dict[str, list[Any]]:
    """The study axes (validated, :func:`hsrdyna.study.cases.study_axes`) that change the
    critical speed: keys under :data:`CRITICAL_SPEED_PREFIXES`."""
    from hsrdyna.study.cases import study_axes

    return {k: v for k, v in study_axes(cfg).items() if k.startswith(CRITICAL_SPEED_PREFIXES)}


def soil_axis_figure_keys(cfg: Config) -> list[str]:
    """The axes against which the critical speed is drawn: numeric ``soil.`` axes with at
    least two values (only a study that varies the soil gets the figure)."""
    keys = []
    for key, values in soil_axes(cfg).items():
        numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
        if key.startswith("soil.") and numeric and len(values) > 1:
            keys.append(key)
    return keys


def critical_speed_config(cfg: Config) -> dict[str, Any]:
    """What :func:`critical_speed_rows` reads of ``cfg``, as a partial config dict (the
    ``soil`` and ``track`` sections, the study's speeds and its soil axes): the workflow's
    params of rule ``critical_speeds``, so that a change of anything else reruns nothing there.
    Of the speeds only the highest is kept (``V_max``, all the rows use): adding a lower
    speed to the study does not recompute the critical speed."""
    data = cfg.to_dict()
    axes = {k: v for k, v in data["study"]["axes"].items() if k.startswith(CRITICAL_SPEED_PREFIXES)}
    return {
        "soil": data["soil"],
        "track": data["track"],
        "study": {"speeds_kmh": [max(data["study"]["speeds_kmh"])], "axes": axes},
    }


def critical_speed_rows(cfg: Config) -> list[dict[str, Any]]:
    """The critical speed of every soil of the study, once each.

    Returns
    -------
    list of dict
        One per combination of :func:`soil_axes` values (one row without such an axis):
        ``settings`` (dotted key -> value), ``critical_speed_kmh``, ``c_min_m_s``,
        ``v_max_kmh`` (the study's highest speed, ``max(study.speeds_kmh)``),
        ``v_max_over_v_cr`` and ``v_max_over_c_min`` [1], and ``note`` (why the critical
        speed is missing, e.g. no maximum inside the scanned range; else empty).
    """
    from hsrdyna.soil.moving_load import TrackOnSoil, critical_speed, lowest_wave_speed_of

    axes = soil_axes(cfg)
    v_max = float(max(cfg.study.speeds_kmh))
    rows = []
    for combo in itertools.product(*axes.values()):
        settings = dict(zip(axes, combo, strict=True))
        case_cfg = cfg.replace(settings) if settings else cfg
        track = TrackOnSoil.from_config(case_cfg)
        c_min = lowest_wave_speed_of(track.soil)
        note = ""
        try:
            v_cr = critical_speed(track, speed_range_m_s=(0.3 * c_min, 2.0 * c_min)) * 3.6
        except ValueError as exc:
            v_cr, note = None, str(exc)
        rows.append(
            {
                "settings": settings,
                "critical_speed_kmh": v_cr,
                "c_min_m_s": c_min,
                "v_max_kmh": v_max,
                "v_max_over_v_cr": None if v_cr is None else v_max / v_cr,
                "v_max_over_c_min": v_max / 3.6 / c_min,
                "note": note,
            }
        )
    return rows


def critical_speed_lines(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """The summary's section on the critical speed (Markdown lines)."""
    keys = list(rows[0]["settings"]) if rows else []
    header = [*keys, "critical speed [km/h]", "c_min [m/s]", "V_max [km/h]"]
    header += ["V_max / v_cr", "V_max / c_min"]
    table = []
    for r in rows:
        v_cr = r["critical_speed_kmh"]
        table.append(
            [
                *(f"{r['settings'][k]:g}" for k in keys),
                "n/a" if v_cr is None else f"{v_cr:.1f}",
                f"{r['c_min_m_s']:.1f}",
                f"{r['v_max_kmh']:g}",
                "n/a" if v_cr is None else f"{r['v_max_over_v_cr']:.3f}",
                f"{r['v_max_over_c_min']:.3f}",
            ]
        )
    lines = [
        "## Critical speed of the track on the soil",
        "",
        "The speed at which the rail's displacement under one moving load on the track on the "
        "soil is largest (hsrdyna critical-speed, docs/critical_speed.md), beside the study's "
        "highest speed V_max; c_min is the soil's lowest wave speed.",
        "",
        *markdown_table(header, table).split("\n"),
    ]
    for r in rows:
        if r["note"]:
            lines += ["", f"No critical speed for {r['settings'] or 'the soil'}: {r['note']}"]
    return lines


def write_critical_speeds(cfg: Config, output: str | Path) -> list[dict[str, Any]]:
    """Compute :func:`critical_speed_rows` and write them as JSON (atomically)."""
    rows = critical_speed_rows(cfg)
    text = json.dumps(rows, indent=1)
    atomic_write(output, lambda tmp: tmp.write_text(text + "\n", encoding="utf-8"))
    return rows


def read_critical_speeds(path: str | Path) -> list[dict[str, Any]]:
    """The rows written by :func:`write_critical_speeds`."""
    return json.loads(Path(path).read_text(encoding="utf-8"))
