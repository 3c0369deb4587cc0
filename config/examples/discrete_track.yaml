# The default study on discrete track: the rail on rail pads at sleepers every 0.6 m, each
# rail seat a pad - sleeper - ballast - ballast mass - subgrade chain (Zhai, Wang & Lin 2004,
# the track.sleepers defaults). Run it with
#   snakemake --cores 2 --configfile config/examples/discrete_track.yaml
# (or one case: hsrdyna run --config config/examples/discrete_track.yaml --speed-kmh 300
#  --wavelength-m 1 --amplitude-mm 0.5).
# Its files go to results/discrete_track/ (study.name).
study: {name: discrete_track}
track:
  support: discrete
  mesh:
    # a rail node at every sleeper: the spacing must be a whole multiple of the fine element
    # (0.6, 0.3, 0.2, 0.15 m, ...); two elements per bay give the pinned-pinned frequency
    # within 0.4 % and the sleeper-passing force within 0.05 % of h/2 (docs/verification.md)
    fine_element_size: 0.3
solver:
  # the window shifts by whole sleeper bays (two bays)
  reinjection_interval: 1.2
