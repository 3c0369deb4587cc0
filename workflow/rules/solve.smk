# Solver batches. A batch is one speed and one chunk of at most study.batch_size
# (wavelength, amplitude) pairs (hsrdyna.study.pair_chunks). One rule per chunk, generated in
# the loop below, gives each batch its explicit list of case files as outputs, with the speed
# a wildcard: adding a speed adds jobs and changes none of the existing ones; a changed
# physics section (params.physics) reruns every case.
for _k, _chunk in enumerate(CHUNKS):

    rule:
        name:
            f"solve_{_k}"
        output:
            **chunk_outputs(_chunk),
        log:
            f"logs/solve_{_k}/speed_kmh~{{speed_kmh}}.log",
        benchmark:
            f"{LAYOUT.benchmarks}/solve_{_k}/speed_kmh~{{speed_kmh}}.tsv"
        group:
            "solve"
        resources:
            mem_mb=SOLVE_MEM_MB,
            runtime=lambda wc, _chunk=_chunk: runtime_min(
                hs.chunk_cases(float(wc.speed_kmh), _chunk)
            ),
        params:
            physics=PHYSICS,
        message:
            f"Solving {len(_chunk)} cases (chunk {_k}) at {{wildcards.speed_kmh}} km/h"
        script:
            "../scripts/solve_batch.py"
