"""Join the per-case and per-setting verification tables into docs/data/*.csv."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna.verification.tables import concat_tables, write_table  # noqa: E402

for name, path in snakemake.output.items():  # noqa: F821
    parts = snakemake.input[name]  # noqa: F821
    df = concat_tables(parts)
    write_table(df, path)
    print(f"{path}: {len(df)} rows from {len(parts)} files", file=sys.stderr)
