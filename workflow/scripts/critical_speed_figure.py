"""Draw the critical speed against one soil axis of the study (PNG and PDF)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.plot.critical_speed import draw_critical_speed_figure  # noqa: E402

draw_critical_speed_figure(
    snakemake.input["json"],  # noqa: F821
    snakemake.params["key"],  # noqa: F821
    [snakemake.output["png"], snakemake.output["pdf"]],  # noqa: F821
)
