"""Write results/NAME/critical_speeds.json: the critical speed of each soil of the study."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.config.loader import config_from_dict  # noqa: E402
from hsrdyna.study.critical import write_critical_speeds  # noqa: E402

rows = write_critical_speeds(
    config_from_dict(snakemake.params["config"]),  # noqa: F821
    snakemake.output["json"],  # noqa: F821
)
print(rows, file=sys.stderr)
