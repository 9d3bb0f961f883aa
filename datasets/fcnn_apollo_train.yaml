# Training set of the fcnn_apollo model (docs/models.md): Apollo-like data as the paper says
# Apollo's network was trained on (64-beam frames of traffic seen mostly as L-shapes: adjacent
# lanes, oncoming, parked at an angle, crossing), never 16-beam frames and never the paper's
# route (Lesmo 2 exit -> Serraglio -> Ascari -> Parabolica, s 2858-5785 m). Its val split is
# datasets/fcnn_apollo_val.yaml (another section and seed); held-out: fcnn_apollo_eval*.yaml.
track: monza
splits:
  - {name: train, scenes: 120, seed: 401, sections: ["Biassono", "Lesmo 1"]}
scene:
  kinds: [van, car, truck, quadricycle, motorbike, pedestrian]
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
camera:
  write_images: false
