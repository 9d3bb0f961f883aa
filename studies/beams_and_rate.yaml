# Beams and rotation rate on the paper's run: VLP-16 vs HDL-32E vs HDL-64E, 5/10/15 Hz, the
# LiDAR at two mounting heights, the geometric detector and its L-shape variant.
# 3 x 3 x 2 = 18 points of 240 simulated seconds. The sensor models bound the rate: the
# HDL-64E's spec tops out at 15 Hz, so 20 Hz would fail validation when the study is loaded.
# Cost, measured on an idle 2-core machine through tools/slurm/sweep.sbatch (docs/sweeps.md,
# "Cost of scale"): a VLP-16 point 17-24 s wall, an HDL-32E point 35-49 s, an HDL-64E point
# 72-87 s; the grid 14 min one point at a time; as a Slurm array / Kubernetes Indexed Job, the
# slowest point's time.
#   lidarbench sweep studies/beams_and_rate.yaml --out out/sweeps/beams_and_rate --jobs 2
name: beams_and_rate
base: ../scenarios/monza_serraglio_parabolica.yaml
overrides:
  detectors: [geometric, geometric_lshape]
axes:
  sensors.lidar.model: [vlp16, hdl32e, hdl64e]
  sensors.lidar.rotation_hz: [5, 10, 15]
  sensors.lidar.mount.z_m: [1.5, 1.8]  # [m] above the ground (the default roof mount: 1.8)
metrics:
  - exact.availability
  - exact.pr.centre_1m.recall
  - exact.pr.centre_1m.precision
  - exact.x_loc.mean_offset_m
  - exact.y_loc.mean_offset_m
  - rtk.availability
  - points_on_target
  - frames
  - exact.frame_ms.mean
