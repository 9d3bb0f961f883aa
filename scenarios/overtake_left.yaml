# The ego follows the van, then overtakes it on the left and pulls back in ahead of it.
name: overtake_left
track: monza
start: {section: Serraglio, offset_m: 20}
duration_s: 45
step_s: 0.05
seed: 12
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 0, speed_mps: 13}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.2}
      - {at: {t_s: 8}, do: overtake, target: van, side: left, speed_delta_mps: 6, clearance_m: 10,
         speed_mps: 15}
  - name: van
    type: van
    start: {offset_m: 25, lane: 0, speed_mps: 13}
    behaviours:
      - {at: {t_s: 0}, do: cruise, speed_mps: 13}
sensors:
  lidar: {model: vlp16, rotation_hz: 10, return_mode: strongest}
detectors: [geometric, geometric_lshape]
