"""Collect the per-wheel DAF of every case into results/daf.parquet and results/daf.csv."""

import logging
import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(asctime)s %(message)s")

from hsrdyna import study  # noqa: E402

df = study.make_table(
    snakemake.input["cases"],  # noqa: F821
    snakemake.output["parquet"],  # noqa: F821
    snakemake.output["csv"],  # noqa: F821
    study.config_from_physics(snakemake.params["physics"]),  # noqa: F821
)
print(f"{len(df)} rows", file=sys.stderr)
