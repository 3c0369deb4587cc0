# hsrdyna parametric study: speed x wavelength x amplitude (x any config key of study.axes)
# -> one NetCDF per case -> DAF table, summary and Figures 3-6. How to run it, rerun
# semantics, batching and what to do after a crash: docs/workflow.md.
import sys

from snakemake.utils import min_version, validate

from hsrdyna.study import workflow_config_data

min_version("8.20")


# next to the Snakefile, not in the working directory (`-d` may be elsewhere)
configfile: f"{workflow.basedir}/config/config.yaml"


# Snakemake read the config files as YAML 1.1 (8e7 a string, 010 an octal, a repeated key
# kept silently): read them again with the package's YAML 1.2 reader, merged as Snakemake
# merges them, so that a file means the same here as to `hsrdyna --config`.
_CONFIG = workflow_config_data(
    workflow.configfiles,
    workflow.config_settings.configfiles,
    workflow.config_settings.config,
    workflow.config_settings.replace_workflow_config,
    sys.argv,
)
config.clear()
config.update(_CONFIG)


report: "workflow/report/workflow.rst"


# common.smk validates the config with the package (errors name the key), checks every case
# of the grid with the model and every existing case file, before any job runs
include: "workflow/rules/common.smk"


# set_default=False: the package has filled the defaults already (CFG in common.smk), and
# Snakemake's default filling fails on the schema's boolean subschemas (the per-kind
# `then: {properties: {KEY: false}}` of the defect and flat entries)
validate(config, "config/schema.yaml", set_default=False)


include: "workflow/rules/solve.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/critical_speed.smk"
include: "workflow/rules/stats.smk"
include: "workflow/rules/repro.smk"
include: "workflow/rules/verification.smk"


onstart:
    # compile the time-stepping kernel once, before parallel jobs would each do it
    from hsrdyna.kernels.loader import prepare_kernels

    prepare_kernels()
    if SKIPPED:
        print(SKIPPED, file=sys.stderr)


rule all:
    default_target: True
    input:
        CASE_FILES,
        str(LAYOUT.table_parquet),
        PAPER_OUTPUTS,
        STATS_OUTPUTS,
        AXIS_FIGURES,
        AXIS_SUMMARY,
        RECEIVER_TABLE if RECEIVER_STUDY else [],
        RECEIVER_FIGURES,
        CRITICAL_SPEED_OUTPUTS,
