name: sec
origin: {utm_zone: 32, easting_m: 0, northing_m: 0}
polyline: [[0, 0], [100, 0], [100, 50], [0, 50]]
sections:
  - {name: "ok", s_from_m: 0, s_to_m: 10}
  - name: "too far"
    s_from_m: 100
    s_to_m: 9000
