"""Collect the receivers' measures of every case into results/receivers.parquet and .csv."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.study.receivers import write_receiver_table  # noqa: E402

df = write_receiver_table(
    snakemake.input["cases"],  # noqa: F821
    snakemake.output["parquet"],  # noqa: F821
    snakemake.output["csv"],  # noqa: F821
)
print(f"{len(df)} rows", file=sys.stderr)
