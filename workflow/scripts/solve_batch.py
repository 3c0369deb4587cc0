"""Solve one batch of study cases; one NetCDF file per named output (case_00, case_01, ...)."""

import logging
import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(asctime)s %(message)s")

from hsrdyna import study  # noqa: E402

speed_kmh = float(snakemake.wildcards["speed_kmh"])  # noqa: F821
paths = [snakemake.output[name] for name in snakemake.output.keys()]  # noqa: F821
cases = [study.parse_case_path(path) for path in paths]
if any(case.speed_kmh != speed_kmh for case in cases):
    raise ValueError(f"batch at {speed_kmh} km/h got cases {cases}")
study.run_cases(study.config_from_physics(snakemake.params["physics"]), cases, paths)  # noqa: F821
