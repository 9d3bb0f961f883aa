# CI: the ego follows the van down the Serraglio straight at a 1.5 s time gap (about 20 m).
# The built-in geometric detectors must see the van nearly every frame.
name: ci_following
track: monza
start: {section: Serraglio, offset_m: 50}
duration_s: 10
step_s: 0.05
seed: 101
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
  lidar: {model: vlp16, rotation_hz: 10}
detectors: [geometric, geometric_lshape]
outputs: {frames: none, gt: true, gnss: true, report: false}
# Seen at seed 101: availability 0.98, x_loc -2.48 m (the rear face, about half the van's
# length ahead of the box centre: the paper's -2.09 m), sigma 0.06 m, width 2.14 m.
assertions:
  - {detector: geometric, metric: availability_by_phase.following, gt: exact, min: 0.9}
  - {detector: geometric, metric: availability, gt: rtk, min: 0.9}
  - {detector: geometric, metric: x_loc.mean_offset_m, min: -3.2, max: -1.5}
  - {detector: geometric, metric: x_loc.std_m, max: 0.5}
  - {detector: geometric, metric: width.mean_m, min: 1.6, max: 2.6}
  - {detector: geometric, metric: recall, min: 0.9}
  - {detector: geometric_lshape, metric: availability_by_phase.following, min: 0.9}
  - {detector: geometric_lshape, metric: width.mean_m, min: 1.6, max: 2.6}
  - {detector: geometric_lshape, metric: frame_ms.median, max: 100}
