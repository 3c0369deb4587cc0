# A tiny study for the workflow tests: 2 speeds x 1 wavelength x 2 amplitudes, a short rough
# zone, a coarse time step and thinned time histories, so that a case takes a fraction of a
# second. Keys left out take config/config.yaml's values (Snakemake merges --configfile over
# the Snakefile's configfile; lists are replaced, not merged).
irregularity:
  rough_start: 12.0               # m (wheel 1 starts at 10.85 m)
  rough_length: 2.0               # m
scenario:
  run_out: 1.0                    # m
solver:
  time_step: 2.0e-4               # s
output:
  sample_interval: 1.0e-3         # s
  snapshot_times: [0.2]           # s (the runs last 0.3 to 0.5 s)
study:
  speeds_kmh: [200, 300]
  wavelengths_m: [1.0]
  amplitudes_mm: [0.5, 1.0]
  batch_size: 2
  repro_sample: 2
