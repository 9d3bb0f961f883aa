# A 4-point study on a few simulated seconds of the following scenario (geometric detector
# only): the sweep tests run it, and it shows the format. About 10-20 s per point on 2 cores.
#   lidarbench sweep studies/quick.yaml --out out/sweeps/quick --jobs 2
name: quick
base: ../scenarios/following.yaml
overrides:
  duration_s: 3
  detectors: [geometric]
  outputs.report: false  # per-point report.html (gnuplot) is not needed for the table
  outputs.gnss: false
# Grid order: the last axis varies fastest (point 1 = rotation 10 Hz, cell 0.4 m).
axes:
  sensors.lidar.rotation_hz: [10, 20]
  detectors.geometric.params.cell_size_m: {from: 0.2, to: 0.4, step: 0.2}
