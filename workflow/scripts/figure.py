"""Draw one of Figures 3-6 (params.figure) as PNG and PDF."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821, SIM115

from hsrdyna import figures, study  # noqa: E402

params = snakemake.params  # noqa: F821
number = int(params["figure"])
if number == 3:
    fig = figures.figure3(study.open_case(snakemake.input["case"]))  # noqa: F821
elif number == 4:
    ds = study.open_case(snakemake.input["case"])  # noqa: F821
    fig = figures.figure4(ds, snapshot_time=float(params["snapshot_time"]))
elif number == 5:
    df = study.read_daf_table(snakemake.input["table"])  # noqa: F821
    fig = figures.figure5(df, amplitude_mm=float(params["amplitude_mm"]))
elif number == 6:
    df = study.read_daf_table(snakemake.input["table"])  # noqa: F821
    fig = figures.figure6(df, wavelength_m=float(params["wavelength_m"]))
else:
    raise ValueError(f"no figure {number}")
out = snakemake.output  # noqa: F821
figures.save_figure(fig, [out["png"], out["pdf"]])
