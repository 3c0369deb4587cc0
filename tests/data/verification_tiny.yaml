# A tiny verification run for the workflow test (tests/test_verification.py): one case, one
# time-domain case at the configured mesh only, with tests/data/tiny.yaml's coarse time step.
cases:
  - [300, 1.0, 0.5]
td_fd_speeds_kmh: [400]
td_fd_wavelengths_m: [1.0]
td_fd_overrides:
  irregularity.rough_length: 55.0   # m: 13 periods fitted with every wheel 20 m inside
td_fd_sensitivity: []
fd_curve_speed_step_kmh: 50.0
