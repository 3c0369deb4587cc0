"""Draw the DAF statistics over the seeds against speed (PNG and PDF)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.plot.daf_speed import draw_stats_figure  # noqa: E402

draw_stats_figure(
    snakemake.input["stats"],  # noqa: F821
    [snakemake.output["png"], snakemake.output["pdf"]],  # noqa: F821
)
