"""Discrete track: join the window-vs-fixed tables; the smooth rail at V/s (one study)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.config.loader import config_from_dict  # noqa: E402
from hsrdyna.verification.discrete import sleeper_passing_check  # noqa: E402
from hsrdyna.verification.tables import concat_tables, write_table  # noqa: E402

write_table(concat_tables(snakemake.input["window"]), snakemake.output["discrete_window"])  # noqa: F821
table = sleeper_passing_check(config_from_dict(snakemake.params["config"]))  # noqa: F821
write_table(table, snakemake.output["discrete_sleeper_passing"])  # noqa: F821
print(table.to_string(index=False), file=sys.stderr)
