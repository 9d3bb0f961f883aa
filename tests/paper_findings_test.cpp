// The paper's findings on synthetic metrics: the reproduced yes/no rules, the reasons, the JSON
// layout of results.json `paper_findings` and the report's table.
#include <gtest/gtest.h>

#include <lb/eval/paper_findings.hpp>
#include <lb/eval/results.hpp>
#include <lb/report/report.hpp>

namespace {

using lb::eval::DetectorMetrics;
using lb::eval::PaperFinding;
using lb::eval::RunMetrics;
using lb::eval::TargetMetrics;

void set_x(DetectorMetrics& d, double mean, double std, std::size_t n = 100) {
  d.rtk.target.x_loc.mean = mean;
  d.rtk.target.x_loc.std = std;
  d.rtk.target.x_loc.n = n;
}

void set_sizes(DetectorMetrics& d, double l, double sl, double w, double sw) {
  d.rtk.target.length = {100, l, sl};
  d.rtk.target.width = {100, w, sw};
}

TargetMetrics phase(std::size_t frames, std::size_t detected, std::size_t centred_1m) {
  TargetMetrics t;
  t.frames = frames;
  t.detected = detected;
  t.availability = double(detected) / double(frames);
  t.centred_1m = centred_1m;
  t.availability_centre_1m = double(centred_1m) / double(frames);
  return t;
}

// A geometric detector as the paper found it and an FCNN that is not blind in line.
RunMetrics synthetic() {
  RunMetrics m;
  DetectorMetrics& g = m.detectors["geometric"];
  set_x(g, -1.5, 1.6);
  g.rtk.by_phase["following"].x_loc = {40, -1.2, 0.5, 1.3};
  g.rtk.by_phase["offset_following"].x_loc = {60, -1.7, 0.6, 1.8};
  set_sizes(g, 3.0, 1.2, 2.3, 0.4);
  DetectorMetrics& f = m.detectors["fcnn"];
  set_x(f, 0.8, 0.9);
  set_sizes(f, 4.9, 0.7, 2.5, 0.3);
  f.exact.by_phase["following"] = phase(200, 200, 10);  // seen, but a box on the back face
  f.exact.by_phase["offset_following"] = phase(700, 665, 560);
  f.exact.by_phase["overtaking"] = phase(100, 35, 20);
  m.rtk_minus_exact_x = {1000, -1.28, 0.03, 1.28};
  m.rtk_minus_exact_y = {1000, 0.01, 0.02, 0.02};
  return m;
}

const PaperFinding& row(const std::vector<PaperFinding>& v, const std::string& finding,
                        const std::string& detector) {
  for (const PaperFinding& f : v)
    if (f.finding == finding && f.detector == detector) return f;
  throw std::runtime_error("no row " + finding + " / " + detector);
}

lb::eval::PaperFindingsInput grid(int cells, int channels, double range) {
  lb::eval::PaperFindingsInput in;
  in.detectors.push_back({"fcnn", cells, channels, range});
  return in;
}

TEST(PaperFindings, NoDetectorsLeavesTheLeverArmRowWithoutData) {
  const auto v = lb::eval::paper_findings(RunMetrics{});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].finding, "RTK ground truth carries the antenna's lever-arm offset");
  EXPECT_EQ(v[0].detector, "");
  EXPECT_FALSE(v[0].reproduced);
  EXPECT_EQ(v[0].reason, "no frame with an RTK fix");
  EXPECT_FALSE(v[0].bench[0].value.has_value());
}

