# Solver batches, one rule each (solve_0, solve_1, ...), generated in the loop below from the
# cases whose files are missing (hsrdyna.study.batches: at most study.batch_size cases, the
# cases of one speed and one set of extra-axis values outside irregularity kept together,
# since they run in one batched kernel), and the study table's values of its files (output
# rows, read by the table step instead of opening each file). A finished case is never part
# of a batch again: adding an axis value, a deleted file or a failed neighbour runs only the
# missing cases. Each case file is written atomically; with the workflow's default profile
# (profiles/default: keep-incomplete) a failed batch keeps the cases it finished.
for _k, _batch in enumerate(BATCHES):

    rule:
        name:
            f"solve_{_k}"
        output:
            **{f"case_{i:02d}": str(LAYOUT.case(c)) for i, c in enumerate(_batch)},
            # the study table's values of these files (hsrdyna.study.rows), last: Snakemake
            # touches the outputs in order, leaving it newer than the case files
            rows=str(hs.rows_file([LAYOUT.case(c) for c in _batch])),
        log:
            f"{LOGS}/solve/{batch_label(_batch)}.log",
        benchmark:
            f"{LAYOUT.benchmarks}/solve/{batch_label(_batch)}.tsv"
        # the longest batches first, so that no core waits for a long one at the end
        priority: batch_priority(_batch)
        group:
            "solve"
        resources:
            mem_mb=SOLVE_MEM_MB,
            runtime=runtime_min(_batch),
        params:
            physics=PHYSICS,
        message:
            f"Solving {len(_batch)} cases from {_batch[0].label()}"
        script:
            "../scripts/solve_batch.py"
