# More FCNN training frames (docs/models.md, third training phase): the training sections of
# fcnn_train.yaml with a seed of their own; no val split (fcnn_train.yaml's val chooses the
# thresholds).
track: monza
splits:
  - {name: train, scenes: 1200, seed: 111,
     sections: ["Biassono", "Serraglio", "Parabolica", "Lesmo 1", "Rettifilo"]}
scene:
  kinds: [van, car, truck, quadricycle, motorbike, pedestrian]
  min_actors: 2          # per scene
  max_actors: 8
  max_ahead_m: 40.0      # [m] along the track from the ego
  max_behind_m: 30.0     # [m]
  min_gap_m: 1.0         # [m] between footprints
  yaw_jitter_deg: 15.0   # [deg]
  lateral_jitter_m: 0.6  # [m]
  sensor_height_min_m: 1.5
  sensor_height_max_m: 2.1
  noise_sigma_min_m: 0.01
  noise_sigma_max_m: 0.04
lidar:
  model: vlp16
  seed: 11
grid:
  cells: 256             # 0.3125 m cells over +-40 m
  range_m: 40.0
