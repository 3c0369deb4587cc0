"""The verification report: Markdown sections (:mod:`hsrdyna.verification.sections`, each
rendered from its template) and figures from the check results.

:func:`gather` runs the closed-form checks of :mod:`.checks` and reads the tables of the
solver studies from a data folder into one :class:`VerificationData`; :func:`build_report`
turns it into Markdown, each section from its own named data; :func:`render_report` writes
the Markdown and the figures; :func:`write_report` does all of it for ``hsrdyna verify``.
Every table states its tolerance and PASS/FAIL. Nothing rendered is timed or random, so the
report changes only when the code, the configuration or the tables do.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from hsrdyna.config.loader import Config
from hsrdyna.fileio import atomic_write
from hsrdyna.markdown import markdown_table, render_template
from hsrdyna.physics.vehicle import half_vehicle
from hsrdyna.verification import tables
from hsrdyna.verification.beam_checks import (
    MovingLoadCheck,
    ReceptanceCheck,
    WinklerCheck,
    moving_load_check,
    receptance_check,
    winkler_check,
)
from hsrdyna.verification.discrete import DISCRETE_FILES, DiscreteCheck, discrete_check
from hsrdyna.verification.sections import (
    Section,
    convergence_section,
    discrete_section,
    mark,
    moving_load_section,
    number,
    receptance_section,
    td_fd_section,
    tracks_section,
    trains_section,
    vehicle_section,
    window_section,
    winkler_section,
)
from hsrdyna.verification.solver_checks import (
    BoundCheck,
    ComparisonCheck,
    TdFdCheck,
    bound_check,
    comparison_check,
)
from hsrdyna.verification.track_checks import TracksCheck, tracks_check
from hsrdyna.verification.trains import TRAINS_TABLE
from hsrdyna.verification.vehicle_checks import VehicleCheck, vehicle_check

__all__ = [
    "REPORT_NAME",
    "FIGURE_FILES",
    "Section",
    "VerificationData",
    "gather",
    "build_report",
    "render_report",
    "write_report",
    "winkler_section",
    "moving_load_section",
    "receptance_section",
    "vehicle_section",
    "td_fd_section",
    "convergence_section",
    "window_section",
    "tracks_section",
    "discrete_section",
    "markdown_table",
    "mark",
    "number",
]

#: file names of the report and its figures (in :mod:`hsrdyna.verification.tables`, a light
#: module the workflow reads without importing the checks)
REPORT_NAME = tables.REPORT_NAME
FIGURE_FILES = tables.FIGURE_FILES


@dataclass(frozen=True, eq=False)
class VerificationData:
    """Everything the report shows, by name.

    Attributes
    ----------
    winkler, moving_load, receptance, vehicle : check results
        The closed-form checks.
    td_fd : TdFdCheck or None
        Time domain vs frequency domain; None when not produced (``td_fd_note`` says why).
    convergence, window : ComparisonCheck or None
        The DAF convergence and window-vs-fixed tables; None when the file is absent.
    ladder : DataFrame or None
        The convergence ladder (information).
    window_parameters : BoundCheck or None
        The window-parameter table (information).
    paths : mapping
        Table file name (:mod:`.tables`) -> the path shown in the report.
    static_wheel_load : float
        P0 [N].
    tracks : TracksCheck or None
        The real-track kinds (section 8); None when its convergence table is absent.
    discrete : DiscreteCheck or None
        The discrete track (section 9).
    trains : DataFrame or None
        The table of the trains' checks (section 10, ``hsrdyna verify-trains``); None when
        its file is absent.
    """

    winkler: WinklerCheck
    moving_load: MovingLoadCheck
    receptance: ReceptanceCheck
    vehicle: VehicleCheck
    td_fd: TdFdCheck | None
    td_fd_note: str
    convergence: ComparisonCheck | None
    ladder: pd.DataFrame | None
    window: ComparisonCheck | None
    window_parameters: BoundCheck | None
    paths: Mapping[str, str]
    static_wheel_load: float
    tracks: TracksCheck | None = None
    discrete: DiscreteCheck | None = None
    trains: pd.DataFrame | None = None


def gather(
    cfg: Config,
    paths: Mapping[str, str | Path],
    td_fd: TdFdCheck | None = None,
    td_fd_note: str = "Not produced in this run (`--no-time-domain`).",
) -> VerificationData:
    """Run the closed-form checks and read the study tables.

    Parameters
    ----------
    cfg : Config
        The configuration checked.
    paths : mapping
        Table name (:data:`.tables.DATA_FILES`) -> its path; a table not given, or whose
        file does not exist, is shown as not yet produced.
    td_fd : TdFdCheck, optional
        The time-domain check, if produced.
    td_fd_note : str
        What section 5 says when ``td_fd`` is None.
    """
    names = (*tables.DATA_FILES, TRAINS_TABLE)
    shown = {name: Path(paths.get(name, name)).as_posix() for name in names}

    def read(name: str) -> pd.DataFrame | None:
        path = paths.get(name)
        return tables.read_table(path) if path is not None and Path(path).exists() else None

    conv, ladder = read(tables.CONVERGENCE_DAF), read(tables.CONVERGENCE_LADDER)
    win, params = read(tables.WINDOW_VS_FIXED), read(tables.WINDOW_PARAMETERS)
    tracks_conv = read(tables.TRACKS_CONVERGENCE)
    tracks = (
        None
        if tracks_conv is None
        else tracks_check(
            cfg, tracks_conv, read(tables.TRACKS_DIPPED_JOINT), read(tables.TRACKS_WHEEL_FLAT)
        )
    )
    return VerificationData(
        winkler=winkler_check(cfg),
        moving_load=moving_load_check(cfg),
        receptance=receptance_check(cfg),
        vehicle=vehicle_check(cfg),
        td_fd=td_fd,
        td_fd_note=td_fd_note,
        convergence=None if conv is None else comparison_check(conv),
        ladder=ladder,
        window=None if win is None else comparison_check(win),
        window_parameters=(
            None
            if params is None
            else bound_check(params, "max_daf_rel_diff", "tolerance", decides=False)
        ),
        paths=shown,
        static_wheel_load=half_vehicle(cfg.vehicle, cfg.scenario.gravity).static_wheel_load,
        tracks=tracks,
        discrete=discrete_check(cfg, paths),
        trains=read(TRAINS_TABLE),
    )


# --------------------------------------------------------------------------------------------
def build_report(
    data: VerificationData,
    generator: str,
    version: str,
    config_note: str = "Built-in default configuration",
    figures: Mapping[str, str] | None = None,
) -> str:
    """The report's Markdown.

    Parameters
    ----------
    data : VerificationData
        What to show.
    generator : str
        The command that generates the report (shown in its header).
    version : str
        hsrdyna's version.
    config_note : str
        Which configuration the checks ran with.
    figures : mapping, optional
        Section name (:data:`FIGURE_FILES` keys) -> image path relative to the report.
    """
    fig = figures or {k: f"figures/{v}" for k, v in FIGURE_FILES.items()}
    sections = [
        winkler_section(data.winkler, fig["winkler"]),
        moving_load_section(data.moving_load, fig["moving_load"]),
        receptance_section(data.receptance),
        vehicle_section(data.vehicle),
        td_fd_section(data.td_fd, fig["td_fd"], data.td_fd_note),
        convergence_section(data.convergence, data.ladder, data.paths),
        window_section(data.window, data.window_parameters, data.paths),
        tracks_section(data.tracks, data.paths, fig),
    ]
    if data.discrete is not None:
        sections.append(discrete_section(data.discrete))
    if data.trains is not None:
        sections.append(trains_section(data.trains, data.paths[TRAINS_TABLE]))
    summary = markdown_table(
        ["section", "result"],
        [[s.title, "not yet produced" if s.passed is None else mark(s.passed)] for s in sections],
    )
    return render_template(
        "hsrdyna.verification",
        "report",
        generator=generator,
        version=version,
        config_note=config_note,
        static_wheel_load=data.static_wheel_load,
        summary=summary,
        sections="\n".join(f"## {s.title}\n\n{s.body}" for s in sections),
    )


def render_report(
    data: VerificationData,
    outdir: str | Path,
    generator: str,
    config_note: str = "Built-in default configuration",
) -> Path:
    """Write ``<outdir>/verification.md`` and its figures under ``<outdir>/figures/``.

    The time-domain figure is drawn only when ``data.td_fd`` is present. Returns the report.
    """
    from hsrdyna import __version__
    from hsrdyna.plot.save import save_figure
    from hsrdyna.verification.figures import (
        moving_load_figure,
        td_fd_figure,
        tracks_flat_figure,
        tracks_p2_figure,
        winkler_figure,
    )

    outdir = Path(outdir)
    figdir = outdir / "figures"
    figures = {"winkler": winkler_figure(data.winkler)}
    figures["moving_load"] = moving_load_figure(data.moving_load)
    if data.td_fd is not None:
        figures["td_fd"] = td_fd_figure(data.td_fd)
    if data.tracks is not None and data.tracks.dipped_joint is not None:
        figures["tracks_p2"] = tracks_p2_figure(data.tracks)
    if data.tracks is not None and data.tracks.wheel_flat is not None:
        figures["tracks_flat"] = tracks_flat_figure(data.tracks)
    for name, fig in figures.items():
        save_figure(fig, [figdir / FIGURE_FILES[name]], dpi=120)
    text = build_report(data, generator, __version__, config_note)
    return atomic_write(outdir / REPORT_NAME, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def write_report(
    outdir: str | Path = "docs", cfg: Config | None = None, time_domain: bool = True
) -> Path:
    """Regenerate ``<outdir>/verification.md`` and ``<outdir>/figures/verification_*.png``.

    Parameters
    ----------
    outdir : path
        Documentation directory; the tables of the solver studies are read from
        ``<outdir>/data/`` (sections 6, 7 and 8; absent: "not yet produced").
    cfg : Config, optional
        Configuration (default: the built-in defaults).
    time_domain : bool
        Run the time-domain comparison (section 5, minutes on one core).

    Returns
    -------
    Path
        The report written.
    """
    from hsrdyna.config.loader import load_config
    from hsrdyna.verification.time_domain import time_domain_check

    if cfg is None:
        cfg = load_config()
    outdir = Path(outdir)
    td = time_domain_check(cfg) if time_domain else None
    names = (*tables.DATA_FILES, *DISCRETE_FILES, TRAINS_TABLE)
    data = gather(cfg, {name: outdir / "data" / name for name in names}, td_fd=td)
    return render_report(data, outdir, f"hsrdyna verify --outdir {outdir.as_posix()}")
