"""One case of the moving window against one long fixed mesh."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.config.loader import config_from_dict  # noqa: E402
from hsrdyna.verification.settings import VerificationCase  # noqa: E402
from hsrdyna.verification.studies import window_vs_fixed_case  # noqa: E402
from hsrdyna.verification.tables import write_table  # noqa: E402

cfg = config_from_dict(snakemake.params["config"])  # noqa: F821
table = window_vs_fixed_case(cfg, VerificationCase(**snakemake.params["case"]))  # noqa: F821
write_table(table, snakemake.output["table"])  # noqa: F821
print(table.to_string(index=False), file=sys.stderr)
