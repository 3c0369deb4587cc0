# Ground-borne vibration beside the line: an eight-car ICE3 / Velaro E train (the vehicle of
# config/examples/ice3_pass.yaml) at 300 km/h over 300 m of German-low random track (seed 0)
# on discrete supports, and four receivers at x = 170 m, y = 8, 16, 32 and 64 m from the
# centreline on the default soil (a half-space, C_s = 250 m/s, c_min = 233 m/s: V / c_min =
# 0.36 < ground.max_speed_ratio = 0.4). Sources: every sleeper the train passes over whole
# (ground.source_zone null). Measured run time: see docs/examples.md.
#
# Made the figure docs/figures/ground_vibration.png with:
#   hsrdyna run --config config/examples/ground_vibration.yaml --speed-kmh 300 --output gv.nc
#   hsrdyna receivers-figure gv.nc --output docs/figures/ground_vibration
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
  sample_interval: 1.0e-3         # s: 1 kHz, above the soil table's 100 Hz
  snapshot_times: []
ground:
  receivers:
    - {x: 170.0, y: 8.0}
    - {x: 170.0, y: 16.0}
    - {x: 170.0, y: 32.0}
    - {x: 170.0, y: 64.0}
