# Val split of the bench-trained 672-cell FCNN (docs/models.md, "fcnn672"): the val
# sections of datasets/fcnn_train.yaml with a seed of their own, vehicle kinds only, so that
# `lidarbench detect --labels` scores vehicles when tools/regen_fcnn_apollo.sh chooses the
# thresholds on it.
track: monza
splits:
  - {name: val, scenes: 40, seed: 222, sections: ["Ascari", "Roggia", "Lesmo 2"]}
scene:
  kinds: [van, car, truck, quadricycle]
  min_actors: 2          # per scene
  max_actors: 8
  max_ahead_m: 60.0      # [m] along the track from the ego
  max_behind_m: 50.0     # [m]
  min_gap_m: 1.0         # [m] between footprints
  yaw_jitter_deg: 15.0   # [deg]
  lateral_jitter_m: 0.6  # [m]
  sensor_height_min_m: 1.5
  sensor_height_max_m: 2.1
  noise_sigma_min_m: 0.01
  noise_sigma_max_m: 0.04
lidar:
  model: vlp16
  seed: 22
grid:
  cells: 672             # Apollo cnnseg (velodyne64): 672 x 672 cells over +-70 m, 0.208 m cells
  range_m: 70.0
  channels: 6            # the paper's six feature channels (Sec. III)
write_features: false   # detect reads the point clouds only
camera:
  write_images: false
  labels_outside_camera: true  # scored all round (detect --camera-fov 0)
