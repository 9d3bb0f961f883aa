# The ego quadricycle follows the van down the Serraglio straight at a 1.5 s time gap.
name: following
track: monza
start: {section: Serraglio, offset_m: 50}
duration_s: 40
step_s: 0.05
seed: 11
ego: ego
target: van
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 0, speed_mps: 14}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}
  - name: van
    type: van
    start: {offset_m: 25, lane: 0, speed_mps: 14}
    behaviours:
      - {at: {t_s: 0}, do: cruise, speed_mps: 15}
sensors:
  lidar: {model: vlp16, rotation_hz: 10, return_mode: strongest}
detectors: [geometric, geometric_lshape]