TEST(PaperFindings, RulesDecideEachRow) {
  const auto v = lb::eval::paper_findings(synthetic(), grid(256, 6, 40));
  ASSERT_EQ(v.size(), 8u);  // geometric 2, fcnn 5, the lever arm
  EXPECT_TRUE(row(v, "geometric x offset vs RTK", "geometric").reproduced);  // negative
  EXPECT_EQ(row(v, "geometric x offset vs RTK", "geometric").reason,
            "mean -1.50 m, sigma 1.60 m (n 100): the paper's sign, 0.59 m from its mean; by "
            "phase: following -1.20 (n 40), offset_following -1.70 (n 60)");
  EXPECT_TRUE(row(v, "FCNN x offset vs RTK", "fcnn").reproduced);  // positive
  // E[l] 3.0 lies within 4.03 +- 1.7, E[w] 2.3 within 2.12 +- 0.37.
  EXPECT_TRUE(row(v, "geometric E[l], sigma_l, E[w], sigma_w", "geometric").reproduced);
  // E[l] 4.9 within 4.48 +- 0.6, E[w] 2.5 outside 2.25 +- 0.23.
  const PaperFinding& fs = row(v, "FCNN E[l], sigma_l, E[w], sigma_w", "fcnn");
  EXPECT_FALSE(fs.reproduced);
  EXPECT_EQ(fs.reason, "E[l] 4.90 within 4.48 +- 0.60, E[w] 2.50 outside 2.25 +- 0.23 (n 100)");
  const PaperFinding& blind = row(v, "FCNN gives no detection while following in line", "fcnn");
  EXPECT_FALSE(blind.reproduced);  // it sees the van in line
  EXPECT_EQ(blind.reason,
            "in-line following 1.00 (n 200 frames), other phases 0.88 (n 800); bounds < 0.3 "
            "and >= 0.7; centre within 1 m: in line 0.05, other phases 0.72 (a box on the face "
            "it sees counts in availability, within the 4 m gate)");
  ASSERT_EQ(blind.bench.size(), 4u);
  EXPECT_DOUBLE_EQ(*blind.bench[1].value, 700.0 / 800.0);
  EXPECT_DOUBLE_EQ(*blind.bench[2].value, 0.05);
  EXPECT_DOUBLE_EQ(*blind.bench[3].value, 580.0 / 800.0);
  const PaperFinding& g = row(v, "FCNN input: Apollo cnnseg, 672 x 672 cells, 6 channels", "fcnn");
  EXPECT_FALSE(g.reproduced);
  EXPECT_EQ(g.reason, "256 cells over +-40 m (0.312 m a cell), 6 channels");
  const PaperFinding& s = row(v, "FCNN sigma_x below geometric sigma_x", "fcnn");
  EXPECT_TRUE(s.reproduced);  // 0.9 < 1.6
  EXPECT_EQ(s.reason, "fcnn 0.90 m vs geometric 1.60 m");
  const PaperFinding& lever = row(v, "RTK ground truth carries the antenna's lever-arm offset", "");
  EXPECT_TRUE(lever.reproduced);  // -1.28 within 0.05 of -1.3
  EXPECT_EQ(lever.reason,
            "RTK - exact x mean -1.28 m (sigma 0.03, n 1000), y mean +0.01 m; within 0.05 m of "
            "-1.30");
}

TEST(PaperFindings, SignsBoundsAndTheGridDecideTheOtherWay) {
  RunMetrics m = synthetic();
  set_x(m.detectors["geometric"], 0.64, 2.09);  // positive: not the paper's
  set_x(m.detectors["fcnn"], -0.2, 2.5);
  set_sizes(m.detectors["geometric"], 0.94, 1.18, 2.23, 0.52);  // E[l] below 4.03 - 1.7
  // Exactly at the bounds: 0.3 is not below 0.3; 0.7 is at least 0.7.
  m.detectors["fcnn"].exact.by_phase["following"] = phase(10, 3, 3);
  m.detectors["fcnn"].exact.by_phase.erase("overtaking");
  m.detectors["fcnn"].exact.by_phase["offset_following"] = phase(10, 7, 7);
  m.rtk_minus_exact_x.mean = -1.2;  // 0.1 from the paper's -1.3
  const auto v = lb::eval::paper_findings(m, grid(672, 6, 70));
  EXPECT_FALSE(row(v, "geometric x offset vs RTK", "geometric").reproduced);
  EXPECT_FALSE(row(v, "FCNN x offset vs RTK", "fcnn").reproduced);
  EXPECT_FALSE(row(v, "geometric E[l], sigma_l, E[w], sigma_w", "geometric").reproduced);
  EXPECT_FALSE(row(v, "FCNN gives no detection while following in line", "fcnn").reproduced);
  EXPECT_FALSE(row(v, "FCNN sigma_x below geometric sigma_x", "fcnn").reproduced);  // 2.5 > 2.09
  EXPECT_TRUE(row(v, "FCNN input: Apollo cnnseg, 672 x 672 cells, 6 channels", "fcnn").reproduced);
  EXPECT_FALSE(row(v, "RTK ground truth carries the antenna's lever-arm offset", "").reproduced);
  m.detectors["fcnn"].exact.by_phase["following"] = phase(10, 2, 2);  // 0.2 < 0.3, others 0.7
  EXPECT_TRUE(
      row(lb::eval::paper_findings(m), "FCNN gives no detection while following in line", "fcnn")
          .reproduced);
}

