# ICE3 / Velaro E (AVE S-103) intermediate coach (coaches 2, 3, 6, 7), full-vehicle values.
# Source: J. M. Goicolea (2014), "Simplified mechanical description of AVE S-103 - ICE3 Velaro
# E high speed train", Universidad Politecnica de Madrid, https://oa.upm.es/43946/ ; values as
# used by the TTB-2D toolbox (D. Cantero, file TrainProp_AVE_S103_ICE3_Velaro_E_C2367.m), its
# per-side suspension values doubled to whole-vehicle values here.
# Car length: bogie centres 17.375 m + 2 x 3.7 m overhang = 24.775 m (TTB-2D).
# Wheel radius: 0.46 m (new 920 mm wheel; not in the source: hsrdyna's default, an assumption).
# Pick it with:  hsrdyna run --config config/vehicles/ice3_intermediate.yaml --speed-kmh 300 ...
# (add --set train.cars=8 for a train of eight such cars).
vehicle:
  car_body_mass: 47800.0          # [kg]
  car_body_pitch_inertia: 1.957888e+6  # [kg m^2]
  bogie_mass: 3500.0              # [kg], one bogie
  bogie_pitch_inertia: 1715.0     # [kg m^2]
  wheelset_mass: 1800.0           # [kg]
  primary_stiffness: 2.4e+6       # [N/m] per wheelset
  primary_damping: 2.0e+4         # [N s/m] per wheelset
  secondary_stiffness: 7.0e+5     # [N/m] per bogie
  secondary_damping: 4.0e+4       # [N s/m] per bogie
  bogie_half_distance: 8.6875     # Lc [m]: bogie centres 17.375 m apart
  wheelbase_half: 1.25            # Lt [m]: wheelbase 2.5 m
  wheel_radius: 0.46              # [m] (assumed, see above)
train:
  car_length: 24.775              # [m] between car centres
