name: seed
track: monza
start: {section: Serraglio}
duration_s: 2
step_s: 0.05
seed: 7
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
    start: {offset_m: 30, lane: 0, speed_mps: 14}
    gnss: {rate_hz: 10, initial_state: rtk_fixed}
sensors:
  lidar: {model: vlp16, rotation_hz: 10, return_mode: strongest}
detectors: [geometric]
