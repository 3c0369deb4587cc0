# hsrdyna study configuration: the docs/model.md §8 defaults, SI units unless a key says
# otherwise. Every key is documented (description, default, allowed range) in
# config/schema.yaml. Vehicle values are full-vehicle values; the model halves them.
vehicle:
  car_body_mass: 24000.0          # kg
  car_body_pitch_inertia: 1.34e+6 # kg m^2 (assumed, TGV-class car)
  bogie_mass: 3040.0              # kg
  bogie_pitch_inertia: 3930.0     # kg m^2 (assumed)
  wheelset_mass: 2003.0           # kg
  primary_stiffness: 1.4e+6       # N/m
  primary_damping: 1.2e+5         # N s/m
  secondary_stiffness: 4.5e+5     # N/m
  secondary_damping: 4.0e+4       # N s/m
  bogie_half_distance: 9.35       # m (TGV bogie spacing 18.7 m)
  wheelbase_half: 1.5             # m (TGV bogie wheelbase 3.0 m)
  wheel_radius: 0.46              # m
track:
  rail:                           # UIC60
    youngs_modulus: 2.1e+11       # Pa
    second_moment_of_area: 3.055e-5  # m^4
    mass_per_length: 60.34        # kg/m
  foundation:                     # per rail
    stiffness: 6.0e+7             # N/m^2
    damping: 6.0e+4               # N s/m^2
  mesh:
    window_length: 60.0           # m
    fine_element_size: 0.25       # m (convergence study; the paper used 0.5)
    coarse_element_size: 1.0      # m
    fine_zone_margin: 16.0        # m (window study, docs/verification.md)
    end_margin: 15.0              # m
contact:
  hertz_constant: null            # N/m^1.5; null -> Zhai's formula (8.6e10 for R = 0.46 m)
irregularity:
  kind: sinusoidal
  rough_start: 20.0               # m
  rough_length: 25.0              # m
  end_at_zero_crossing: true      # trim to whole half wavelengths: no step at the end
scenario:
  run_out: 5.0                    # m past the rough zone for the trailing wheel
  gravity: 9.81                   # m/s^2
solver:
  time_step: 5.0e-5               # s
  newmark_alpha: 0.25
  newmark_delta: 0.5
  tolerance: 1.0e-10              # relative to P0
  max_iterations: 50
  mode: window                    # window | fixed
  reinjection_interval: 1.0       # m
output:
  sample_interval: 2.5e-4         # s (every 5th step); the DAF uses every step
  snapshot_times: [0.55]          # s
  snapshot_spacing: 0.1           # m
study:
  speeds_kmh: [100, 110, 120, 130, 140, 150, 160, 170, 180, 190, 200, 210, 220, 230, 240, 250,
               260, 270, 280, 290, 300, 310, 320, 330, 340, 350, 360, 370, 380, 390, 400]
  wavelengths_m: [0.5, 1.0, 1.5, 2.0]
  amplitudes_mm: [0.25, 0.5, 0.75, 1.0]
  batch_size: 128                 # cases per solver job: 8 speeds of 16 cases (4 jobs)
  repro_sample: 4
