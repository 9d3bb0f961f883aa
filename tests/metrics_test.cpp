// Metrics on hand-built detection and ground-truth sequences with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <lb/core/error.hpp>
#include <lb/eval/association.hpp>
#include <lb/eval/metrics.hpp>
#include <lb/eval/metrics_accum.hpp>
#include <lb/eval/metrics_stats.hpp>
#include <lb/eval/results.hpp>
#include <random>

using lb::eval::EvalFrame;
using lb::eval::Evaluator;
using lb::eval::GtObject;

namespace {

lb::Box3 box(double x, double y, double yaw = 0, double l = 4.5, double w = 1.8) {
  lb::Box3 b;
  b.centre = {x, y, 0.75};
  b.length_m = l;
  b.width_m = w;
  b.height_m = 1.5;
  b.yaw_rad = yaw;
  return b;
}

GtObject target(double x, double y, std::uint32_t id = 2) {
  GtObject g;
  g.actor_id = id;
  g.box_sensor = box(x, y);
  g.is_target = true;
  g.n_points = 100;
  return g;
}

lb::Obstacle obstacle(double x, double y, int id = 0, double l = 4.0, double w = 2.0) {
  lb::Obstacle o;
  o.id = id;
  o.centre = {x, y, 0.7};
  o.length_m = l;
  o.width_m = w;
  return o;
}

EvalFrame frame(std::uint64_t i, const std::string& phase, std::vector<GtObject> gt) {
  EvalFrame f;
  f.frame = i;
  f.t_s = 0.1 * static_cast<double>(i);
  f.phase = phase;
  f.gt = std::move(gt);
  return f;
}

}  // namespace

