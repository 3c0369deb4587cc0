# The study table and the summary (the summary only for the paper's study, without extra axes).


rule daf_table:
    input:
        cases=CASE_FILES,
    output:
        parquet=str(LAYOUT.table_parquet),
        csv=report(
            str(LAYOUT.table_csv), caption="../report/daf.rst", category="Tables"
        ),
    log:
        f"{LOGS}/daf_table/daf_table.log",
    benchmark:
        f"{LAYOUT.benchmarks}/daf_table/daf_table.tsv"
    localrule: True
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        # every case file is checked against it (hsrdyna.study.check_case_file), and it is
        # stored in the Parquet metadata (provenance)
        physics=PHYSICS,
    message:
        f"Collecting the DAF of {len(CASE_FILES)} cases into the study table"
    script:
        "../scripts/daf_table.py"


if PAPER_STUDY:

    rule summary:
        input:
            table=rules.daf_table.output.parquet,
            base=BASE_FILE,
            # the critical speed of the soil (rule critical_speeds, hsrdyna.study.critical):
            # computed beside the solver jobs, not after the table
            critical=str(LAYOUT.critical_speeds),
        output:
            summary=str(LAYOUT.summary),
        log:
            f"{LOGS}/summary/summary.log",
        localrule: True
        resources:
            mem_mb=1000,
            runtime=5,
        message:
            "Writing the headline numbers to {output.summary}"
        script:
            "../scripts/summary.py"


# The receivers' table beside the DAF table (a study with ground.receivers).
RECEIVER_STUDY = bool(CFG.ground.receivers)
RECEIVER_TABLE = [
    str(LAYOUT.results / "receivers.parquet"),
    str(LAYOUT.results / "receivers.csv"),
]

if RECEIVER_STUDY:

    rule receiver_table:
        input:
            cases=CASE_FILES,
        output:
            parquet=RECEIVER_TABLE[0],
            csv=RECEIVER_TABLE[1],
        log:
            f"{LOGS}/receiver_table/receiver_table.log",
        localrule: True
        resources:
            mem_mb=1000,
            runtime=10,
        message:
            f"Collecting the receivers of {len(CASE_FILES)} cases into the receivers table"
        script:
            "../scripts/receiver_table.py"
