# The study table and the summary.


rule daf_table:
    input:
        cases=CASE_FILES,
    output:
        parquet=f"{RESULTS}/daf.parquet",
        csv=report(f"{RESULTS}/daf.csv", caption="../report/daf.rst", category="Tables"),
    log:
        "logs/daf_table/daf_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/daf_table/daf_table.tsv"
    localrule: True
    conda:
        "../envs/hsrdyna.yaml"
    resources:
        mem_mb=1000,
        runtime=10,
    message:
        f"Collecting the DAF of {len(CASE_FILES)} cases into the study table"
    script:
        "../scripts/daf_table.py"


rule summary:
    input:
        table=rules.daf_table.output.parquet,
        base=BASE_FILE,
    output:
        summary=f"{RESULTS}/summary.md",
    log:
        "logs/summary/summary.log",
    localrule: True
    conda:
        "../envs/hsrdyna.yaml"
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Writing the headline numbers to {output.summary}"
    script:
        "../scripts/summary.py"
