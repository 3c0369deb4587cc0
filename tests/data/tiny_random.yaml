# A tiny random-track study with a seed axis for the workflow tests: 2 speeds x 3 seeds of the
# German high-speed spectrum (low interference) on a short random zone, a coarse time step and
# thinned time histories. Keys left out take config/config.yaml's values.
irregularity:
  kind: random
  random:
    start: 12.0                   # m (wheel 1 starts at 10.85 m)
    length: 6.0                   # m (tapers 2 m each end)
    taper: 2.0                    # m
    wavelength_min: 1.0           # m
    wavelength_max: 20.0          # m
    harmonics: 200
scenario:
  run_out: 1.0                    # m
solver:
  time_step: 2.0e-4               # s
output:
  sample_interval: 1.0e-3         # s
  snapshot_times: [0.2]           # s
study:
  name: tiny_random
  speeds_kmh: [200, 300]
  batch_size: 3
  repro_sample: 2
  axes:
    irregularity.random.seed: [0, 1, 2]
