name: seed
base: ../scenario_yaml/minimal.yaml
overrides:
  duration_s: 1
axes:
  seed: [1, 2]
  duration_s: {from: 1, to: 2, step: 0.5}
metrics:
  - exact.availability
