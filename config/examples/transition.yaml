# A bridge approach on discrete track: the track stiffness rises 1:4 over a 10 m transition
# in three steps (every stiffness of the rail seat - pad, ballast, subgrade - times 1.75,
# 2.5, 3.25, then 4 on the bridge from x = 40 to 60 m). The figure docs/figures/transition.png
# (contact force along the track through it) is drawn by
#   python3 benchmarks/discrete_figures.py transition
# A study over the default grid runs with
#   snakemake --cores 2 --configfile config/examples/transition.yaml
# Its files go to results/transition/ (study.name).
study: {name: transition}
track:
  support: discrete
  mesh:
    fine_element_size: 0.3
  sections:
    - {start: 30.0, end: 33.3, sleepers: {pad_stiffness: 1.1375e+8, ballast_stiffness: 2.410625e+8, subgrade_stiffness: 1.35625e+8}}
    - {start: 33.3, end: 36.6, sleepers: {pad_stiffness: 1.625e+8, ballast_stiffness: 3.44375e+8, subgrade_stiffness: 1.9375e+8}}
    - {start: 36.6, end: 40.0, sleepers: {pad_stiffness: 2.1125e+8, ballast_stiffness: 4.476875e+8, subgrade_stiffness: 2.51875e+8}}
    - {start: 40.0, end: 60.0, sleepers: {pad_stiffness: 2.6e+8, ballast_stiffness: 5.51e+8, subgrade_stiffness: 3.1e+8}}
irregularity:
  # a short rough zone before the approach, so that the force through the transition shows
  # the stiffness change (and the sleeper passing) rather than the irregularity
  rough_start: 12.0
  rough_length: 5.0
solver:
  reinjection_interval: 1.2
