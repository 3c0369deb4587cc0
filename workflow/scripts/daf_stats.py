"""Write results/NAME/daf_stats.parquet and .csv: the DAF statistics over the seeds."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna import study  # noqa: E402
from hsrdyna.config.loader import config_from_dict  # noqa: E402

stats = study.make_stats(
    snakemake.input["table"],  # noqa: F821
    snakemake.output["parquet"],  # noqa: F821
    snakemake.output["csv"],  # noqa: F821
    config_from_dict(snakemake.params["config"]),  # noqa: F821
)
print(f"{len(stats)} rows", file=sys.stderr)
