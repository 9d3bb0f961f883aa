# CI: the van comes from behind and overtakes the ego on the left while the ego lets it pass
# (leading -> side_by_side -> following, 20 s).
name: ci_target_overtakes
track: monza
start: {section: Serraglio, offset_m: 40}
duration_s: 20
step_s: 0.05
seed: 103
ego: ego
target: van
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
      - {at: {t_s: 3}, do: overtake, target: ego, side: left, speed_delta_mps: 6, clearance_m: 10,
         speed_mps: 15}
sensors:
  lidar: {model: vlp16, rotation_hz: 10}
detectors: [geometric, geometric_lshape]
outputs: {frames: none, gt: true, gnss: true, report: false}
# Seen at seed 103: availability 0.99 (leading 0.96, overtaking 1, following 1); lshape
# availability 0.97, length 3.9 m, y_loc +0.53 m.
assertions:
  - {detector: geometric, metric: availability, min: 0.9}
  - {detector: geometric, metric: availability_by_phase.leading, min: 0.85}
  - {detector: geometric, metric: availability_by_phase.overtaking, min: 0.85}
  - {detector: geometric, metric: availability_by_phase.following, min: 0.9}
  - {detector: geometric, metric: y_loc.mean_offset_m, max_abs: 0.5}
  - {detector: geometric_lshape, metric: availability, min: 0.9}
  - {detector: geometric_lshape, metric: length.mean_m, min: 2.5, max: 5.5}
  - {detector: geometric_lshape, metric: y_loc.mean_offset_m, max_abs: 1.0}
  - {detector: geometric_lshape, metric: frame_ms.median, max: 100}
