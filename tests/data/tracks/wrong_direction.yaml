name: dir
direction: clockwise
origin: {utm_zone: 32, easting_m: 0, northing_m: 0}
polyline: [[0, 0], [100, 0], [100, 50], [0, 50]]
