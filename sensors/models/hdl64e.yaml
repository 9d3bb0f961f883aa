# Velodyne HDL-64E S2 (user manual 63-HDL64ES2): an upper block of 32 lasers (+2 to -8.33 deg)
# and a lower block of 32 (-8.83 to -24.33 deg) firing in pairs. Nominal evenly spaced angles:
# each real unit comes with its own calibration table. About 1.33 M points/s in single return.
name: hdl64e
elevation_deg: [2, 1.667, 1.334, 1, 0.667, 0.334, 0.001, -0.333, -0.666, -0.999, -1.332, -1.665, -1.999, -2.332, -2.665, -2.998, -3.332, -3.665, -3.998, -4.331, -4.665, -4.998, -5.331, -5.664, -5.997, -6.331, -6.664, -6.997, -7.33, -7.664, -7.997, -8.33, -8.83, -9.33, -9.83, -10.33, -10.83, -11.33, -11.83, -12.33, -12.83, -13.33, -13.83, -14.33, -14.83, -15.33, -15.83, -16.33, -16.83, -17.33, -17.83, -18.33, -18.83, -19.33, -19.83, -20.33, -20.83, -21.33, -21.83, -22.33, -22.83, -23.33, -23.83, -24.33]  # by laser id
firing_order: [0, 32, 1, 33, 2, 34, 3, 35, 4, 36, 5, 37, 6, 38, 7, 39, 8, 40, 9, 41, 10, 42, 11, 43, 12, 44, 13, 45, 14, 46, 15, 47, 16, 48, 17, 49, 18, 50, 19, 51, 20, 52, 21, 53, 22, 54, 23, 55, 24, 56, 25, 57, 26, 58, 27, 59, 28, 60, 29, 61, 30, 62, 31, 63]
lasers_per_firing: 2
firing_period_s: 1.5e-6
sequence_period_s: 48.0e-6
rotation_hz: {default: 10, min: 5, max: 15}
clockwise: true
min_range_m: 0.9
max_range_m: 120.0
range_resolution_m: 0.002
range_noise_sigma_m: 0.01  # "< 2 cm" accuracy
beam_divergence_rad: 0.002
wavelength_nm: 905
return_modes: [strongest, last, dual]
packet_product_id: 0  # its packets have another layout (upper/lower blocks): none written
