"""Where a study's files live: the one place that names every path under the results folder.

The Snakemake rules (``workflow/rules/common.smk``) and the ``hsrdyna study-*`` subcommands
both take their paths from :class:`StudyLayout`, so the two can never disagree.

Every study has its own folder: the default study (``study.name: null``) lives in ``results/``
itself, as it always has; a study named ``NAME`` in ``results/NAME/`` (its logs in
``logs/NAME/``), so studies with other physics sit side by side (:meth:`StudyLayout.of`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from hsrdyna.study.cases import Case

if TYPE_CHECKING:
    from hsrdyna.config.params import StudyParams

__all__ = ["RESULTS", "LOGS", "StudyLayout", "FIGURE_NAMES", "FIGURE_FORMATS", "STATS_FIGURE"]

#: Default results folder, relative to the working directory.
RESULTS = "results"
#: Default folder of the workflow's job logs.
LOGS = "logs"

#: File stems of the figures under ``results/figures/``.
FIGURE_NAMES: dict[int, str] = {
    3: "fig3_rail_displacement",
    4: "fig4_contact_force_rail",
    5: "fig5_daf_wavelength",
    6: "fig6_daf_amplitude",
}

#: File stem of the figure of the seed statistics against speed.
STATS_FIGURE = "daf_stats_speed"

#: Formats every figure is written in (file suffixes).
FIGURE_FORMATS: tuple[str, ...] = ("png", "pdf")


@dataclass(frozen=True)
class StudyLayout:
    """The files of one study under its results folder ``results``.

    Attributes
    ----------
    results : Path
        The results folder (default ``results``).
    logs : Path
        The folder of the workflow's job logs (default ``logs``).
    """

    results: Path = Path(RESULTS)
    logs: Path = Path(LOGS)

    def __post_init__(self) -> None:
        object.__setattr__(self, "results", Path(self.results))
        object.__setattr__(self, "logs", Path(self.logs))

    @classmethod
    def of(cls, study: StudyParams, results: str | Path | None = None) -> StudyLayout:
        """The layout of a study: ``results/`` for the default study, ``results/NAME/`` (and
        ``logs/NAME/``) for ``study.name: NAME``.

        Parameters
        ----------
        study : StudyParams
            The ``study`` section.
        results : path, optional
            Use this results folder instead (the CLI's ``--results``); logs stay per name.
        """
        name = study.name
        logs = Path(LOGS) / name if name else Path(LOGS)
        if results is not None:
            return cls(Path(results), logs)
        return cls(Path(RESULTS) / name if name else Path(RESULTS), logs)

    @property
    def cases(self) -> Path:
        """The folder of the case files."""
        return self.results / "cases"

    def case(self, case: Case) -> Path:
        """The file of one case."""
        return case.path(self.results)

    @property
    def table_parquet(self) -> Path:
        """The study table as Parquet."""
        return self.results / "daf.parquet"

    @property
    def table_csv(self) -> Path:
        """The study table as CSV."""
        return self.results / "daf.csv"

    @property
    def summary(self) -> Path:
        """The Markdown summary of the headline numbers."""
        return self.results / "summary.md"

    @property
    def stats_parquet(self) -> Path:
        """The DAF statistics over the seeds (a study with a seed axis) as Parquet."""
        return self.results / "daf_stats.parquet"

    @property
    def stats_csv(self) -> Path:
        """The DAF statistics over the seeds as CSV."""
        return self.results / "daf_stats.csv"

    def stats_figure(self) -> list[Path]:
        """The figure of the DAF statistics against speed (one file per format)."""
        return [self.figures / f"{STATS_FIGURE}.{ext}" for ext in FIGURE_FORMATS]

    def speed_figure(self) -> list[Path]:
        """The figure of the DAF against speed per wheel (a study that is neither the paper's
        nor a seed study), one file per format."""
        return [self.figures / f"daf_vs_speed.{ext}" for ext in FIGURE_FORMATS]

    def axis_figure(self, key: str) -> list[Path]:
        """The figure of the DAF against the extra axis ``key`` (one file per format)."""
        return [self.figures / f"daf_vs_{key}.{ext}" for ext in FIGURE_FORMATS]

    @property
    def critical_speeds(self) -> Path:
        """The critical speed of each soil of a study that varies the soil (JSON)."""
        return self.results / "critical_speeds.json"

    def critical_speed_figure(self, key: str) -> list[Path]:
        """The figure of the critical speed against the soil axis ``key`` (one file per
        format)."""
        return [self.figures / f"critical_speed_vs_{key}.{ext}" for ext in FIGURE_FORMATS]

    @property
    def figures(self) -> Path:
        """The folder of Figures 3-6."""
        return self.results / "figures"

    def figure(self, number: int) -> list[Path]:
        """The files of figure ``number`` (one per :data:`FIGURE_FORMATS`)."""
        stem = FIGURE_NAMES[number]
        return [self.figures / f"{stem}.{ext}" for ext in FIGURE_FORMATS]

    @property
    def repro(self) -> Path:
        """The folder of the recomputed reproducibility sample."""
        return self.results / "repro"

    def repro_case(self, case: Case) -> Path:
        """The recomputed file of one sample case."""
        return case.path(self.repro)

    @property
    def repro_report(self) -> Path:
        """The report of the bitwise comparison."""
        return self.repro / "repro_check.txt"

    @property
    def benchmarks(self) -> Path:
        """The folder of Snakemake's per-job benchmark files."""
        return self.results / "benchmarks"
