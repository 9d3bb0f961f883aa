# Velodyne VLP-16 "Puck" (user manual 63-9243, sections 9.3 and 9.5; datasheet).
# Laser ids 0-15 fire in order, one every 2.304 us; 16 firings + 18.43 us idle = 55.296 us.
name: vlp16
elevation_deg: [-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15]  # by laser id
vertical_offset_m: [0.0112, -0.0007, 0.0097, -0.0022, 0.0081, -0.0037, 0.0066, -0.0051, 0.0051, -0.0066, 0.0037, -0.0081, 0.0022, -0.0097, 0.0007, -0.0112]  # by laser id
lasers_per_firing: 1
firing_period_s: 2.304e-6
sequence_period_s: 55.296e-6
rotation_hz: {default: 10, min: 5, max: 20}  # 0.0995 deg per sequence at 5 Hz, 0.398 at 20 Hz
clockwise: true
min_range_m: 0.5
max_range_m: 100.0
range_resolution_m: 0.002  # 2 mm distance unit
range_noise_sigma_m: 0.015  # "+-3 cm typical accuracy" read as 2 sigma
beam_divergence_rad: 0.003
wavelength_nm: 903
return_modes: [strongest, last, dual]
packet_product_id: 0x22
