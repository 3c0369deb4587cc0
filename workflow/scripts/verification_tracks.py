"""The real-track kinds: convergence, dipped joint vs P2, wheel flat vs speed (docs/data)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.config.loader import config_from_dict  # noqa: E402
from hsrdyna.verification.tables import write_table  # noqa: E402
from hsrdyna.verification.track_studies import (  # noqa: E402
    dipped_joint_study,
    tracks_convergence,
    wheel_flat_study,
)

cfg = config_from_dict(snakemake.params["config"])  # noqa: F821
out = snakemake.output  # noqa: F821
for name, study in (
    ("convergence", tracks_convergence),
    ("dipped_joint", dipped_joint_study),
    ("wheel_flat", wheel_flat_study),
):
    table = study(cfg)
    write_table(table, out[name])
    print(table.to_string(index=False), file=sys.stderr)
