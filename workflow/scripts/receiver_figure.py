"""Draw receiver_vdb against distance and speed with the criterion line."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.plot.receivers import main  # noqa: E402

table = snakemake.input["table"]  # noqa: F821
out = str(snakemake.output["png"]).removesuffix(".png")  # noqa: F821
main(["--study", table, "--output", out])
