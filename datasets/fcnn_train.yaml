# FCNN training set (docs/dataset.md): train and held-out val drawn from disjoint sections and
# seeds. The grid is the one the shipped compact model runs at (models/README.md).
track: monza
splits:
  - {name: train, scenes: 240, seed: 101,
     sections: ["Biassono", "Serraglio", "Parabolica", "Lesmo 1", "Rettifilo"]}
  - {name: val, scenes: 40, seed: 202, sections: ["Ascari", "Roggia", "Lesmo 2"]}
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
