# CI: the ego follows the van, overtakes it on the left and pulls back in ahead of it
# (following -> overtaking -> side_by_side -> leading, 20 s).
name: ci_overtake
track: monza
start: {section: Serraglio, offset_m: 20}
duration_s: 20
step_s: 0.05
seed: 102
ego: ego
target: van
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 0, speed_mps: 13}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.2}
      - {at: {t_s: 4}, do: overtake, target: van, side: left, speed_delta_mps: 6, clearance_m: 10,
         speed_mps: 15}
  - name: van
    type: van
    start: {offset_m: 25, lane: 0, speed_mps: 13}
    behaviours:
      - {at: {t_s: 0}, do: cruise, speed_mps: 13}
sensors:
  lidar: {model: vlp16, rotation_hz: 10}
detectors: [geometric, geometric_lshape]
outputs: {frames: none, gt: true, gnss: true, report: false}
# Seen at seed 102: availability 0.99 (following 0.97, overtaking 1, side by side 1), x_loc
# -0.15 m, y_loc +0.10 m, width 2.09 m; lshape availability 0.985, y_loc sigma 0.15 m.
assertions:
  - {detector: geometric, metric: availability, min: 0.9}
  - {detector: geometric, metric: availability_by_phase.following, min: 0.85}
  - {detector: geometric, metric: availability_by_phase.side_by_side, min: 0.85}
  - {detector: geometric, metric: availability, gt: rtk, min: 0.9}
  - {detector: geometric, metric: x_loc.mean_offset_m, max_abs: 1.0}
  - {detector: geometric, metric: y_loc.mean_offset_m, max_abs: 0.5}
  - {detector: geometric, metric: width.mean_m, min: 1.5, max: 2.6}
  - {detector: geometric_lshape, metric: availability, min: 0.9}
  - {detector: geometric_lshape, metric: y_loc.std_m, max: 0.5}
  - {detector: geometric_lshape, metric: frame_ms.median, max: 100}