TEST(Stats, MeanStdPercentile) {
  EXPECT_FALSE(lb::eval::mean_of({}).has_value());
  EXPECT_FALSE(lb::eval::std_of({3.0}).has_value());
  EXPECT_DOUBLE_EQ(*lb::eval::std_of({1, 2, 3, 4}), std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(*lb::eval::percentile_of({5, 1, 3, 2, 4}, 50), 3.0);
  EXPECT_NEAR(*lb::eval::percentile_of({1, 2, 3, 4, 5}, 95), 4.8, 1e-12);
  EXPECT_FALSE(lb::eval::percentile_of({}, 50).has_value());
}

TEST(Stats, AveragePrecisionKnownCurve) {
  // TP 0.9, FP 0.8, TP 0.7 with 3 objects: recall steps 1/3 at precision 1 and 1/3 at 2/3.
  const auto ap = lb::eval::average_precision({{0.8, false}, {0.9, true}, {0.7, true}}, 3);
  EXPECT_NEAR(*ap, 1.0 / 3.0 + (1.0 / 3.0) * (2.0 / 3.0), 1e-12);
  EXPECT_FALSE(lb::eval::average_precision({}, 0).has_value());
  EXPECT_DOUBLE_EQ(*lb::eval::average_precision({}, 4), 0.0);
}

TEST(Association, GreedyNearestOneToOne) {
  // Two detections compete for gt 0; the nearer wins, the other takes gt 1 within the gate.
  const auto a =
      lb::eval::associate_nearest({{0.5, 0}, {0.2, 0}, {50, 0}}, {{0, 0}, {2.0, 0}}, 2.5);
  ASSERT_EQ(a.matches.size(), 2u);
  EXPECT_EQ(a.matches[0].det, 1);
  EXPECT_EQ(a.matches[0].gt, 0);
  EXPECT_NEAR(a.matches[0].distance_m, 0.2, 1e-12);
  EXPECT_EQ(a.matches[1].det, 0);
  EXPECT_EQ(a.matches[1].gt, 1);
  EXPECT_EQ(a.unmatched_det, std::vector<int>{2});
  EXPECT_TRUE(a.unmatched_gt.empty());
  const auto none = lb::eval::associate_nearest({}, {{0, 0}}, 2.5);
  EXPECT_TRUE(none.matches.empty());
  EXPECT_EQ(none.unmatched_gt, std::vector<int>{0});
}

TEST(Association, BevIouKnownAreas) {
  EXPECT_NEAR(lb::eval::bev_iou(box(0, 0), box(0, 0)), 1.0, 1e-12);
  // Shifted by half its length: overlap 2.25 x 1.8 of union 6.75 x 1.8.
  EXPECT_NEAR(lb::eval::bev_iou(box(0, 0), box(2.25, 0)), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(lb::eval::bev_iou(box(0, 0), box(10, 0)), 0.0, 1e-12);
  // A 2 m square and the same square turned 45 degrees: IoU = 1/sqrt(2).
  EXPECT_NEAR(lb::eval::bev_iou(box(0, 0, 0, 2, 2), box(0, 0, M_PI / 4, 2, 2)), M_SQRT1_2, 1e-12);
  // A box turned by pi covers the same footprint.
  EXPECT_NEAR(lb::eval::bev_iou(box(1, 2, 0.3), box(1, 2, 0.3 + M_PI)), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(lb::eval::bev_iou(box(0, 0, 0, 0, 0), box(0, 0)), 0.0);
}

TEST(Metrics, AlwaysOneMetreShortInX) {
  Evaluator ev;
  for (int i = 0; i < 10; ++i) {
    EvalFrame f = frame(i, "following", {target(10.0 + i, 0.5)});
    f.detections["geometric"].obstacles = {obstacle(9.0 + i, 0.5, 7, 4.0, 2.0)};
    ev.add(f);
  }
  const auto m = ev.metrics().detectors.at("geometric").exact;
  EXPECT_DOUBLE_EQ(*m.target.availability, 1.0);
  EXPECT_DOUBLE_EQ(*m.target.x_loc.mean, -1.0);
  EXPECT_DOUBLE_EQ(*m.target.x_loc.std, 0.0);
  EXPECT_DOUBLE_EQ(*m.target.y_loc.mean, 0.0);
  EXPECT_DOUBLE_EQ(*m.target.length.mean_m, 4.0);
  EXPECT_DOUBLE_EQ(*m.target.width.std_m, 0.0);
  EXPECT_EQ(m.id_switches, 0u);
  EXPECT_DOUBLE_EQ(*m.precision, 1.0);
  EXPECT_DOUBLE_EQ(*m.recall, 1.0);
  // 1 m off is a hit at the 1 m threshold (<=); the footprints overlap 3.25 m x 1.8 m of
  // 8.1 + 8.0 - 5.85 m^2, IoU 0.571 >= 0.5, so a true positive at BEV IoU 0.5 as well.
  EXPECT_NEAR(lb::eval::bev_iou(box(10, 0.5), lb::eval::obstacle_box(obstacle(9, 0.5))),
              5.85 / 10.25, 1e-12);
  EXPECT_EQ(m.pr[0].tp, 10u);
  EXPECT_EQ(m.pr[2].tp, 10u);
  EXPECT_EQ(m.pr[2].fp, 0u);
  EXPECT_DOUBLE_EQ(*m.pr[2].ap, 1.0);
  EXPECT_FALSE(ev.metrics().detectors.at("geometric").rtk.target.availability.has_value());
}

TEST(Metrics, MissesLowerAvailabilityOnlyInTheirPhase) {
  Evaluator ev;
  for (int i = 0; i < 10; ++i) {
    EvalFrame f = frame(i, i < 5 ? "following" : "overtaking", {target(15, i < 5 ? 0 : 3.5)});
    const bool miss = i == 6 || i == 8;
    if (!miss)
      f.detections["fcnn"].obstacles = {obstacle(16.0, i < 5 ? 0 : 3.5)};
    else
      f.detections["fcnn"];  // ran, found nothing
    ev.add(f);
  }
  const auto m = ev.metrics().detectors.at("fcnn").exact;
  EXPECT_DOUBLE_EQ(*m.target.availability, 0.8);
  EXPECT_DOUBLE_EQ(*m.by_phase.at("following").availability, 1.0);
  EXPECT_DOUBLE_EQ(*m.by_phase.at("overtaking").availability, 0.6);
  // Every detection lies 1.0 m ahead of the target: within 1 m, so centred as well.
  EXPECT_EQ(m.target.centred_1m, 8u);
  EXPECT_DOUBLE_EQ(*m.target.availability_centre_1m, 0.8);
  EXPECT_EQ(m.misses, 2u);
  EXPECT_DOUBLE_EQ(*m.recall, 0.8);
  EXPECT_DOUBLE_EQ(*m.target.x_loc.mean, 1.0);
}

TEST(Metrics, CentredWithinOneMetreIsApartFromAvailability) {
  Evaluator ev;
  for (int i = 0; i < 4; ++i) {
    EvalFrame f = frame(i, "following", {target(15, 0)});
    // A box on the near face, 1.5 m short (within the 4 m gate, not within 1 m), then 0.5 m.
    f.detections["fcnn"].obstacles = {obstacle(i < 3 ? 13.5 : 14.5, 0)};
    ev.add(f);
  }
  const auto m = ev.metrics().detectors.at("fcnn").exact;
  EXPECT_DOUBLE_EQ(*m.target.availability, 1.0);
  EXPECT_EQ(m.target.centred_1m, 1u);
  EXPECT_DOUBLE_EQ(*m.by_phase.at("following").availability_centre_1m, 0.25);
  const auto j = lb::eval::to_json(ev.metrics())["detectors"]["fcnn"]["exact"];
  EXPECT_DOUBLE_EQ(j["availability_centre_1m"].get<double>(), 0.25);
}

TEST(Metrics, FalsePositiveLowersPrecision) {
  Evaluator ev;
  for (int i = 0; i < 4; ++i) {
    EvalFrame f = frame(i, "leading", {target(-12, 0)});
    f.detections["geometric"].obstacles = {obstacle(-12, 0)};
    if (i == 0) f.detections["geometric"].obstacles.push_back(obstacle(5, -8));  // a wall
    if (i == 1) f.detections["geometric"].obstacles.push_back(obstacle(90, 0));  // outside area
    ev.add(f);
  }
  const auto m = ev.metrics().detectors.at("geometric").exact;
  EXPECT_EQ(m.hits, 4u);
  EXPECT_EQ(m.false_positives, 1u);
  EXPECT_DOUBLE_EQ(*m.precision, 0.8);
  EXPECT_DOUBLE_EQ(*m.recall, 1.0);
  EXPECT_DOUBLE_EQ(*m.target.availability, 1.0);
  EXPECT_DOUBLE_EQ(*m.pr[1].precision, 0.8);
}

TEST(Metrics, RangeBins) {
  Evaluator ev;
  const double xs[] = {5, 15, 15, 30, 50, 80};
  for (int i = 0; i < 6; ++i) {
    EvalFrame f = frame(i, "leading", {target(xs[i], 0)});
    if (i != 2)
      f.detections["d"].obstacles = {obstacle(xs[i] - 0.5, 0)};
    else
      f.detections["d"];
    ev.add(f);
  }
  const auto m = ev.metrics().detectors.at("d").exact;
  EXPECT_EQ(m.target.frames, 5u);  // 80 m is outside the 70 m evaluated area
  ASSERT_EQ(m.by_range.size(), 4u);
  EXPECT_EQ(m.by_range[0].m.frames, 1u);
  EXPECT_EQ(m.by_range[1].m.frames, 2u);
  EXPECT_DOUBLE_EQ(*m.by_range[1].m.availability, 0.5);
  EXPECT_EQ(m.by_range[2].m.frames, 1u);
  EXPECT_EQ(m.by_range[3].m.frames, 1u);
  EXPECT_DOUBLE_EQ(*m.by_range[3].m.x_loc.mean, -0.5);
  EXPECT_DOUBLE_EQ(m.by_range[2].min_m, 20.0);
}

TEST(Metrics, RtkPathAndDecomposition) {
  Evaluator ev;
  for (int i = 0; i < 6; ++i) {
    EvalFrame f = frame(i, "side_by_side", {target(2.0 + i, 3.5)});
    if (i < 4) f.rtk_target_xy = Eigen::Vector2d(2.0 + i + 0.5, 3.5 - 0.25);
    f.detections["fcnn"].obstacles = {obstacle(2.0 + i, 3.5)};  // exactly on the exact centre
    ev.add(f);
  }
  const auto run = ev.metrics();
  EXPECT_EQ(run.frames_with_rtk, 4u);
  EXPECT_DOUBLE_EQ(*run.rtk_minus_exact_x.mean, 0.5);
  EXPECT_NEAR(*run.rtk_horizontal_rms_m, std::hypot(0.5, 0.25), 1e-12);
  const auto& d = run.detectors.at("fcnn");
  EXPECT_EQ(d.rtk.target.frames, 4u);
  EXPECT_DOUBLE_EQ(*d.rtk.target.availability, 1.0);
  EXPECT_DOUBLE_EQ(*d.rtk.target.x_loc.mean, -0.5);
  EXPECT_DOUBLE_EQ(*d.rtk.target.y_loc.mean, 0.25);
  EXPECT_DOUBLE_EQ(*d.exact.target.x_loc.mean, 0.0);
  EXPECT_EQ(d.exact.target.frames, 6u);
  EXPECT_DOUBLE_EQ(*d.rtk_decomposition.det_minus_exact_x.mean, 0.0);
  EXPECT_DOUBLE_EQ(*d.rtk_decomposition.rtk_minus_exact_x.mean, 0.5);
  EXPECT_DOUBLE_EQ(*d.rtk_decomposition.det_minus_rtk_y.mean, 0.25);
}

TEST(Metrics, TrackIdSwitchesYawAndLatency) {
  Evaluator ev;
  const int ids[] = {1, 1, 2, 2, 1};
  for (int i = 0; i < 5; ++i) {
    GtObject t = target(20, 0);
    t.box_sensor.yaw_rad = 0.2;
    EvalFrame f = frame(i, "following", {t});
    lb::Obstacle o = obstacle(20, 0, ids[i]);
    o.yaw_rad = 0.2 + M_PI + 0.1;  // heading flipped: folded to +0.1
    auto& d = f.detections["tracker"];
    d.obstacles = {o};
    d.frame_ms = 10.0 * (i + 1);
    d.timings = {{"cluster", 1.0 * (i + 1)}};
    ev.add(f);
  }
  const lb::eval::RunMetrics run = ev.metrics();  // by value: d refers into it
  const auto& d = run.detectors.at("tracker");
  EXPECT_EQ(d.exact.id_switches, 2u);
  EXPECT_NEAR(*d.exact.yaw_error_rad.mean, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(*d.frame_ms.median_ms, 30.0);
  EXPECT_DOUBLE_EQ(*d.frame_ms.p95_ms, 48.0);
  EXPECT_DOUBLE_EQ(*d.stage_ms.at("cluster").median_ms, 3.0);
}

TEST(Metrics, FailedFrameIsAMissAndHasNoTiming) {
  Evaluator ev;
  for (int i = 0; i < 4; ++i) {
    EvalFrame f = frame(i, "following", {target(10, 0)});
    auto& d = f.detections["geometric"];
    d.obstacles = {obstacle(10, 0)};
    d.frame_ms = 5.0;
    d.failed = i == 3;
    ev.add(f);
  }
  const lb::eval::RunMetrics run = ev.metrics();  // by value: d refers into it
  const auto& d = run.detectors.at("geometric");
  EXPECT_EQ(d.failed_frames, 1u);
  EXPECT_DOUBLE_EQ(*d.exact.target.availability, 0.75);
  EXPECT_EQ(d.frame_ms.n, 3u);
}

TEST(Metrics, DontCareActorsAndConfidenceForAp) {
  Evaluator ev;
  GtObject far_hidden = target(30, -4, 9);
  far_hidden.is_target = false;
  far_hidden.n_points = 0;  // no returns: neither a miss nor a false positive when detected
  EvalFrame f = frame(0, "none", {target(10, 0), far_hidden});
  lb::Obstacle a = obstacle(10, 0), b = obstacle(30, -4), c = obstacle(0, 10);
  a.confidence = 0.9;
  c.confidence = 0.5;
  f.detections["d"].obstacles = {a, b, c};
  ev.add(f);
  const auto m = ev.metrics().detectors.at("d").exact;
  EXPECT_EQ(m.hits, 1u);
  EXPECT_EQ(m.misses, 0u);
  EXPECT_EQ(m.false_positives, 1u);
  EXPECT_DOUBLE_EQ(*m.pr[0].ap, 1.0);  // the true positive ranks above the false one
}

TEST(Metrics, EmptyRunGivesNullsNotNaN) {
  Evaluator ev;
  const auto j = lb::eval::to_json(ev.metrics());
  EXPECT_TRUE(j["detectors"].is_object());
  EXPECT_TRUE(j["detectors"].empty());
  EXPECT_TRUE(j["rtk_error"]["horizontal_rms_m"].is_null());
  EXPECT_EQ(j.dump().find("NaN"), std::string::npos);

  Evaluator ev2;  // frames but no detections at all
  EvalFrame f = frame(0, "following", {target(10, 0)});
  f.detections["fcnn"];
  ev2.add(f);
  const auto j2 = lb::eval::to_json(ev2.metrics());
  const auto& m = j2["detectors"]["fcnn"]["exact"];
  EXPECT_DOUBLE_EQ(m["availability"].get<double>(), 0.0);
  EXPECT_TRUE(m["x_loc"]["mean_offset_m"].is_null());
  EXPECT_TRUE(m["precision"].is_null());
  EXPECT_DOUBLE_EQ(m["recall"].get<double>(), 0.0);
  EXPECT_TRUE(m["frame_ms"]["median"].is_number());
  EXPECT_TRUE(j2["detectors"]["fcnn"]["rtk"]["availability"].is_null());
  EXPECT_TRUE(nlohmann::json::parse(j2.dump()).is_object());
}

TEST(Results, JsonKeys) {
  Evaluator ev;
  EvalFrame f = frame(0, "following", {target(10, 0)});
  f.rtk_target_xy = Eigen::Vector2d(10.1, 0);
  f.detections["geometric"].obstacles = {obstacle(9, 0)};
  ev.add(f);
  const auto j = lb::eval::to_json(ev.metrics());
  for (const char* src : {"exact", "rtk"}) {
    const auto& m = j["detectors"]["geometric"][src];
    for (const char* k :
         {"availability", "availability_by_phase", "x_loc", "y_loc", "length", "width", "precision",
          "recall", "frame_ms", "by_range", "pr", "yaw_error", "id_switches", "stage_ms"})
      EXPECT_TRUE(m.contains(k)) << src << "." << k;
    EXPECT_TRUE(m["x_loc"].contains("mean_offset_m"));
    EXPECT_TRUE(m["y_loc"].contains("std_m"));
    EXPECT_TRUE(m["length"].contains("mean_m"));
    EXPECT_TRUE(m["width"].contains("std_m"));
    EXPECT_TRUE(m["frame_ms"].contains("median"));
    EXPECT_TRUE(m["frame_ms"].contains("p95"));
    EXPECT_TRUE(m["availability_by_phase"].contains("following"));
    EXPECT_TRUE(m["pr"].contains("bev_iou_0.5"));
    EXPECT_EQ(m["by_range"].size(), 4u);
  }
  EXPECT_NEAR(j["detectors"]["geometric"]["rtk"]["x_loc"]["mean_offset_m"].get<double>(), -1.1,
              1e-12);
  EXPECT_TRUE(j["detectors"]["geometric"].contains("rtk_decomposition"));
}

TEST(Results, PerFrameCsvRoundTrip) {
  Evaluator ev;
  EvalFrame f = frame(3, "overtaking", {target(10, 1)});
  f.rtk_target_xy = Eigen::Vector2d(10.25, 1);
  f.detections["geometric"].obstacles = {obstacle(9, 1, 4)};
  f.detections["fcnn"];
  ev.add(f);
  const std::string csv = lb::eval::per_frame_csv(ev.rows());
  const auto path = std::filesystem::temp_directory_path() / "lb_metrics_test_per_frame.csv";
  lb::eval::write_per_frame_csv(path, ev.rows());
  const auto rows = lb::eval::read_per_frame_csv(path);
  std::filesystem::remove(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].detector, "fcnn");
  EXPECT_FALSE(rows[0].matched);
  EXPECT_FALSE(rows[0].x_est_m.has_value());
  EXPECT_EQ(rows[1].detector, "geometric");
  EXPECT_TRUE(rows[1].matched);
  EXPECT_DOUBLE_EQ(*rows[1].x_est_m, 9.0);
  EXPECT_DOUBLE_EQ(*rows[1].x_rtk_m, 10.25);
  EXPECT_EQ(*rows[1].track_id, 4);
  EXPECT_EQ(rows[1].phase, "overtaking");
  EXPECT_EQ(rows[1].frame, 3u);
  EXPECT_EQ(lb::eval::per_frame_csv(rows), csv);
}

TEST(Metrics, ConfigValidation) {
  lb::eval::MetricsConfig c;
  EXPECT_NO_THROW(lb::eval::validate(c, "s.yaml", 3));
  c.gate_m = 0;
  try {
    lb::eval::validate(c, "s.yaml", 3);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.field(), "gate_m");
    EXPECT_EQ(e.line(), 3);
  }
  c = {};
  c.range_bins_m = {0, 20, 10};
  EXPECT_THROW(lb::eval::validate(c, "s.yaml"), lb::ConfigError);
}

// A name with a comma is quoted (formats' csv_field) and reads back whole, columns in place.
TEST(Results, CommaInNameRoundTripsQuoted) {
  lb::eval::FrameRow r;
  r.detector = "a,b";
  const auto path = std::filesystem::temp_directory_path() / "lb_metrics_test_comma.csv";
  lb::eval::write_per_frame_csv(path, {r});
  const auto rows = lb::eval::read_per_frame_csv(path);
  std::filesystem::remove(path);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].detector, "a,b");
}

