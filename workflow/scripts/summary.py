"""Write results/summary.md: DAF at the base case for two amplitudes, resonant speeds."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna import study  # noqa: E402

text = study.write_summary(
    snakemake.input["table"],  # noqa: F821
    snakemake.input["base"],  # noqa: F821
    snakemake.output["summary"],  # noqa: F821
    critical=snakemake.input["critical"],  # noqa: F821
)
print(text, file=sys.stderr)
