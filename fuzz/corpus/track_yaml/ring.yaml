name: ring
direction: clockwise
lane_count: 2
lane_width_m: 3.5
verge_left_m: 1.0
verge_right_m: 1.0
runoff_left_m: 5.0
runoff_right_m: 5.0
barrier_offset_m: 2.0
origin:
  utm_zone: 32
  northern: true
  easting_m: 500000.0
  northing_m: 5000000.0
sections:
  - {name: "North", s_from_m: 10, s_to_m: 209}
  - {name: South, s_from_m: 314, s_to_m: 618}
polyline:
  - [100.0, -0.0]
  - [86.6, -50.0]
  - [50.0, -86.6]
  - [0.0, -100.0]
  - [-50.0, -86.6]
  - [-86.6, -50.0]
  - [-100.0, -0.0]
  - [-86.6, 50.0]
  - [-50.0, 86.6]
  - [-0.0, 100.0]
  - [50.0, 86.6]
  - [86.6, 50.0]