TEST(Metrics, WarmupFramesAreNotScored) {
  // Frames end at 0.1, 0.2, ... s; a 0.2 s warm-up from the first frame leaves frames 0 and 1
  // (t 0.1, 0.2) out and scores the one that ends at 0.3 s. The detector misses exactly the
  // warm-up frames.
  lb::eval::MetricsConfig c;
  c.warmup_s = 0.2;
  Evaluator ev(c);
  for (int i = 0; i < 10; ++i) {
    EvalFrame f = frame(i, "following", {target(10, 0)});
    f.t_s = 0.1 * (i + 1);
    f.detections["geometric"].frame_ms = 2.0;
    if (i >= 2) f.detections["geometric"].obstacles = {obstacle(10, 0)};
    ev.add(f);
  }
  const auto r = ev.metrics();
  EXPECT_EQ(r.frames, 10u);
  EXPECT_EQ(r.warmup_frames, 2u);
  const auto& d = r.detectors.at("geometric");
  EXPECT_EQ(d.exact.target.frames, 8u);
  EXPECT_DOUBLE_EQ(*d.exact.target.availability, 1.0);
  EXPECT_DOUBLE_EQ(*d.exact.by_phase.at("following").availability, 1.0);
  EXPECT_EQ(d.exact.misses, 0u);
  EXPECT_EQ(d.frame_ms.n, 10u);  // latency counts every frame
  EXPECT_EQ(ev.rows().size(), 10u);
  EXPECT_FALSE(ev.rows()[0].matched);
  const auto j = lb::eval::to_json(r);
  EXPECT_EQ(j["warmup"]["frames"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(j["warmup"]["s"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["config"]["warmup_s"].get<double>(), 0.2);

  Evaluator none;  // the default: no warm-up, the misses count
  for (int i = 0; i < 10; ++i) {
    EvalFrame f = frame(i, "following", {target(10, 0)});
    f.detections["geometric"];  // ran, found nothing in frames 0 and 1
    if (i >= 2) f.detections["geometric"].obstacles = {obstacle(10, 0)};
    none.add(f);
  }
  EXPECT_DOUBLE_EQ(*none.metrics().detectors.at("geometric").exact.target.availability, 0.8);
}

TEST(Metrics, RoiIgnoresUnmatchedDetectionsOutside) {
  Evaluator ev;
  for (int i = 0; i < 4; ++i) {
    EvalFrame f = frame(i, "following", {target(12, 0)});
    GtObject parked = target(20, 9, 5);  // an actor off the road: not a miss inside the ROI
    parked.is_target = false;
    parked.in_roi = false;
    f.gt.push_back(parked);
    f.has_roi = true;
    auto& d = f.detections["geometric"];
    d.obstacles = {obstacle(12.5, 0), obstacle(30, 8)};  // the target and a barrier
    d.in_roi = {true, false};
    if (i == 0) {
      d.obstacles.push_back(obstacle(40, 0));  // a ghost on the road
      d.in_roi.push_back(true);
    }
    ev.add(f);
  }
  const auto m = ev.metrics().detectors.at("geometric").exact;
  EXPECT_EQ(m.hits, 4u);
  EXPECT_EQ(m.misses, 4u);  // the parked actor, all figures
  EXPECT_EQ(m.false_positives, 5u);
  ASSERT_TRUE(m.roi.has_value());
  EXPECT_EQ(m.roi->hits, 4u);
  EXPECT_EQ(m.roi->misses, 0u);
  EXPECT_EQ(m.roi->false_positives, 1u);
  EXPECT_DOUBLE_EQ(*m.roi->precision, 0.8);
  EXPECT_DOUBLE_EQ(*m.roi->recall, 1.0);
  EXPECT_EQ(m.roi->pr[1].fp, 1u);  // centre_2m
  EXPECT_EQ(m.roi->pr[1].tp, 4u);
  const auto j = lb::eval::to_json(ev.metrics())["detectors"]["geometric"]["exact"];
  EXPECT_DOUBLE_EQ(j["roi"]["precision"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(j["precision"].get<double>(), 4.0 / 9.0);

  Evaluator no_roi;  // frames without an ROI: no roi figures
  EvalFrame f = frame(0, "following", {target(12, 0)});
  f.detections["geometric"].obstacles = {obstacle(12, 0)};
  no_roi.add(f);
  EXPECT_FALSE(no_roi.metrics().detectors.at("geometric").exact.roi.has_value());
  EXPECT_TRUE(
      lb::eval::to_json(no_roi.metrics())["detectors"]["geometric"]["exact"]["roi"].is_null());
}

TEST(Metrics, DetectionsOfStaticObjectsAreCountedPerClassNotAsFalsePositives) {
  Evaluator ev;
  EvalFrame f = frame(0, "following", {target(12, 0)});
  lb::eval::StaticGt barrier{17, "barrier", box(20, 7, 0, 5.0, 0.3), 40};
  lb::eval::StaticGt tree{18, "tree", box(30, -9, 0, 5.0, 5.0), 25};
  f.static_gt = {barrier, tree};
  auto& d = f.detections["geometric"];
  d.track_ids = true;
  d.obstacles = {obstacle(12.5, 0, 1),   // the target
                 obstacle(20, 6.4, 2),   // 0.45 m from the barrier's road face: static
                 obstacle(21, 7.0, 3),   // a second cluster of the same barrier
                 obstacle(31, -10, 4),   // inside the tree's footprint
                 obstacle(26, 3.0, 5)};  // on the road: a false positive
  ev.add(f);
  const auto m = ev.metrics().detectors.at("geometric").exact;
  EXPECT_EQ(m.hits, 1u);
  EXPECT_EQ(m.false_positives, 1u);
  EXPECT_DOUBLE_EQ(*m.precision, 0.5);
  EXPECT_EQ(m.static_detections.at("barrier"), 2u);
  EXPECT_EQ(m.static_detections.at("tree"), 1u);
  EXPECT_EQ(m.pr[1].fp, 1u);  // centre_2m: the same
  ASSERT_TRUE(m.tracking.has_value());
  EXPECT_EQ(m.tracking->hyp, 2u);  // static detections are no tracks of vehicles
  EXPECT_EQ(m.tracking->false_positives, 1u);
  const auto j = lb::eval::to_json(ev.metrics())["detectors"]["geometric"]["exact"];
  EXPECT_EQ(j["static_detections"]["barrier"].get<int>(), 2);
  EXPECT_EQ(j["static_detections"]["total"].get<int>(), 3);
}

TEST(Metrics, FalsePositivesInsideTheRoiListTheStaticObjectNearThem) {
  Evaluator ev;
  EvalFrame f = frame(0, "following", {target(12, 0)});
  f.static_gt = {{17, "barrier", box(20, 7, 0, 5.0, 0.3), 40}};
  f.has_roi = true;
  auto& d = f.detections["geometric"];
  d.obstacles = {obstacle(12.5, 0),   // the target
                 obstacle(20, 6.4),   // 0.45 m from the barrier: a static detection
                 obstacle(20, 5.0),   // 1.85 m from it: a false positive near the barrier
                 obstacle(30, 0.0),   // on the road, nothing near: a false positive
                 obstacle(40, 9.0)};  // outside the ROI: ignored
  d.in_roi = {true, true, true, true, false};
  ev.add(f);
  const auto m = ev.metrics().detectors.at("geometric").exact;
  ASSERT_TRUE(m.roi.has_value());
  EXPECT_EQ(m.roi->false_positives, 2u);
  const std::map<std::string, std::size_t> near = {{"barrier", 1}, {"none", 1}};
  EXPECT_EQ(m.roi->false_positives_near_static, near);
  EXPECT_EQ(m.roi->static_detections.at("barrier"), 1u);
  const auto j = lb::eval::to_json(ev.metrics())["detectors"]["geometric"]["exact"]["roi"];
  EXPECT_EQ(j["false_positives_near_static"]["barrier"].get<int>(), 1);
  EXPECT_EQ(j["false_positives_near_static"]["total"].get<int>(), 2);

  Evaluator empty;  // no false positive: an empty list
  EvalFrame g = frame(0, "following", {target(12, 0)});
  g.has_roi = true;
  g.detections["geometric"].obstacles = {obstacle(12.5, 0)};
  g.detections["geometric"].in_roi = {true};
  empty.add(g);
  EXPECT_TRUE(
      empty.metrics().detectors.at("geometric").exact.roi->false_positives_near_static.empty());
}

// associate_frame's nearest static object (it skips objects too far to be nearer) against the
// plain search over every object with footprint_distance_m, on seeded random scenes: the same
// object (by address) and gate decisions for every obstacle, ties and empty inputs included.
TEST(Metrics, NearestStaticSearchMatchesTheFullSearch) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> xy(-30.0, 30.0), size(0.2, 12.0), yaw(-M_PI, M_PI);
  lb::eval::MetricsConfig c;
  int near = 0, none = 0;
  for (int scene = 0; scene < 40; ++scene) {
    std::vector<lb::eval::StaticGt> statics(scene == 0 ? 0 : 1 + scene * 7);
    for (std::size_t k = 0; k < statics.size(); ++k) {
      statics[k].cls = "c" + std::to_string(k % 5);
      statics[k].box_sensor = box(xy(rng), xy(rng), yaw(rng), size(rng), size(rng));
    }
    if (statics.size() > 2) statics[2].box_sensor = statics[1].box_sensor;  // a tie
    std::vector<lb::Obstacle> obs(scene == 1 ? 0 : 30);
    for (lb::Obstacle& o : obs) o = obstacle(xy(rng), xy(rng));
    const auto a = lb::eval::detail::associate_frame({}, obs, statics, c);
    ASSERT_EQ(a.static_cls.size(), obs.size());
    const double gate_m = std::max(c.static_gate_m, c.fp_near_static_m);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string* cls = nullptr;
      double best = gate_m;
      for (const lb::eval::StaticGt& g : statics) {
        const double d =
            lb::eval::detail::footprint_distance_m(g.box_sensor, obs[i].centre.head<2>());
        if (d <= best && (!cls || d < best)) best = d, cls = &g.cls;
      }
      EXPECT_EQ(a.static_cls[i], cls && best <= c.static_gate_m ? cls : nullptr)
          << scene << " " << i;
      EXPECT_EQ(a.near_cls[i], cls && best <= c.fp_near_static_m ? cls : nullptr)
          << scene << " " << i;
      (cls ? near : none) += 1;
    }
  }
  EXPECT_GT(near, 100);  // both cases are exercised
  EXPECT_GT(none, 100);
}

TEST(Metrics, FootprintDistance) {
  const lb::Box3 b = box(10, 0, M_PI / 2, 4.0, 2.0);  // 2 m along x, 4 m along y
  EXPECT_DOUBLE_EQ(lb::eval::detail::footprint_distance_m(b, {10.5, 1.5}), 0.0);
  EXPECT_NEAR(lb::eval::detail::footprint_distance_m(b, {12.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(lb::eval::detail::footprint_distance_m(b, {14.0, 5.0}), std::hypot(3.0, 3.0), 1e-12);
}
