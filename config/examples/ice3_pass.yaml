# An eight-car ICE3 / Velaro E train (intermediate coaches, config/vehicles/ice3_intermediate.yaml)
# passing an observation point at x = 150 m over 300 m of German-low random track (seed 0) at
# 300 km/h, on continuous track (the ground force is the foundation force over one 0.6 m bay).
#
# Made the figures in docs/figures/ with:
#   hsrdyna run --config config/examples/ice3_pass.yaml --speed-kmh 300 --output ice3_pass.nc
#   python -m hsrdyna.pass_figure ice3_pass.nc --point 150 --output docs/figures/ice3_pass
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
train:
  cars: 8
  car_length: 24.775
irregularity:
  kind: random
  random: {spectrum: german, level: low, seed: 0, start: 20.0, length: 300.0}
output:
  observation_points: [150.0]
  snapshot_times: []
