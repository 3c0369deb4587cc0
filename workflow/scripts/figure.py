"""Draw one of Figures 3-6 (params.figure, with params.options) as PNG and PDF."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.plot import paper as figures  # noqa: E402

figures.draw_figure(
    snakemake.params["figure"],  # noqa: F821
    snakemake.input["source"],  # noqa: F821
    [snakemake.output["png"], snakemake.output["pdf"]],  # noqa: F821
    **snakemake.params["options"],  # noqa: F821
)
