// Point statistics (sim vs real, issue 13): exact counts on a hand-built frame, the empty
// frame, the JSON round trip, and `compare` of a simulated and a replay run folder.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/point_stats.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/replay/replay.hpp>
#include <lb/report/report.hpp>
#include <limits>

namespace fs = std::filesystem;
using lb::eval::PointStats;

namespace {

lb::LidarPoint pt(float x, float y, float z, float intensity, std::uint16_t ring) {
  lb::LidarPoint p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.intensity = intensity;
  p.ring = ring;
  return p;
}

// Five points with known ranges (0.5, 5, 13, 99.99, 150 m), intensities and rings.
lb::LidarFrame hand_built() {
  lb::LidarFrame f;
  f.points = {pt(0.5f, 0, 0, 0.0f, 0), pt(3, 4, 0, 12.7f, 3), pt(0, 12, 5, 255.0f, 3),
              pt(99.99f, 0, 0, 300.0f, 15), pt(0, 0, 150, -4.0f, 2)};
  return f;
}

}  // namespace

TEST(PointStats, ExactCountsOnAHandBuiltFrame) {
  PointStats s;
  s.add(hand_built());
  lb::LidarFrame three;
  three.points = {pt(1.5f, 0, 0, 1, 0), pt(1.5f, 0, 0, 1, 0), pt(0, 2.5f, 0, 1, 1)};
  s.add(three);
  EXPECT_EQ(s.frames(), 2u);
  EXPECT_EQ(s.points(), 8u);
  EXPECT_EQ(s.points_min(), 3u);
  EXPECT_EQ(s.points_max(), 5u);
  EXPECT_DOUBLE_EQ(s.points_mean(), 4.0);
  // Rings 0..15: 0 -> 1 + 2, 1 -> 1, 2 -> 1, 3 -> 2, 15 -> 1.
  const std::vector<std::uint64_t> rings = {3, 1, 1, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  EXPECT_EQ(s.returns_per_ring(), rings);
  const auto& r = s.range_hist();
  EXPECT_EQ(r[0], 1u);              // 0.5 m
  EXPECT_EQ(r[1], 2u);              // 1.5 m twice
  EXPECT_EQ(r[2], 1u);              // 2.5 m
  EXPECT_EQ(r[5], 1u);              // 3-4-5
  EXPECT_EQ(r[13], 1u);             // 5-12-13
  EXPECT_EQ(r[99], 1u);             // 99.99 m
  EXPECT_EQ(s.range_beyond(), 1u);  // 150 m
  std::uint64_t in_bins = 0;
  for (auto c : r) in_bins += c;
  EXPECT_EQ(in_bins, 7u);
  const auto& i = s.intensity_hist();
  EXPECT_EQ(i[0], 2u);  // 0 and -4 (clamped)
  EXPECT_EQ(i[1], 3u);
  EXPECT_EQ(i[12], 1u);   // 12.7 floors to 12
  EXPECT_EQ(i[255], 2u);  // 255 and 300 (clamped)
  EXPECT_EQ(s.invalid(), 0u);
}

TEST(PointStats, EmptyFrameAndNoFrames) {
  PointStats none;
  EXPECT_EQ(none.frames(), 0u);
  EXPECT_DOUBLE_EQ(none.points_mean(), 0.0);
  EXPECT_EQ(none.to_json()["points"]["per_revolution_min"], 0);
  PointStats s;
  s.add(lb::LidarFrame{});
  EXPECT_EQ(s.frames(), 1u);
  EXPECT_EQ(s.points(), 0u);
  EXPECT_EQ(s.points_min(), 0u);
  EXPECT_EQ(s.points_max(), 0u);
  EXPECT_TRUE(s.returns_per_ring().empty());
  s.add(hand_built());
  EXPECT_EQ(s.points_min(), 0u);  // the empty revolution stays the minimum
  EXPECT_EQ(s.points_max(), 5u);
}

TEST(PointStats, NonFinitePointsCountAsInvalidOnly) {
  lb::LidarFrame f;
  f.points = {pt(std::numeric_limits<float>::quiet_NaN(), 0, 0, 1, 0),
              pt(1, 0, 0, std::numeric_limits<float>::infinity(), 0), pt(1, 0, 0, 1, 0)};
  PointStats s;
  s.add(f);
  EXPECT_EQ(s.points(), 3u);
  EXPECT_EQ(s.invalid(), 2u);
  EXPECT_EQ(s.range_hist()[1], 1u);
}

TEST(PointStats, JsonRoundTripAndBadFiles) {
  PointStats s;
  s.add(hand_built());
  s.add(lb::LidarFrame{});
  const PointStats back = PointStats::from_json(s.to_json(), "x.json");
  EXPECT_EQ(back.to_json(), s.to_json());
  nlohmann::json bad = s.to_json();
  bad["range_hist"]["counts"].erase(0);
  EXPECT_THROW(PointStats::from_json(bad, "x.json"), lb::ConfigError);
  EXPECT_THROW(PointStats::from_json(nlohmann::json::array(), "x.json"), lb::ConfigError);
  EXPECT_THROW(PointStats::from_json(nullptr, "x.json"), lb::ConfigError);
}

// A simulated run (results.json + point_stats.json) and a replay without labels (only
// point_stats.json) side by side.
TEST(PointStats, CompareShowsBothRunsStats) {
  const fs::path dir = fs::temp_directory_path() / "lb_point_stats_test";
  fs::remove_all(dir);
  const fs::path sim = dir / "sim_run", real = dir / "real_run";
  fs::create_directories(sim);
  fs::create_directories(real);
  PointStats a, b;
  a.add(hand_built());
  lb::LidarFrame f;
  for (int k = 0; k < 40; ++k)
    f.points.push_back(pt(float(k), 1, 0, float(k), std::uint16_t(k % 16)));
  b.add(f);
  b.add(f);
  lb::eval::write_point_stats(sim / "point_stats.json", a);
  lb::eval::write_point_stats(real / "point_stats.json", b);
  lb::write_file_atomic(sim / "run.json", R"({"scenario": "s", "status": "complete"})");
  lb::write_file_atomic(real / "run.json", R"({"command": "detect", "status": "complete"})");
  lb::write_file_atomic(sim / "results.json",
                        R"({"detectors": {"geometric": {"exact": {"availability": 0.75}}}})");
  const lb::report::CompareTable t = lb::report::compare_runs({sim, real});
  ASSERT_EQ(t.rows.size(), 1u);
  ASSERT_EQ(t.point_stats.size(), 2u);
  EXPECT_EQ(t.point_stats[0].kind, "sim");
  EXPECT_EQ(t.point_stats[1].kind, "replay");
  EXPECT_EQ(t.point_stats[1].stats.points(), 80u);
  const std::string text = lb::report::compare_text(t);
  EXPECT_NE(text.find("point statistics"), std::string::npos) << text;
  const std::string html = lb::report::compare_html(t);
  EXPECT_NE(html.find("Point statistics (sim vs real)"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"l\">sim_run</td><td class=\"l\">sim</td><td>1</td><td>5.0</td>"),
            std::string::npos)
      << html.substr(0, 4000);
  EXPECT_NE(
      html.find("<td class=\"l\">real_run</td><td class=\"l\">replay</td><td>2</td><td>40.0</td>"),
      std::string::npos);
  EXPECT_NE(html.find("<td>0.750</td>"), std::string::npos);  // the metrics table still there
  // Figures are embedded when gnuplot is there; the page says why when it is not.
  const bool figures = html.find("data:image/png;base64,") != std::string::npos;
  const bool why = html.find("Figures missing") != std::string::npos;
  EXPECT_TRUE(figures || why);
  const std::string no_gp = lb::report::compare_html(t, "/nonexistent/gnuplot");
  EXPECT_NE(no_gp.find("Figures missing: cannot run /nonexistent/gnuplot"), std::string::npos);
  // A folder with neither file is still an error.
  EXPECT_THROW(lb::report::compare_runs({dir / "nothing"}), lb::ConfigError);
}

// `lidarbench detect` writes the statistics of every frame it read, labelled or not.
TEST(PointStats, ReplayRunWritesPointStats) {
  const fs::path dir = fs::temp_directory_path() / "lb_point_stats_replay";
  fs::remove_all(dir);
  fs::create_directories(dir / "clouds");
  lb::LidarFrame f = hand_built();
  f.points.resize(4);  // the 150 m point would be fine too; keep the cloud small
  lb::write_pcd(f, dir / "clouds" / "000000.pcd");
  lb::write_pcd(lb::LidarFrame{}, dir / "clouds" / "000001.pcd");
  lb::ReplayOptions o;
  o.detector = "geometric";
  o.inputs = {(dir / "clouds").string()};
  o.out_dir = dir / "out";
  lb::run_replay(o);
  const PointStats s = lb::eval::read_point_stats(dir / "out" / "point_stats.json");
  EXPECT_EQ(s.frames(), 2u);
  EXPECT_EQ(s.points(), 4u);
  EXPECT_EQ(s.points_min(), 0u);
  EXPECT_EQ(s.points_max(), 4u);
  EXPECT_EQ(s.range_hist()[99], 1u);
  EXPECT_EQ(s.intensity_hist()[255], 2u);
}