TEST(PaperFindings, EveryFcnnIsScoredAndAMissingGridIsSaid) {
  RunMetrics m = synthetic();
  m.detectors["fcnn_apollo"] = m.detectors["fcnn"];
  m.detectors["fcnn_apollo"].exact.by_phase["following"] = phase(200, 10, 10);
  m.detectors["geometric_lshape"] = m.detectors["geometric"];
  set_x(m.detectors["geometric_lshape"], -1.0, 0.5);
  const auto v = lb::eval::paper_findings(m, grid(672, 6, 70));
  ASSERT_EQ(v.size(), 15u);  // 2 x 2 geometric, 2 x 5 FCNN, the lever arm
  EXPECT_TRUE(row(v, "FCNN gives no detection while following in line", "fcnn_apollo").reproduced);
  const PaperFinding& g =
      row(v, "FCNN input: Apollo cnnseg, 672 x 672 cells, 6 channels", "fcnn_apollo");
  EXPECT_FALSE(g.reproduced);
  EXPECT_EQ(g.reason, "the detector's grid is not known to the evaluation");
  // The spread is compared with `geometric` itself (1.6), not geometric_lshape (0.5).
  EXPECT_TRUE(row(v, "FCNN sigma_x below geometric sigma_x", "fcnn_apollo").reproduced);
}

TEST(PaperFindings, JsonLayoutAndReportTable) {
  RunMetrics m = synthetic();
  m.paper_findings = lb::eval::paper_findings(m, grid(256, 6, 40));
  const nlohmann::json j = lb::eval::to_json(m);
  ASSERT_TRUE(j.contains("paper_findings"));
  const nlohmann::json& f = j["paper_findings"];
  ASSERT_EQ(f.size(), 8u);
  for (const nlohmann::json& r : f) {
    std::vector<std::string> keys;
    for (const auto& [k, val] : r.items()) keys.push_back(k);
    EXPECT_EQ(keys, (std::vector<std::string>{"bench", "detector", "finding", "paper", "reason",
                                              "reproduced", "source"}));
    EXPECT_TRUE(r["reproduced"].is_boolean());
  }
  EXPECT_EQ(f[0]["finding"], "geometric x offset vs RTK");
  EXPECT_EQ(f[0]["paper"], nlohmann::json({{"mean_m", -2.09}, {"std_m", 1.25}}));
  EXPECT_EQ(f[0]["bench"], nlohmann::json({{"mean_m", -1.5}, {"std_m", 1.6}}));
  EXPECT_EQ(f[0]["source"], "Sec. VI");
  // A run without the block has no key; without data a value is null.
  EXPECT_FALSE(lb::eval::to_json(RunMetrics{}).contains("paper_findings"));
  const nlohmann::json none = lb::eval::to_json(lb::eval::paper_findings(RunMetrics{}));
  EXPECT_TRUE(none[0]["bench"]["x_m"].is_null());
  const std::string html = lb::report::findings_table(j);
  EXPECT_NE(html.find("<h2>The paper's findings</h2>"), std::string::npos);
  EXPECT_NE(html.find("mean_m -2.09; std_m 1.25"), std::string::npos);
  EXPECT_NE(html.find("<td>yes</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>no</td>"), std::string::npos);
  EXPECT_EQ(lb::report::findings_table(lb::eval::to_json(RunMetrics{})), "");
  // The page carries the table after the headline metrics, and none without findings.
  const std::string page = lb::report::report_html(j, {}, {}, "t", "");
  EXPECT_LT(page.find("<h2>Headline metrics</h2>"), page.find("<h2>The paper's findings</h2>"));
  EXPECT_EQ(lb::report::report_html(lb::eval::to_json(RunMetrics{}), {}, {}, "t", "")
                .find("The paper's findings"),
            std::string::npos);
}

}  // namespace
