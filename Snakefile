# hsrdyna parametric study: speed x wavelength x amplitude -> one NetCDF per case -> DAF table,
# summary and Figures 3-6. How to run it, rerun semantics and batching: docs/workflow.md.
from snakemake.utils import min_version, validate

min_version("8.20")


configfile: "config/config.yaml"


validate(config, "config/schema.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/solve.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/repro.smk"
include: "workflow/rules/verification.smk"


onstart:
    # compile the time-stepping kernel once, before parallel jobs would each do it
    from hsrdyna.backend import prepare_kernels

    prepare_kernels()


rule all:
    default_target: True
    input:
        rules.daf_table.output,
        rules.summary.output,
        FIGURE_FILES,
