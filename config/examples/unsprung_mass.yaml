# Example study: the paper's conclusion - the DAF grows with the unsprung (wheelset) mass.
# The paper's sinusoid (lambda = 1 m, a = 0.5 mm on 25 m of track) at 100-400 km/h for five
# wheelset masses around the TGV's 2003 kg (axis vehicle.wheelset_mass [kg], full vehicle
# values). Makes results/unsprung_mass/daf.parquet and the figures
# figures/daf_vs_vehicle.wheelset_mass.png (DAF against the mass, a few speeds) and
# figures/daf_vs_speed.png. Run it with
#   snakemake --cores 2 --configfile config/examples/unsprung_mass.yaml
# 5 masses x 13 speeds = 65 cases at the default time step and mesh.
study:
  name: unsprung_mass
  speeds_kmh: [100, 125, 150, 175, 200, 225, 250, 275, 300, 325, 350, 375, 400]
  wavelengths_m: [1.0]
  amplitudes_mm: [0.5]
  batch_size: 13
  axes:
    vehicle.wheelset_mass: [1000.0, 1500.0, 2003.0, 2500.0, 3000.0]
