# Held-out set of the fcnn_apollo model, 64 beams (docs/models.md): a section neither the
# training nor the val split saw (Roggia), a seed no other split uses; vehicles only, labelled
# all round. fcnn_apollo_eval16.yaml is the same scenes (same split seed) seen by a VLP-16.
track: monza
splits:
  - {name: val, scenes: 40, seed: 403, sections: ["Roggia"]}
scene:
  kinds: [van, car, truck, quadricycle]
  min_actors: 3          # per scene
  max_actors: 10
  max_ahead_m: 50.0      # [m] along the track from the ego
  max_behind_m: 40.0     # [m]
  min_gap_m: 1.0         # [m] between footprints
  yaw_jitter_deg: 10.0   # [deg] added to each heading class
  lateral_jitter_m: 0.6  # [m]
  headings: {along: 1, oncoming: 1, angled: 1, crossing: 1, angled_deg: 45}  # relative weights
  sensor_height_min_m: 1.5
  sensor_height_max_m: 2.1
  noise_sigma_min_m: 0.01
  noise_sigma_max_m: 0.04
lidar:
  model: hdl64e          # Apollo's reference LiDAR for its 672-cell cnnseg model
  seed: 41
grid:
  cells: 672             # Apollo cnnseg (velodyne64): 672 x 672 cells over +-70 m, 0.208 m cells
  range_m: 70.0
  channels: 6            # the paper's six feature channels (Sec. III)
write_features: false   # detect reads the point clouds only
camera:
  write_images: false
  labels_outside_camera: true  # scored all round (detect --camera-fov 0)
