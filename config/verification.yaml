# What `snakemake --cores 2 verification` runs for the verification report (docs/verification.md).
# Every key is optional (defaults: hsrdyna.verification.settings.VerificationSettings, the values
# below). The physics, mesh and time step are those of config/config.yaml.

# (speed_kmh, wavelength_m, amplitude_mm) of the DAF convergence and moving-window studies:
# the paper's base case and the corners of the default study grid
cases:
  - [200, 1.0, 0.5]
  - [100, 0.5, 0.25]
  - [100, 0.5, 1.0]
  - [100, 2.0, 0.25]
  - [100, 2.0, 1.0]
  - [400, 0.5, 0.25]
  - [400, 0.5, 1.0]
  - [400, 2.0, 0.25]
  - [400, 2.0, 1.0]
# time domain vs frequency domain at a small amplitude (the linear regime)
td_fd_speeds_kmh: [100, 200, 300, 400]
td_fd_wavelengths_m: [0.5, 1.0, 2.0]
td_fd_amplitude_mm: 0.01
td_fd_overrides:
  irregularity.rough_length: 150.0  # m: long enough for the periodic steady state
# [fine_element_size (m), time step as a fraction of solver.time_step]: the discretisation
# sensitivity of that check (the configured mesh and time step are always run)
td_fd_sensitivity:
  - [0.5, 1.0]
  - [0.25, 1.0]
  - [0.125, 1.0]
  - [0.125, 0.5]
fd_curve_speed_step_kmh: 2.0        # km/h: the frequency-domain curve of the figure
