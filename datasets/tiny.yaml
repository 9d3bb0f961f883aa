# A few frames for tests and smoke runs (docs/dataset.md).
track: monza
splits:
  - {name: train, scenes: 3, seed: 1, sections: ["Biassono"]}
  - {name: val, scenes: 1, seed: 2, sections: ["Ascari"]}
scene:
  min_actors: 2
  max_actors: 4
lidar:
  model: vlp16
  seed: 5
grid:
  cells: 128             # 0.3125 m cells over +-20 m
  range_m: 20.0
