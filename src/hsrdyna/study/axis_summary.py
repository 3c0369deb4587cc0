"""The Markdown summary of a study over other axes (``results/NAME/summary.md``).

The paper's study has its headline numbers (:mod:`hsrdyna.study.summary`) and a seed study
its statistics beside Eisenmann's factor (:mod:`hsrdyna.study.seeds`). Every other study — an
axis over any config key, or a random, measured or perfect track over speed only — gets this
summary: what the grid is, and for each combination of its axes other than the speed the
largest DAF over its speeds and wheels, where it occurs, and whether a wheel lost contact;
then the critical speed of its soils (:mod:`hsrdyna.study.critical`).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from hsrdyna.fileio import atomic_write
from hsrdyna.markdown import markdown_table
from hsrdyna.study.table import read_daf_table

if TYPE_CHECKING:
    import pandas as pd

    from hsrdyna.config import Config

__all__ = ["axis_summary_markdown", "write_axis_summary"]


def _axis_columns(df: pd.DataFrame) -> list[str]:
    """The table's axis columns other than the speed, in the table's order."""
    axes = list(df.columns[: list(df.columns).index("wheel")])
    return [c for c in axes if c != "speed_kmh"]


def _fmt(value: object) -> str:
    return f"{value:g}" if isinstance(value, int | float) else str(value)


def axis_summary_markdown(df: pd.DataFrame, title: str = "hsrdyna study summary") -> str:
    """The summary of a study table that is neither the paper's study nor a seed study.

    Parameters
    ----------
    df : pandas.DataFrame
        The study table (:func:`hsrdyna.study.read_daf_table`): axis columns, ``speed_kmh``,
        ``wheel``, ``daf`` [1], ``min_contact_force_N`` [N], ``contact_loss``.
    title : str
        The first heading.

    Returns
    -------
    str
        Markdown: the grid, then one row per combination of the axes other than the speed
        (the largest DAF over speeds and wheels, its speed and wheel, the smallest contact
        force over the combination and the number of its cases with a loss of contact), then
        the overall largest DAF.
    """
    if "wheel" not in df.columns or "speed_kmh" not in df.columns or df.empty:
        raise ValueError("the study table has no rows with speed_kmh and wheel columns")
    axes = _axis_columns(df)
    speeds = sorted(df["speed_kmh"].unique())
    cases = df[[*axes, "speed_kmh"]].drop_duplicates()
    grid = [
        f"{len(speeds)} speeds ({speeds[0]:g} to {speeds[-1]:g} km/h)"
        if len(speeds) > 1
        else f"1 speed ({speeds[0]:g} km/h)"
    ]
    for col in axes:
        values = sorted(df[col].dropna().unique())
        noun = "value" if len(values) == 1 else "values"
        grid.append(f"{len(values)} {noun} of {col} ({', '.join(_fmt(v) for v in values)})")
    lines = [
        f"# {title}",
        "",
        f"Grid: {' x '.join(grid)} = {len(cases)} cases.",
        "DAF = max_t f(t) / P0 over the whole run, P0 the static wheel load; wheel 1 = front.",
        "",
        "## Largest DAF of each combination (over its speeds and wheels)",
        "",
    ]
    groups = df.groupby(axes, dropna=False, sort=True) if axes else [((), df)]
    rows = []
    for key, part in groups:
        key = key if isinstance(key, tuple) else (key,)
        top = part.loc[part["daf"].idxmax()]
        lost = part.loc[part["contact_loss"].astype(bool), "speed_kmh"].nunique()
        n = len(part[["speed_kmh"]].drop_duplicates())
        rows.append(
            [
                *(_fmt(v) for v in key),
                f"{float(top['daf']):.3f}",
                f"{float(top['speed_kmh']):g}",
                f"{int(top['wheel'])}",
                f"{float(part['min_contact_force_N'].min()) / 1e3:.1f}",
                f"{lost} of {n}",
            ]
        )
    header = [*axes, "max DAF", "at speed [km/h]", "wheel", "min contact force [kN]"]
    lines += markdown_table([*header, "speeds with contact loss"], rows).split("\n")
    top = df.loc[df["daf"].idxmax()]
    where = ", ".join(f"{c} = {_fmt(top[c])}" for c in axes)
    lines += [
        "",
        f"Largest DAF of the study: {float(top['daf']):.3f} (wheel {int(top['wheel'])}, "
        f"{float(top['speed_kmh']):g} km/h{', ' + where if where else ''}).",
        "The DAF against speed and against each numeric axis: `figures/`.",
    ]
    return "\n".join(lines) + "\n"


def write_axis_summary(table: str | Path, output: str | Path, cfg: Config | None = None) -> str:
    """The "summary" step of a study over other axes: write :func:`axis_summary_markdown`
    of the study table ``table`` to ``output`` (atomically); with the study's ``cfg``, the
    critical speed of each of its soils is added beside its highest speed. Returns the text."""
    title = "hsrdyna study summary"
    if cfg is not None and cfg.study.name:
        title = f"hsrdyna study {cfg.study.name}: summary"
    text = axis_summary_markdown(read_daf_table(table), title)
    if cfg is not None:
        from hsrdyna.study.critical import critical_speed_lines, critical_speed_rows

        text += "\n" + "\n".join(critical_speed_lines(critical_speed_rows(cfg))) + "\n"
    atomic_write(output, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    return text
