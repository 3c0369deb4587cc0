# Software of every rule, for `snakemake --sdm conda`. Without --sdm the rules use the current
# environment, where `python3 -m pip install -e ".[dev]"` has installed hsrdyna and all of
# this (the README's quick start). Versions follow pyproject.toml.
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - numpy>=1.26
  - scipy>=1.11
  - pandas>=2.1
  - pyarrow>=14
  - xarray>=2024.1
  - h5netcdf>=1.3
  - matplotlib-base>=3.8
  - pyyaml>=6
  - jsonschema>=4.18
  - numba>=0.59
  - pip
  - pip:
      # hsrdyna itself, from this repository (the env file lives in workflow/envs/)
      - -e ../..
