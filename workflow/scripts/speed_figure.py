"""Draw the DAF against speed, one panel per wheel (PNG and PDF)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.plot.daf_speed import draw_speed_figure  # noqa: E402

draw_speed_figure(
    snakemake.input["table"],  # noqa: F821
    [snakemake.output["png"], snakemake.output["pdf"]],  # noqa: F821
)
