# Ouster OS1-64 (Gen 1 datasheet): 64 beams evenly spread over 33.2 deg, all fired per column,
# 1024 columns per revolution (1024x10 / 1024x20 modes). Nominal angles: real units report
# their own beam_altitude_angles and beam_azimuth_angles.
name: os1_64
elevation_deg: [16.6, 16.073, 15.546, 15.019, 14.492, 13.965, 13.438, 12.911, 12.384, 11.857, 11.33, 10.803, 10.276, 9.749, 9.222, 8.695, 8.168, 7.641, 7.114, 6.587, 6.06, 5.533, 5.006, 4.479, 3.952, 3.425, 2.898, 2.371, 1.844, 1.317, 0.79, 0.263, -0.263, -0.79, -1.317, -1.844, -2.371, -2.898, -3.425, -3.952, -4.479, -5.006, -5.533, -6.06, -6.587, -7.114, -7.641, -8.168, -8.695, -9.222, -9.749, -10.276, -10.803, -11.33, -11.857, -12.384, -12.911, -13.438, -13.965, -14.492, -15.019, -15.546, -16.073, -16.6]  # by beam id
lasers_per_firing: 64
firing_period_s: 0.0
sequence_period_s: 0.0
sequences_per_revolution: 1024
rotation_hz: {default: 10, min: 10, max: 20}
clockwise: true
min_range_m: 0.8
max_range_m: 120.0
range_resolution_m: 0.001
range_noise_sigma_m: 0.015  # "+-3 cm" (10-20 m, lambertian)
beam_divergence_rad: 0.0023
wavelength_nm: 865
return_modes: [strongest]
packet_product_id: 0  # Ouster packets: not written
