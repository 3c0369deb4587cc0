"""Toy aggregation: peak displacement per case, in one NetCDF file."""

import os
import sys

import xarray as xr

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (injected by Snakemake)

peaks = []
job_ids = []
for path in snakemake.input["cases"]:  # noqa: F821
    with xr.open_dataset(path, engine="scipy") as ds:
        peaks.append(abs(ds["displacement"]).max().expand_dims(case=[ds.attrs["case"]]))
        job_ids.append(ds.attrs["slurm_job_id"])
summary = xr.concat(peaks, dim="case").to_dataset(name="peak_displacement")
summary.attrs["case_slurm_job_ids"] = ",".join(job_ids)
summary.attrs["aggregate_slurm_job_id"] = os.environ.get("SLURM_JOB_ID", "")
summary.to_netcdf(snakemake.output["summary"], engine="scipy")  # noqa: F821
