# Example study: local defects against speed on otherwise perfect track
# (irregularity.kind: none - the defects are added to the base profile, here zero).
# - a dipped joint at x = 25 m, half angle 5 mrad (2 alpha = 10 mrad), half length 0.5 m
#   (a V-shaped dip 2.5 mm deep), felt by every wheel;
# - a wheel flat 80 mm long on wheel 4 (the rear wheel of the rear bogie; rounded-flat depth
#   L^2/(16 R) = 0.87 mm), first touching the rail at x = 30 m, past the joint.
# Wheels 1-3 show the dipped joint alone; wheel 4 the larger of the joint and the flat.
# Makes results/defects/daf.parquet and figures/daf_vs_speed.png (one panel per wheel). Run:
#   snakemake --cores 2 --configfile config/examples/defects.yaml
# 15 speeds, 20-300 km/h, default mesh; time step 4e-5 s (the default 5e-5 s is too coarse:
# the 80 mm flat needs >= 20 steps per flat length / speed up to 300 km/h, docs/limits.md).
irregularity:
  kind: none
  defects:
    - {kind: dipped_joint, position: 25.0, half_angle: 0.005, half_length: 0.5}
  wheel_flats:
    - {wheel: 4, length: 0.08, first_contact: 30.0}
solver:
  time_step: 4.0e-5               # s
study:
  name: defects
  speeds_kmh: [20, 40, 60, 80, 100, 120, 140, 160, 180, 200, 220, 240, 260, 280, 300]
  batch_size: 15
