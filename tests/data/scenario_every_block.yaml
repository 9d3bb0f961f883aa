# tests/scenario_test.cpp: every optional block of a scenario once (each block's keys are asked
# for only when the block is there), so the loader's key log covers docs/scenarios.md.
name: every_block
track: monza
start: {section: Serraglio, s_m: 0, offset_m: 10}
duration_s: 5
ego: ego
target: van
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 0, speed_mps: 12}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}
      - {at: {gap_below_m: 10}, do: overtake, target: van, side: left, clearance_m: 10}
    gnss: {rate_hz: 10, initial_state: rtk_fixed, lever_arm_m: [0, 0, 1.8]}
  - name: van
    start: {offset_m: 25, speed_mps: 12}
    behaviours:
      - {at: {s_m: 3000}, do: change_lane, lane: 1, speed_mps: 12}
sensors:
  gnss: true
  lidar:
    model: vlp16
    rotation_hz: 10
    return_mode: strongest
    range_noise_sigma_m: 0.02
    seed: 5
    mount: {x_m: 0, y_m: 0, z_m: 1.8, yaw_deg: 0, height_above_ground_m: 1.8}
    faults:
      dead_rings: [15]
      blocked_sector: {from_deg: 170, to_deg: 190}
      window_transmission: 0.95
      ring_gain: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1.1]
      gain_sigma: 0.02
weather:
  visibility_m: 500
  rain_rate_mmph: 2
  wet_road: true
  spray: {enabled: true, extinction_per_m: 0.1, reference_speed_mps: 25, speed_exponent: 2,
          length_m: 10, mean_drop_mm: 0.3}
world:
  seed: 3
  vegetation: {trees: true, tree_spacing_m: 9, tree_rows: 3, row_gap_m: 7, first_row_m: 4,
               bushes: true, bush_spacing_m: 12}
  catch_fences: {enabled: true, height_m: 3, post_spacing_m: 4, pass_probability: 0.5}
  buildings: {enabled: true, pit: true, pit_wall_height_m: 1.2}
  marshal_posts: {enabled: true, spacing_m: 290, parked_vehicles: 6}
  poles: {enabled: true, spacing_m: 60}
  signs: {enabled: true}
  runoff: {gravel: true, grass_band_m: 2}
  overpass: true
detectors:
  - {name: geometric, params: {}}
  - geometric_lshape
outputs: {frames: none, gt: true, gnss: true, report: false}
evaluation:
  warmup_s: 0.2
  roi: {kind: track, margin_m: 1}
  paper_findings: true
assertions:
  - {detector: geometric, metric: availability, gt: exact, min: 0.5}
