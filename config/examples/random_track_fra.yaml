# Example study: the DAF over random tracks of the FRA classes 4, 5 and 6 (one-sided PSD of
# Lei & Noda 2002), 100-400 km/h, 20 independent tracks (seeds) per case; the DAF statistics
# over the seeds (results/random_track_fra/daf_stats.parquet), their figure against speed
# beside Eisenmann's factor and a summary. Run it with
#   snakemake --cores 2 --configfile config/examples/random_track_fra.yaml
# The FRA classes describe conventional-speed track and are far rougher than a high-speed
# line: over 1-50 m the standard deviation is 9.2 mm (class 4), 5.7 mm (class 5) and about
# 2.3 mm (class 6), against 1.6 / 2.6 mm for the German high-speed spectrum at low / high
# interference (config/examples/random_track.yaml). At high speed the wheels of classes 4
# and 5 lose contact: the DAF is then that of the impact after the loss.
#
# Cost: 3 classes x 7 speeds x 20 seeds = 420 cases; the same reductions as
# random_track.yaml (20 m random zone, time step 1e-4 s) so that it runs in a few minutes.
irregularity:
  kind: random
  random:
    spectrum: fra
    track_class: 5
    wavelength_min: 1.0           # m
    wavelength_max: 50.0          # m
    harmonics: 2000
    start: 20.0                   # m
    length: 20.0                  # m (default 100 m)
    taper: 5.0                    # m
solver:
  time_step: 1.0e-4               # s (default 5e-5 s)
output:
  sample_interval: 1.0e-3         # s
  snapshot_times: []              # s
study:
  name: random_track_fra
  speeds_kmh: [100, 150, 200, 250, 300, 350, 400]
  batch_size: 20
  axes:
    irregularity.random.track_class: [4, 5, 6]
    irregularity.random.seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17,
                               18, 19]
