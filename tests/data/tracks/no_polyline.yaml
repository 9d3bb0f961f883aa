name: nopoly
lane_count: 2
lane_width_m: 3.5
origin: {utm_zone: 32, easting_m: 0, northing_m: 0}
