"""Solve one batch of study cases: one NetCDF file per named output (case_00, case_01, ...),
and the study table's values of those files (output rows, hsrdyna.study.rows)."""

import logging
import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(asctime)s %(message)s")

from hsrdyna import study  # noqa: E402

outputs = snakemake.output  # noqa: F821
cfg = study.config_from_physics(snakemake.params["physics"])  # noqa: F821
study.solve_case_files(
    cfg,
    [outputs[name] for name in outputs.keys() if name != "rows"],
    keep_going=True,
    rows=outputs["rows"],
)
