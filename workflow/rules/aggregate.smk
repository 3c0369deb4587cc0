# The study table and the summary.


rule daf_table:
    input:
        cases=CASE_FILES,
    output:
        parquet=str(LAYOUT.table_parquet),
        csv=report(
            str(LAYOUT.table_csv), caption="../report/daf.rst", category="Tables"
        ),
    log:
        "logs/daf_table/daf_table.log",
    benchmark:
        f"{LAYOUT.benchmarks}/daf_table/daf_table.tsv"
    localrule: True
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        # stored in the Parquet metadata (provenance); the same data as the solver's params
        physics=PHYSICS,
    message:
        f"Collecting the DAF of {len(CASE_FILES)} cases into the study table"
    script:
        "../scripts/daf_table.py"


rule summary:
    input:
        table=rules.daf_table.output.parquet,
        base=BASE_FILE,
    output:
        summary=str(LAYOUT.summary),
    log:
        "logs/summary/summary.log",
    localrule: True
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Writing the headline numbers to {output.summary}"
    script:
        "../scripts/summary.py"
