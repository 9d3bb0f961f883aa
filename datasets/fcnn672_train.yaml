# Training set of the bench-trained FCNN at the paper's input (docs/models.md, "fcnn672"):
# the bench's own domain as datasets/fcnn_train.yaml draws it (VLP-16, traffic along the track,
# the training sections, the paper's route included), at Apollo's 672 x 672 cells over +-70 m
# with the paper's six channels, and actors out to 60 m so that the outer grid holds objects.
# Its val split is datasets/fcnn672_val.yaml (other sections and seed); held-out:
# datasets/fcnn672_eval.yaml.
track: monza
splits:
  - {name: train, scenes: 300, seed: 121,
     sections: ["Biassono", "Serraglio", "Parabolica", "Lesmo 1", "Rettifilo"]}
scene:
  kinds: [van, car, truck, quadricycle, motorbike, pedestrian]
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
  model: vlp16           # the paper's LiDAR, as for fcnn_compact
  seed: 12
grid:
  cells: 672             # Apollo cnnseg (velodyne64): 672 x 672 cells over +-70 m, 0.208 m cells
  range_m: 70.0
  channels: 6            # the paper's six feature channels (Sec. III)
camera:
  write_images: false
