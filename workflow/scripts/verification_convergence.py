"""One case of the DAF convergence study: the comparison rows and the refinement ladder."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.config.loader import config_from_dict  # noqa: E402
from hsrdyna.verification.settings import VerificationCase  # noqa: E402
from hsrdyna.verification.studies import convergence_case  # noqa: E402
from hsrdyna.verification.tables import write_table  # noqa: E402

cfg = config_from_dict(snakemake.params["config"])  # noqa: F821
case = VerificationCase(**snakemake.params["case"])  # noqa: F821
comparison, ladder = convergence_case(cfg, case)
write_table(comparison, snakemake.output["comparison"])  # noqa: F821
write_table(ladder, snakemake.output["ladder"])  # noqa: F821
print(comparison.to_string(index=False), file=sys.stderr)
