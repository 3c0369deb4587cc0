"""Time domain vs frequency domain at one discretisation setting."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.config.loader import config_from_dict  # noqa: E402
from hsrdyna.verification.settings import settings_from_dict  # noqa: E402
from hsrdyna.verification.tables import write_table  # noqa: E402
from hsrdyna.verification.time_domain import td_fd_setting  # noqa: E402

params = snakemake.params  # noqa: F821
table = td_fd_setting(
    config_from_dict(params["config"]),
    settings_from_dict(params["settings"]),
    params["fine_element_size"],
    params["time_step_factor"],
)
write_table(table, snakemake.output["table"])  # noqa: F821
print(table.to_string(index=False), file=sys.stderr)
