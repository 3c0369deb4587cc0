# A small study of ground-borne vibration over speed and distance: one car over 170 m of
# German-low random track, receivers at 8, 16 and 32 m, four speeds. Writes the DAF table, the
# receivers table results/<name>/receivers.{parquet,csv} (one row per case and receiver) and
# the figure receivers.png (receiver_vdb against distance, one line per speed, the criterion):
#   PYTHONPATH=src snakemake --cores 2 --configfile config/examples/ground_vibration_study.yaml
irregularity:
  kind: random
  random: {spectrum: german, level: low, seed: 0, start: 20.0, length: 170.0}
output:
  sample_interval: 1.0e-3
  snapshot_times: []
ground:
  receivers:
    - {x: 100.0, y: 8.0}
    - {x: 100.0, y: 16.0}
    - {x: 100.0, y: 32.0}
study:
  name: ground_vibration_study
  speeds_kmh: [100.0, 200.0, 250.0, 300.0]
