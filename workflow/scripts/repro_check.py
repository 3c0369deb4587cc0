"""Compare the recomputed sample with the study's case files bitwise; fail on a difference."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna import study  # noqa: E402

pairs = list(zip(snakemake.input["study"], snakemake.input["repro"], strict=True))  # noqa: F821
try:
    lines = study.write_repro_report(pairs, snakemake.output["report"])  # noqa: F821
except study.ReproError as exc:  # names each case and variable; show it beside the log too
    print(exc, file=sys.stderr)
    print(exc, file=sys.__stderr__)
    raise
print("\n".join(lines), file=sys.stderr)
