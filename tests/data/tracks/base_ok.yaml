# A valid 100 m x 50 m rounded rectangle, counter-clockwise (loader tests).
name: box
direction: counter-clockwise
lane_count: 2
lane_width_m: 3.5
origin: {utm_zone: 32, northern: true, easting_m: 500000.0, northing_m: 5000000.0}
sections:
  - {name: "bottom", s_from_m: 0, s_to_m: 50}
polyline:
  - [0, 0]
  - [50, 0]
  - [100, 0]
  - [100, 50]
  - [50, 50]
  - [0, 50]
