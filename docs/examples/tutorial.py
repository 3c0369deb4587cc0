# %% [markdown]
# # hsrdyna tutorial: from one case to a study of your own
#
# This script is a notebook in "percent" format: every `# %%` starts a cell, and you can run
# it cell by cell in an editor that knows the format (VS Code, Spyder, PyCharm, or jupytext
# to turn it into a notebook), or as a whole:
#
#     python docs/examples/tutorial.py
#
# It writes everything into the folder `tutorial_run/` of the current directory and takes
# well under a minute on a laptop (the test suite runs it: tests/test_workflow_tutorial.py).
# To stay quick it uses a short rough zone and a coarse time step; the numbers are
# therefore rougher than the converged settings of `config/config.yaml`.

# %%
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # draw into files; delete this line to see the figures on screen
import matplotlib.pyplot as plt
import xarray as xr

import hsrdyna
from hsrdyna import study
from hsrdyna.config.yamlio import dump_yaml, read_yaml

REPO = Path(__file__).resolve().parents[2]  # the repository: Snakefile, config/
WORK = Path.cwd() / "tutorial_run"
WORK.mkdir(exist_ok=True)

# %% [markdown]
# ## 1. One case
#
# A configuration is a validated, frozen `Config`. `hsrdyna.load_config()` gives the defaults
# (the paper's vehicle and track); dotted keys override single values, and a wrong key or
# value is refused with a message naming it. Here we shorten the rough zone and coarsen the
# time step so that the case runs in about a second.

# %%
QUICK = {
    "irregularity.rough_start": 12.0,  # m: the leading wheel starts at 10.85 m
    "irregularity.rough_length": 2.0,  # m
    "scenario.run_out": 1.0,  # m past the rough zone for the trailing wheel
    "solver.time_step": 2.0e-4,  # s
    "output.sample_interval": 1.0e-3,  # s between stored samples (the DAF uses every step)
    "output.snapshot_times": [0.2],  # s
}
cfg = hsrdyna.load_config(overrides=QUICK)

# One case is one call: a speed [km/h] over a sinusoidal irregularity of wavelength [m] and
# amplitude [mm]. The result is an xarray.Dataset.
ds = hsrdyna.simulate(cfg, speed_kmh=300.0, wavelength_m=1.0, amplitude_mm=0.5)
print(ds["daf"].values)  # the dynamic amplification factor of each of the 4 wheels

# %% [markdown]
# Every variable carries its `units` and a `long_name`; the global attributes hold the case
# parameters, the solver's counts and the whole configuration the case was computed with
# (attribute `config`, YAML), so a number always traces back to its run.

# %%
force = ds["contact_force"]
print(force.attrs["long_name"], "in", force.attrs["units"])
print("time in", ds["time"].attrs["units"])
print({k: ds.attrs[k] for k in ("speed_kmh", "wavelength_m", "amplitude_mm", "n_steps")})
print(ds.attrs["config"].splitlines()[:3])

fig, ax = plt.subplots(figsize=(7, 3))
force.sel(wheel=1).plot(ax=ax)  # xarray labels the axes with long_name and units
ax.set_title("contact force of wheel 1, V = 300 km/h, λ = 1 m, a = 0.5 mm")
fig.tight_layout()
fig.savefig(WORK / "contact_force.png", dpi=100)

# %% [markdown]
# ## 2. A study of your own
#
# A study is a grid of cases that the Snakemake workflow solves, one NetCDF file per case,
# and collects into a table. Start from the shipped config, then change it:
#
# - `study.name` gives the study its own folder, `results/NAME/`, so that it never mixes
#   with (or overwrites) another study computed with other physics;
# - `study.axes` adds axes over any config key, beside the paper's speed x wavelength x
#   amplitude: here the wheelset mass;
# - a physical value that holds for the whole study: a stiffer foundation;
# - a small grid and the quick settings from above.
#
# The package's reader is used (`hsrdyna.config.yamlio.read_yaml`): it reads YAML 1.2, as the
# workflow does, so that `8e7` is a number everywhere.

# %%
config = read_yaml((REPO / "config" / "config.yaml").read_text())
config["study"].update(
    name="tutorial_wheelsets",
    speeds_kmh=[200, 400],
    wavelengths_m=[1.0],
    amplitudes_mm=[0.5],
    axes={"vehicle.wheelset_mass": [1500.0, 2500.0]},
)
config["track"]["foundation"]["stiffness"] = 8.0e7  # N/m^2 (the default is 6.0e7)
for dotted, value in QUICK.items():
    section, key = dotted.split(".")
    config[section][key] = value
my_config = WORK / "my_study.yaml"
my_config.write_text(dump_yaml(config))

# %% [markdown]
# Run it. On the command line this is
#
#     snakemake --cores 2 --configfile my_study.yaml
#
# in the repository. From Python we call the same with `subprocess`; `-d` makes Snakemake
# work in our folder, so the results land in `tutorial_run/results/tutorial_wheelsets/`.
# A second run has nothing to do; adding a mass or a speed runs only the new cases.
# (A study with extra axes gets no Figures 3-6: those draw the paper's study.)

# %%
# (fmt: skip below keeps the command and its options on the lines a reader would type)
subprocess.run(
    [sys.executable, "-m", "snakemake", "--cores", "2", "--quiet", "all",
     "-s", str(REPO / "Snakefile"), "-d", str(WORK), "--configfile", str(my_config)],
    check=True,
)  # fmt: skip
results = WORK / "results" / "tutorial_wheelsets"
print(sorted(p.relative_to(results).as_posix() for p in results.rglob("*.nc"))[:2])

# %% [markdown]
# ## 3. All cases at once
#
# Each case path names its axis values
# (`cases/vehicle.wheelset_mass~1500.0/speed_kmh~200/wavelength_m~1.0/amplitude_mm~0.5.nc`).
# `hsrdyna.study.case_coordinates` turns them into scalar coordinates of each file as it is
# opened, so `xarray.open_mfdataset` can stack all the files along a new `case` dimension.
# (The runs of different speeds have different lengths: `join="outer"` pads the shorter
# time histories with NaN.)

# %%
files = sorted((results / "cases").rglob("*.nc"))
# (fmt: skip below keeps the call's options together, as in xarray's documentation)
cases = xr.open_mfdataset(
    files, combine="nested", concat_dim="case", join="outer",
    preprocess=study.case_coordinates, decode_times=False,
)  # fmt: skip
print(cases["daf"].dims, cases["vehicle.wheelset_mass_kg"].attrs["units"])

fig, ax = plt.subplots(figsize=(6, 4))
for mass in sorted(set(cases["vehicle.wheelset_mass_kg"].values)):
    one = cases.where(cases["vehicle.wheelset_mass_kg"] == mass, drop=True)
    ax.plot(one["speed_kmh"], one["daf"].sel(wheel=1), "o-", label=f"wheelset {mass:.0f} kg")
ax.set_xlabel("speed [km/h]")
ax.set_ylabel("DAF of wheel 1 [1]")
ax.legend()
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(WORK / "daf_vs_speed.png", dpi=100)
cases.close()

# %% [markdown]
# The same numbers are in the study table, one row per case and wheel, with one column per
# axis (the unit of the key appended to its name):

# %%
table = study.read_daf_table(results / "daf.parquet")
print(table.query("wheel == 1")[["vehicle.wheelset_mass_kg", "speed_kmh", "daf"]])
