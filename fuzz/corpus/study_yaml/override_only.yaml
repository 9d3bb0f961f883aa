base: ../scenario_yaml/full.yaml
overrides:
  detectors: [geometric]
axes:
  vehicles.van.start.speed_mps: [10, 12]
