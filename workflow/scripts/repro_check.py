"""Compare the recomputed sample with the study's case files bitwise; fail on a difference."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna import study  # noqa: E402

pairs = list(zip(snakemake.input["study"], snakemake.input["repro"], strict=True))  # noqa: F821
try:
    lines = study.repro_check(pairs)
except study.ReproError as exc:  # names each case and variable; show it beside the log too
    print(exc, file=sys.stderr)
    print(exc, file=sys.__stderr__)
    raise
text = "reproducibility check: all variables bitwise identical\n" + "\n".join(lines) + "\n"
print(text, file=sys.stderr)
Path(snakemake.output["report"]).write_text(text)  # noqa: F821
