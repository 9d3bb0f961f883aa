# The training domain (issue 19 item 6; docs/paper.md, "What if the FCNN had been trained on
# 16 beams?"): why the paper's FCNN went blind while the two vehicles drove in line. Two FCNNs
# of one recipe, data config and traffic (tools/regen_fcnn_apollo.sh, docs/models.md), the same
# Apollo cnnseg input (672 x 672 cells over +-70 m, 6 channels), differing only in the LiDAR
# their training frames came from: fcnn_apollo16 (16 beams, the paper's VLP-16) and, under the
# name fcnn_apollo, models/fcnn_apollo_park.onnx (64 beams): the fcnn_apollo recipe retrained in
# today's (park) world with fcnn_apollo16's budget, so that nothing but the training sensor
# differs (the shipped fcnn_apollo.onnx predates issue 25's world and had 2,400 steps; it runs
# beside them as `fcnn`). All run on every frame of each point (paired: the same frames), on a
# 16-, a 32- and a 64-beam sensor.
#
# The window: the paper run's geometry (its vehicles, speeds, 1.5 s following gap and lanes,
# scenarios/monza_serraglio_parabolica.yaml) with its timeline shortened to the two situations
# compared, so that the points stay affordable on a shared 2-core machine (one 672-cell
# inference took 0.7-2.4 s there under load, so the full 240 s run would be hours a point):
#   0-12 s   the ego follows the van staggered, one lane to its left (phase offset_following)
#   12 s     the ego moves into the van's lane behind it (3 s lane change)
#   14-30 s  in line, the paper's vehicle following (phase following)
# The swaps, the leading stretch and the rest of the full run are left out. 3 points of 30 s.
#   lidarbench sweep studies/training_domain.yaml --out out/sweeps/training_domain --jobs 2
name: training_domain
base: ../scenarios/monza_serraglio_parabolica.yaml
overrides:
  duration_s: 30
  vehicles.ego.behaviours:
    - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5, lane: 2}
    - {at: {t_s: 12}, do: follow, target: van, time_gap_s: 1.5}
  vehicles.van.behaviours:
    - {at: {t_s: 0}, do: cruise, speed_mps: 11, lane: 1}
  # min_height_m as the paper run's fcnn_apollo; the rest each model card's defaults (the
  # thresholds chosen on each model's own val split); one inference thread each (the points
  # run two at a time on two cores).
  detectors:
    - name: fcnn_apollo
      params: {model: ../models/fcnn_apollo_park.onnx, objectness_thresh: 0.9,
               confidence_thresh: 0.1, min_height_m: 0.2, threads: 1}
    - {name: fcnn_apollo16, params: {min_height_m: 0.2, threads: 1}}
    # The shipped fcnn_apollo.onnx (64 beams, pre-park world, 2,400 steps) with its card's
    # configuration, beside the pair: the model of the default run (a third name is needed).
    - name: fcnn
      params: {model: ../models/fcnn_apollo.onnx, variant: compact, grid: 672, range_m: 70,
               channels: 6, box: amodal, objectness_thresh: 0.9, confidence_thresh: 0.1,
               min_points: 3, min_height_m: 0.2, threads: 1}
  evaluation.paper_findings: false  # the run's findings table is the default run's business
  outputs.report: false
  outputs.gnss: false
axes:
  sensors.lidar.model: [vlp16, hdl32e, hdl64e]
metrics:
  - exact.availability
  - exact.availability_by_phase.following
  - exact.availability_by_phase.offset_following
  - exact.by_phase.following.availability_centre_1m
  - exact.by_phase.offset_following.availability_centre_1m
  - exact.by_phase.following.length.mean_m
  - exact.by_phase.offset_following.length.mean_m
  - exact.by_phase.following.x_loc.mean_offset_m
  - exact.by_phase.offset_following.x_loc.mean_offset_m
  - exact.pr.centre_1m.precision
  - points_on_target
  - frames
