# The van comes from behind and overtakes the ego on the left while the ego lets it pass.
name: target_overtakes
track: monza
start: {section: Serraglio, offset_m: 40}
duration_s: 45
step_s: 0.05
seed: 13
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 0, speed_mps: 12}
    behaviours:
      - {at: {t_s: 0}, do: let_overtake, target: van, speed_mps: 12}
  - name: van
    type: van
    start: {offset_m: -25, lane: 0, speed_mps: 12}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: ego, time_gap_s: 1.2}
      - {at: {t_s: 6}, do: overtake, target: ego, side: left, speed_delta_mps: 6, clearance_m: 10,
         speed_mps: 15}
sensors:
  lidar: {model: vlp16, rotation_hz: 10, return_mode: strongest}
detectors: [geometric, geometric_lshape]
