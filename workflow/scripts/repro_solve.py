"""Recompute the reproducibility sample, in reverse order, into results/repro/."""

import logging
import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(asctime)s %(message)s")

from hsrdyna import study  # noqa: E402

# reverse order: a case must not depend on what the same process solved before it
paths = [snakemake.output[name] for name in snakemake.output.keys()][::-1]  # noqa: F821
cases = [study.parse_case_path(path) for path in paths]
study.run_cases(study.config_from_physics(snakemake.params["physics"]), cases, paths)  # noqa: F821
