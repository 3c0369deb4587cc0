# The source paper's passenger car (hsrdyna's built-in defaults), full-vehicle values.
# Source: the HSR-dyna paper's vehicle table (as in docs/model.md, "Parameters"); the model
# halves every value (one rail).
# Pick it with:  hsrdyna run --config config/vehicles/paper.yaml --speed-kmh 200 ...
vehicle:
  car_body_mass: 24000.0          # [kg]
  car_body_pitch_inertia: 1.34e+6 # [kg m^2]
  bogie_mass: 3040.0              # [kg], one bogie
  bogie_pitch_inertia: 3930.0     # [kg m^2]
  wheelset_mass: 2003.0           # [kg]
  primary_stiffness: 1.4e+6       # [N/m] per wheelset
  primary_damping: 1.2e+5         # [N s/m] per wheelset
  secondary_stiffness: 4.5e+5     # [N/m] per bogie
  secondary_damping: 4.0e+4       # [N s/m] per bogie
  bogie_half_distance: 9.35       # Lc [m]
  wheelbase_half: 1.5             # Lt [m]
  wheel_radius: 0.46              # [m]
train:
  car_length: 25.0                # [m] between car centres (not given by the paper)
