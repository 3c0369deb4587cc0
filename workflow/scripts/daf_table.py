"""Collect the per-wheel DAF of every case into results/daf.parquet and results/daf.csv."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna import study  # noqa: E402

df = study.daf_table(snakemake.input["cases"])  # noqa: F821
study.write_daf_table(df, snakemake.output["parquet"], snakemake.output["csv"])  # noqa: F821
print(f"{len(df)} rows from {len(snakemake.input['cases'])} cases", file=sys.stderr)  # noqa: F821
