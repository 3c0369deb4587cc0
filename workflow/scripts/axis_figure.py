"""Draw the DAF against one extra axis of the study (PNG and PDF)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.plot.daf_speed import draw_axis_figure  # noqa: E402

draw_axis_figure(
    snakemake.input["table"],  # noqa: F821
    snakemake.params["key"],  # noqa: F821
    [snakemake.output["png"], snakemake.output["pdf"]],  # noqa: F821
)
