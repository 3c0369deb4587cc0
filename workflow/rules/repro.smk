# Reproducibility: `snakemake repro` recomputes study.repro_sample cases (an even spread over
# the sorted grid, hsrdyna.study.repro_cases) in one job, in reverse order, into
# results/repro/, and compares every variable bitwise with the study's files. Recompute after
# a finished check with `snakemake repro --forcerun repro_solve`.


rule repro_solve:
    output:
        **{f"case_{i:02d}": str(LAYOUT.repro_case(c)) for i, c in enumerate(REPRO)},
    log:
        f"{LOGS}/repro_solve/repro_solve.log",
    benchmark:
        f"{LAYOUT.benchmarks}/repro_solve/repro_solve.tsv"
    resources:
        mem_mb=SOLVE_MEM_MB,
        runtime=runtime_min(REPRO),
    params:
        physics=PHYSICS,
    message:
        f"Recomputing {len(REPRO)} sample cases into {LAYOUT.repro}"
    script:
        "../scripts/repro_solve.py"


rule repro_check:
    input:
        study=[str(LAYOUT.case(c)) for c in REPRO],
        repro=[str(LAYOUT.repro_case(c)) for c in REPRO],
    output:
        report=str(LAYOUT.repro_report),
    log:
        f"{LOGS}/repro_check/repro_check.log",
    localrule: True
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Comparing the recomputed cases bitwise with the study's files"
    script:
        "../scripts/repro_check.py"


rule repro:
    input:
        rules.repro_check.output.report,
    localrule: True
    message:
        "Reproducibility check passed"
