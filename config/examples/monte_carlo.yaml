# A Monte-Carlo study at scale: 31 speeds x 100 seeds of German-low random track (the
# random_track.yaml settings), 3100 cases. Each job solves the 100 seeds of one speed in the
# batched kernel. Run it with
#   snakemake --cores 2 --configfile config/examples/monte_carlo.yaml
# Results in results/monte_carlo/ (daf_stats: mean, std and quantiles over the seeds).
# docs/performance.md gives the wall time measured on 2 cores and the projection to a cluster.
irregularity:
  kind: random
  random:
    spectrum: german
    level: low
    wavelength_min: 1.0           # m
    wavelength_max: 50.0          # m
    harmonics: 2000
    start: 20.0                   # m
    length: 20.0                  # m
    taper: 5.0                    # m
solver:
  time_step: 1.0e-4               # s
output:
  sample_interval: 1.0e-3         # s (thinned histories; the DAF uses every step)
  snapshot_times: []              # s
study:
  name: monte_carlo
  speeds_kmh: [100, 110, 120, 130, 140, 150, 160, 170, 180, 190, 200, 210, 220, 230, 240, 250,
               260, 270, 280, 290, 300, 310, 320, 330, 340, 350, 360, 370, 380, 390, 400]
  batch_size: 100
  axes:
    irregularity.random.seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17,
                               18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33,
                               34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49,
                               50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65,
                               66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80, 81,
                               82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97,
                               98, 99]
