"""Toy solver: a damped oscillator stepped with explicit floating point, one case per job.

The result depends on the case index only, so a SLURM run and a local run must agree
bitwise. The SLURM job id (if any) goes into the attributes, never into the data.
"""

import os
import sys

import numpy as np
import xarray as xr

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (injected by Snakemake)

case = snakemake.wildcards["case"]  # noqa: F821
n_steps = int(snakemake.params["n_steps"])  # noqa: F821
index = int(case.removeprefix("case"))
dt_s = 1e-3
omega_rad_s = 2 * np.pi * (1.0 + index)
x, v = 1.0, 0.0
xs = np.empty(n_steps)
for i in range(n_steps):
    a = -(omega_rad_s**2) * x - 0.1 * v
    v += a * dt_s
    x += v * dt_s
    xs[i] = x
ds = xr.Dataset(
    {"displacement": ("time", xs, {"units": "m"})},
    coords={"time": ("time", dt_s * np.arange(n_steps), {"units": "s"})},
    attrs={
        "case": case,
        "slurm_job_id": os.environ.get("SLURM_JOB_ID", ""),
        "host": os.uname().nodename,
    },
)
ds.to_netcdf(snakemake.output["case"], engine="scipy")  # noqa: F821
