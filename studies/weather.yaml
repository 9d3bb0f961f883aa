# Adverse weather on the paper's run (issue 25, item 4): fog visibility x rain rate x spray
# behind the vehicles, every detector of the paper's run (geometric, geometric_lshape, fcnn,
# fcnn_apollo). The LiDAR models and their sources: docs/lidar.md, "Weather"; what the study
# showed: docs/sweeps.md, "The weather study".
#
# A shorter window of the paper's run: its first 24 s (the ego following the van staggered, the
# van ahead-right, for 20 s, then the first overtake starting: the ego accelerating in its lane
# and closing on the van), not the whole 240 s. A full-length point costs about 4 min wall on an
# idle 2-core development machine; on the shared machine this study was run on, a point got a
# quarter of a core and ran at 0.05 simulated s per s, so 12 points of 50 s would have taken
# about 2 hours. At 24 s a point cost 161 s CPU and 865 s wall on average there (costs.csv),
# the grid about 75 min with --jobs 2 (minutes on an idle machine). The paper's in-line window
# (100-130 s) is not in it.
# The road is wet in every point (spray needs a wet road; the wet road's lower ground-return
# rate so applies throughout), the rain axis sets the rain on top of it.
#   lidarbench sweep studies/weather.yaml --out out/sweeps/weather --jobs 2
name: weather
base: ../scenarios/monza_serraglio_parabolica.yaml
overrides:
  duration_s: 24
  weather.wet_road: true
  outputs.report: false  # per-point report.html is not needed for the table
  outputs.gnss: false
  evaluation.paper_findings: false  # the paper's findings need the whole run
axes:
  weather.visibility_m: [1000, 100, 30]  # fog's MOR [m]: haze, fog, dense fog
  weather.rain_rate_mmph: [0, 10]        # [mm/h]: none, heavy rain
  weather.spray.enabled: [false, true]   # spray behind every vehicle (ego and van)
metrics:
  - exact.availability
  - exact.availability_centre_1m
  - exact.x_loc.mean_offset_m
  - exact.y_loc.mean_offset_m
  - exact.roi.false_positives
  - exact.roi.precision
  - exact.pr.centre_1m.recall
  - points_on_target
  - frames
