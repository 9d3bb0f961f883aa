# Adverse weather on the paper's run (issue 25, item 4): fog visibility x rain rate x spray
# behind the vehicles, every detector of the paper's run (geometric, geometric_lshape, fcnn,
# fcnn_apollo). The LiDAR models and their sources: docs/lidar.md, "Weather"; what the study
# showed: docs/sweeps.md, "The weather study".
#
# The whole paper run (240 s: following staggered, two overtakes, the in-line window), where the
# van stays 3-22 m from the sensor: fog down to MOR 30 m leaves it its returns, so the
# visibility axis goes on to 20 and 10 m, where it loses them (docs/sweeps.md, "Results: the
# weather study"). About 2 min wall a point on an idle 2-core machine, 37 min for the 20 points
# one at a time (docs/sweeps.md, "Cost of scale").
# The road is wet in every point (spray needs a wet road; the wet road's lower ground-return
# rate so applies throughout), the rain axis sets the rain on top of it.
#   lidarbench sweep studies/weather.yaml --out out/sweeps/weather --jobs 2
name: weather
base: ../scenarios/monza_serraglio_parabolica.yaml
overrides:
  weather.wet_road: true
  outputs.report: false  # per-point report.html is not needed for the table
  outputs.gnss: false
  evaluation.paper_findings: false  # the findings table is the default run's business
axes:
  weather.visibility_m: [1000, 100, 30, 20, 10]  # fog's MOR [m]: haze, fog, dense fog, 20 and 10 m
  weather.rain_rate_mmph: [0, 10]        # [mm/h]: none, heavy rain
  weather.spray.enabled: [false, true]   # spray behind every vehicle (ego and van)
metrics:
  - exact.availability
  - exact.availability_centre_1m
  - exact.by_range.1.availability  # the van 10-20 m from the sensor (evaluation.range_bins_m)
  - exact.by_range.2.availability  # 20-40 m
  - exact.by_range.3.availability  # 40-70 m
  - exact.x_loc.mean_offset_m
  - exact.y_loc.mean_offset_m
  - exact.roi.false_positives
  - exact.roi.precision
  - exact.pr.centre_1m.recall
  - points_on_target
  - frames
