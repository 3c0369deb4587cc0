# An eight-car ICE3 / Velaro E train (intermediate coaches, config/vehicles/ice3_intermediate.yaml)
# passing an observation point at x = 150 m over 300 m of German-low random track (seed 0) at
# 300 km/h, on discrete track (rail pads, sleepers every 0.6 m, ballast and subgrade: the
# defaults of track.sleepers; 0.2 m elements, so that the 1 m shortest wavelength spans 4). The
# ground force is the subgrade force of the sleeper nearest to the point. hsrdyna run: 12.4 s
# and 272 MB (2026-12-15, one case, machine shared with other jobs).
#
# Made the figures in docs/figures/ with:
#   hsrdyna run --config config/examples/ice3_pass.yaml --speed-kmh 300 --output ice3_pass.nc
#   python -m hsrdyna.plot.ground_pass ice3_pass.nc --point 150 --output docs/figures/ice3_pass
vehicle:
  car_body_mass: 47800.0
  car_body_pitch_inertia: 1.957888e+6
  bogie_mass: 3500.0
  bogie_pitch_inertia: 1715.0
  wheelset_mass: 1800.0
  primary_stiffness: 2.4e+6
  primary_damping: 2.0e+4
  secondary_stiffness: 7.0e+5
  secondary_damping: 4.0e+4
  bogie_half_distance: 8.6875
  wheelbase_half: 1.25
  wheel_radius: 0.46
track:
  support: discrete
  mesh:
    fine_element_size: 0.2        # m: three elements per sleeper bay (4 per 1 m wavelength)
solver:
  reinjection_interval: 1.2       # m: the window shifts by two bays
train:
  cars: 8
  car_length: 24.775
irregularity:
  kind: random
  random: {spectrum: german, level: low, seed: 0, start: 20.0, length: 300.0}
output:
  observation_points: [150.0]
  snapshot_times: []
