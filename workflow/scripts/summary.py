"""Write results/summary.md: DAF at the base case for two amplitudes, resonant speeds."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna import study  # noqa: E402

df = study.read_daf_table(snakemake.input["table"])  # noqa: F821
text = study.summary_markdown(df, study.open_case(snakemake.input["base"]))  # noqa: F821
Path(snakemake.output["summary"]).write_text(text)  # noqa: F821
print(text, file=sys.stderr)
