# Velodyne HDL-32E (user manual 63-9113): 32 lasers, +10.67 to -30.67 deg, interleaved ids.
# One laser every 1.152 us, 32 firings + 9.216 us idle = 46.08 us per sequence.
name: hdl32e
elevation_deg: [-30.67, -9.33, -29.33, -8.00, -28.00, -6.67, -26.67, -5.33, -25.33, -4.00, -24.00, -2.67, -22.67, -1.33, -21.33, 0.00, -20.00, 1.33, -18.67, 2.67, -17.33, 4.00, -16.00, 5.33, -14.67, 6.67, -13.33, 8.00, -12.00, 9.33, -10.67, 10.67]  # by laser id
lasers_per_firing: 1
firing_period_s: 1.152e-6
sequence_period_s: 46.08e-6
rotation_hz: {default: 10, min: 5, max: 20}
clockwise: true
min_range_m: 1.0
max_range_m: 100.0
range_resolution_m: 0.002
range_noise_sigma_m: 0.01  # "< 2 cm" accuracy
beam_divergence_rad: 0.0028
wavelength_nm: 903
return_modes: [strongest, last, dual]
packet_product_id: 0x21
