# The paper's run (the default `lidarbench run`), rebuilt from the text: docs/paper.md gives each
# choice with the paper's section or marks it as an assumption. From the start of Serraglio to
# the Parabolica exit; the two vehicles drive laterally offset, one lane apart, except in the
# paper's in-line window (t in [100, 130] s), and swap order twice before it:
#   0-20 s    the ego follows the van staggered, one lane to its left (the van ahead-right)
#   20 s      swap 1: the ego passes the van on its left
#   then      the ego leads, the van follows it staggered (behind-right)
#   55 s      swap 2: the van passes the ego on its right
#   then      the ego follows the van staggered
#   100 s     the ego moves into the van's lane behind it: in line, the paper's vehicle following
#   130 s     the ego moves one lane right of the van and follows it staggered (the van
#             ahead-left) through Ascari's exit, the back straight and Parabolica
name: monza_serraglio_parabolica
track: monza
start: {section: Serraglio}
duration_s: 240
step_s: 0.05
seed: 2024
ego: ego
target: van
vehicles:
  # The 6 kW quadricycle (Sec. V): a light quadricycle's 45 km/h at most (assumption).
  - name: ego
    type: quadricycle
    max_speed_mps: 12.5
    start: {offset_m: 0, lane: 2, speed_mps: 11}
    gnss: {rate_hz: 20}  # the ego's pose at 20 Hz (Sec. V)
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5, lane: 2}
      - {at: {t_s: 20}, do: cruise, speed_mps: 12.5, lane: 2}
      - {at: {gap_below_m: -10}, target: van, do: cruise, speed_mps: 11, lane: 2}
      - {at: {gap_above_m: 10}, target: van, do: follow, time_gap_s: 1.5, lane: 2}
      - {at: {t_s: 100}, do: follow, target: van, time_gap_s: 1.5}
      - {at: {t_s: 130}, do: follow, target: van, time_gap_s: 1.5, lane: 0}
  # The target: a commercial van, 5 m x 2 m (Sec. VI); its RTK antenna at the default lever arm,
  # 1.2 m ahead of the back on the roof's centreline (Sec. V, VI; docs/gnss.md).
  - name: van
    type: van
    start: {offset_m: 20.2, lane: 1, speed_mps: 11}  # 1.5 s x 11 m/s between the bumpers
    behaviours:
      - {at: {t_s: 0}, do: cruise, speed_mps: 11, lane: 1}
      - {at: {gap_above_m: 10}, target: ego, do: follow, time_gap_s: 1.5, lane: 1}
      - {at: {t_s: 55}, do: cruise, speed_mps: 13.5, lane: 1}
      - {at: {gap_below_m: -10}, target: ego, do: cruise, speed_mps: 11, lane: 1}
# A 16-beam LiDAR (Sec. I, III): the VLP-16 at its default 10 Hz, on the roof (default mount,
# 1.8 m up) over the ego's centre (Sec. V).
sensors:
  lidar: {model: vlp16, rotation_hz: 10, return_mode: strongest}
# fcnn: the bench-trained FCNN at the paper's input (Apollo cnnseg, 672 x 672 cells over +-70 m,
# 6 channels; issue 19 item 3): models/fcnn672.onnx, fine-tuned on the bench's own VLP-16 views
# (rear-only ones included) from the 64-beam park-world recipe, with the amodal box and the
# thresholds chosen on its val split (docs/models.md, "fcnn672"); flat clusters (road returns
# under 0.2 m high) dropped. Both FCNNs run with `precision: auto`: bf16 on a CPU with
# AVX512_BF16 (held-out recall within 1 point of fp32, docs/models.md), fp32 elsewhere, so this
# run's FCNN outputs differ between the two kinds of CPU and are reproducible on each
# (docs/fcnn.md, "Inference backends"; issue 20).
detectors:
  - geometric
  - geometric_lshape
  - name: fcnn
    params: {model: ../models/fcnn672.onnx, variant: compact, grid: 672, range_m: 70,
             channels: 6, box: amodal, objectness_thresh: 0.9, confidence_thresh: 0.1,
             min_points: 3, min_height_m: 0.2, precision: auto}
# fcnn_apollo: the paper's FCNN configuration (Apollo cnnseg input, 672 x 672 cells over +-70 m,
# 6 channels), trained as the paper says Apollo's was: 64-beam frames of vehicles mostly seen as
# L-shapes, never 16 beams, never this route (docs/models.md, "fcnn_apollo"; issue 19).
  - name: fcnn_apollo
    params: {model: ../models/fcnn_apollo.onnx, variant: compact, grid: 672, range_m: 70,
             channels: 6, box: amodal, objectness_thresh: 0.9, confidence_thresh: 0.1,
             min_points: 3, min_height_m: 0.2, precision: auto}
# results.json `paper_findings` and the report's table of the paper's findings (docs/paper.md).
evaluation:
  paper_findings: true
