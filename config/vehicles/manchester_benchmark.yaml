# The Manchester benchmark passenger vehicle, vertical parameters, full-vehicle values.
# Source: S. Iwnicki (1998), "Manchester benchmarks for rail vehicle simulation", Vehicle
# System Dynamics 30(3-4), 295-313, doi:10.1080/00423119808969454. Values as transcribed by
# the TTB-2D toolbox (D. Cantero, file TrainProp_Manchester_BenchMark.m), its per-side
# suspension values (primary 1.2e6 N/m and 4e3 N s/m per axlebox, secondary 4.3e5 N/m and
# 2e4 N s/m per side) doubled to whole-vehicle values here.
# Uncertain: these were not checked against the 1998 paper itself (not available here); the
# benchmark's suspensions are 3-D elements of which only the vertical rates are used, and the
# primary damping (4 kN s/m per axlebox) is low for a passenger bogie. Car length 25 m: bogie
# centres 19 m + 2 x 3 m overhang (TTB-2D). Wheel radius 0.46 m (benchmark wheel diameter
# 0.92 m).
# Pick it with:  hsrdyna run --config config/vehicles/manchester_benchmark.yaml ...
vehicle:
  car_body_mass: 32000.0          # [kg]
  car_body_pitch_inertia: 1.97e+6 # [kg m^2]
  bogie_mass: 2615.0              # [kg], one bogie
  bogie_pitch_inertia: 1476.0     # [kg m^2]
  wheelset_mass: 1813.0           # [kg]
  primary_stiffness: 2.4e+6       # [N/m] per wheelset
  primary_damping: 8.0e+3         # [N s/m] per wheelset
  secondary_stiffness: 8.6e+5     # [N/m] per bogie
  secondary_damping: 4.0e+4       # [N s/m] per bogie
  bogie_half_distance: 9.5        # Lc [m]: bogie centres 19 m apart
  wheelbase_half: 1.28            # Lt [m]: wheelbase 2.56 m
  wheel_radius: 0.46              # [m]
train:
  car_length: 25.0                # [m] between car centres
