"""Write results/NAME/summary.md of a study over other axes: the largest DAF of each
combination of its axes, and the critical speed of its soils."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna import study  # noqa: E402
from hsrdyna.config.loader import config_from_dict  # noqa: E402

text = study.write_axis_summary(
    snakemake.input["table"],  # noqa: F821
    snakemake.output["summary"],  # noqa: F821
    config_from_dict(snakemake.params["config"]),  # noqa: F821
)
print(text, file=sys.stderr)
