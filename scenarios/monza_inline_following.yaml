# The paper's route driven in line (the default run before issue 19; docs/paper.md): from the
# Lesmo 2 exit through Serraglio, Ascari and Parabolica, with plain following in one lane, the
# ego overtaking the van (swap 1), the ego leading, the van overtaking the ego (swap 2), and the
# ego following the van through Parabolica. Both vehicles share a lane for most of the run, so
# the van is seen from one end only; the paper's run, laterally offset for most of its length,
# is scenarios/monza_serraglio_parabolica.yaml.
name: monza_inline_following
track: monza
start: {section: Serraglio}
duration_s: 195
step_s: 0.05
seed: 2024
ego: ego
target: van
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 0, speed_mps: 14}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}
      - {at: {t_s: 22}, do: overtake, target: van, side: left, speed_delta_mps: 6, clearance_m: 12,
         speed_mps: 13.5}
      - {at: {s_m: 4400}, do: let_overtake, target: van, speed_mps: 11}
      - {at: {gap_above_m: 15}, do: follow, target: van, time_gap_s: 1.5}
  - name: van
    type: van
    start: {offset_m: 30, lane: 0, speed_mps: 14}
    behaviours:
      - {at: {t_s: 0}, do: cruise, speed_mps: 13}
      - {at: {s_m: 4300}, do: overtake, target: ego, side: left, speed_delta_mps: 6, clearance_m: 12,
         speed_mps: 14}
sensors:
  lidar: {model: vlp16, rotation_hz: 10, return_mode: strongest}
# fcnn: the project's trained compact model (docs/models.md), at the grid it was trained on, with
# the amodal box and the thresholds chosen on the val split of datasets/fcnn_train.yaml; flat
# clusters (road returns under 0.2 m high) dropped (docs/models.md).
detectors:
  - geometric
  - geometric_lshape
  - name: fcnn
    params: {model: ../models/fcnn_compact.onnx, variant: compact, grid: 256, range_m: 40,
             box: amodal, objectness_thresh: 0.5, confidence_thresh: 0.5,
             min_height_m: 0.2}
