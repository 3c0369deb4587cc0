# Example study: the DAF over random tracks of the German high-speed spectrum (low and high
# interference), 100-400 km/h, 20 independent tracks (seeds) per case; the DAF statistics over
# the seeds (results/random_track/daf_stats.parquet), their figure against speed beside
# Eisenmann's factor and a summary. Run it with
#   snakemake --cores 2 --configfile config/examples/random_track.yaml
# The FRA classes 4/5/6 are the sister study config/examples/random_track_fra.yaml: a study is
# a product grid of its axes, and the German spectrum takes `level` while FRA takes
# `track_class` (null for German), so the two families cannot share one grid.
#
# Cost: 2 levels x 7 speeds x 20 seeds = 280 cases. To run in a few minutes on 2 cores the
# random zone is 20 m (the default is 100 m; taper 5 m each end) and the time step 1e-4 s
# (twice the default; still >= 20 steps per shortest period up to 400 km/h, docs/limits.md).
# The statistics are then those of the largest force over 20 m of track (a longer zone gives
# larger maxima), and wavelengths above ~20 m enter only partly.
irregularity:
  kind: random
  random:
    spectrum: german
    level: low
    wavelength_min: 1.0           # m
    wavelength_max: 50.0          # m
    harmonics: 2000
    start: 20.0                   # m
    length: 20.0                  # m (default 100 m)
    taper: 5.0                    # m
solver:
  time_step: 1.0e-4               # s (default 5e-5 s)
output:
  sample_interval: 1.0e-3         # s (thinned histories; the DAF uses every step)
  snapshot_times: []              # s
study:
  name: random_track
  speeds_kmh: [100, 150, 200, 250, 300, 350, 400]
  batch_size: 20
  axes:
    irregularity.random.level: [low, high]
    irregularity.random.seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17,
                               18, 19]
