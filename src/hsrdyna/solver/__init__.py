"""The time integration: the Newmark state, the packing of a case into the kernel's arrays,
the one chunk loop shared by the one-at-a-time and the batched drivers, the static
equilibrium, the vehicle-track coupling and the reference (pure numpy) solver."""
