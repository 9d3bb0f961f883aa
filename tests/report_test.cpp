// The report renders (every image decodes as a PNG), is rebuilt from the run folder alone, and
// empty runs give valid JSON with nulls; the comparison of run folders.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/report/report.hpp>
#include <lb/report/report_format.hpp>
#include <lb/report/report_plots.hpp>
#include <sstream>

#include "test_util.hpp"

namespace fs = std::filesystem;
using lb::eval::EvalFrame;

namespace {

using lb_test::slurp;

bool have_gnuplot() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lb_report_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

lb::Obstacle obstacle(double x, double y, double l, double w) {
  lb::Obstacle o;
  o.centre = {x, y, 0.7};
  o.length_m = l;
  o.width_m = w;
  return o;
}

// A short overtaking: the target goes from 12 m ahead to alongside.
lb::eval::Evaluator& fill(lb::eval::Evaluator& ev, lb::eval::ReportData& data) {
  for (int i = 0; i < 40; ++i) {
    EvalFrame f;
    f.frame = i;
    f.t_s = 0.1 * i;
    f.phase = i < 20 ? "following" : "overtaking";
    lb::eval::GtObject t;
    t.actor_id = 2;
    t.is_target = true;
    t.n_points = 50;
    t.box_sensor.centre = {12.0 - 0.3 * i, i < 20 ? 0.0 : 3.5, 0.75};
    t.box_sensor.length_m = 4.5;
    t.box_sensor.width_m = 1.8;
    t.box_sensor.height_m = 1.5;
    f.gt = {t};
    f.rtk_target_xy = t.box_sensor.centre.head<2>() + Eigen::Vector2d(0.3, 0.05);
    const Eigen::Vector3d c = t.box_sensor.centre;
    f.detections["geometric"].obstacles = {obstacle(c.x() - 2.0, c.y(), 3.5, 1.9)};
    f.detections["geometric"].frame_ms = 4.0 + 0.1 * i;
    if (i >= 20)
      f.detections["fcnn"].obstacles = {obstacle(c.x() + 1.7, c.y(), 4.4, 2.2)};
    else
      f.detections["fcnn"];
    f.detections["fcnn"].frame_ms = 20.0;
    f.detections["fcnn"].timings = {{"cnn", 15.0}, {"cluster", 3.0}};
    ev.add(f);
    if (i % 20 == 5) {
      lb::eval::BevSnapshot s;
      s.t_s = f.t_s;
      for (int k = 0; k < 200; ++k)
        s.points.emplace_back(float(c.x() - 2.25), float(c.y() - 0.9 + 0.009 * k), 0.5f);
      s.gt = {t.box_sensor};
      for (const auto& [name, d] : f.detections) s.det[name] = d.obstacles;
      data.bev.push_back(s);
    }
  }
  data.config_text = "scenario: overtaking <test>\nego: {speed_kph: 60}\n";
  return ev;
}

// Every data-URI image in the page, decoded (std::regex recurses too deep on long matches).
std::vector<std::string> images(const std::string& html) {
  std::vector<std::string> out;
  const std::string tag = "src=\"data:image/png;base64,";
  for (std::size_t at = html.find(tag); at != std::string::npos; at = html.find(tag, at)) {
    at += tag.size();
    const std::size_t end = html.find('"', at);
    const auto bytes = lb::report::base64_decode(html.substr(at, end - at));
    out.push_back(bytes ? *bytes : std::string());
  }
  return out;
}

}  // namespace

TEST(ReportFormat, Base64RoundTrip) {
  for (const std::string s : {"", "f", "fo", "foo", "foob", "fooba", "foobar"})
    EXPECT_EQ(*lb::report::base64_decode(lb::report::base64_encode(s)), s);
  EXPECT_EQ(lb::report::base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(lb::report::base64_encode("fo"), "Zm8=");
  EXPECT_FALSE(lb::report::base64_decode("Zm9").has_value());
}

TEST(Report, RendersEveryFigureAndRebuildsFromTheFolder) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path dir = fresh_dir("full");
  lb::eval::Evaluator ev;
  lb::eval::ReportData data;
  fill(ev, data);
  const auto r = lb::report::write_run_report(dir, ev.metrics(), ev.rows(), data);
  EXPECT_TRUE(r.plots_ok) << r.plot_error;
  EXPECT_EQ(r.n_plots, 6u);  // x, y over time, error vs range, availability, 2 BEV
  const std::string html = slurp(dir / "report.html");
  const auto imgs = images(html);
  ASSERT_EQ(imgs.size(), 6u);
  for (const std::string& png : imgs) {
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }
  for (const char* f :
       {"x_loc_time", "y_loc_time", "error_vs_range", "availability_by_phase", "bev_0", "bev_1"})
    EXPECT_TRUE(fs::exists(dir / "plots" / (std::string(f) + ".png"))) << f;
  EXPECT_EQ(html.find("http://"), std::string::npos);  // opens from disk, no network
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_NE(html.find("4.03"), std::string::npos);  // the paper's geometric E[l]
  EXPECT_NE(html.find("no detections while following"), std::string::npos);
  EXPECT_NE(html.find("overtaking &lt;test&gt;"), std::string::npos);  // config, escaped
  const std::string gp = slurp(dir / "plots" / "plots.gp");            // BEV draws both detectors
  EXPECT_NE(gp.find("$det0"), std::string::npos);
  EXPECT_NE(gp.find("$det1"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir / "plots"))
    EXPECT_EQ(e.path().extension() == ".tmp", false) << e.path();

  // `lidarbench report DIR`: the same page again from the files alone.
  fs::remove(dir / "report.html");
  fs::remove_all(dir / "plots");
  const auto again = lb::report::render_report(dir);
  EXPECT_EQ(again.n_plots, 6u);
  EXPECT_EQ(images(slurp(dir / "report.html")).size(), 6u);
  fs::remove_all(dir);
}

// A BEV shows the ego and the boxes with a 15 m margin (at least 60 x 30 m), on a canvas of the
// window's aspect (1 m as wide as high) plus 130 px for the title, labels and key: a revolution's
// points 100 m ahead and behind no longer squeeze the boxes into a strip of a square picture.
TEST(Report, BevViewIsTheInterestingPartAtEqualScale) {
  lb::eval::ReportData data;
  lb::eval::BevSnapshot snap;
  for (int i = -100; i <= 100; ++i) snap.points.emplace_back(float(i), 0.5f * float(i % 7), 0.0f);
  lb::Box3 van;
  van.centre = {10.0, 3.0, 0.0};
  van.length_m = 5.0;
  van.width_m = 2.0;
  snap.gt.push_back(van);
  data.bev.push_back(snap);
  const lb::report::PlotScript s =
      lb::report::plot_script("/tmp/p", {}, nlohmann::json::object(), data);
  ASSERT_EQ(s.plots.size(), 1u);
  // x: [0, 12.5] + 15 m = 42.5 m, widened to 60; y: [0, 4] + 15 m = 34 m.
  EXPECT_NE(s.text.find("size 900,640\n"), std::string::npos) << s.text.substr(0, 400);
  EXPECT_NE(s.text.find("set xrange [-23.75:36.25]\nset yrange [-15:19]\n"), std::string::npos);
}

TEST(Report, ResultsMatchThePaperShapedScenario) {
  lb::eval::Evaluator ev;
  lb::eval::ReportData data;
  fill(ev, data);
  const auto j = lb::eval::to_json(ev.metrics());
  const auto& geo = j["detectors"]["geometric"]["exact"];
  EXPECT_NEAR(geo["x_loc"]["mean_offset_m"].get<double>(), -2.0, 1e-9);
  EXPECT_NEAR(geo["x_loc"]["std_m"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["detectors"]["geometric"]["rtk"]["x_loc"]["mean_offset_m"].get<double>(), -2.3,
              1e-9);
  const auto& fcnn = j["detectors"]["fcnn"]["exact"];
  EXPECT_DOUBLE_EQ(fcnn["availability_by_phase"]["following"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(fcnn["availability_by_phase"]["overtaking"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(fcnn["stage_ms"]["cnn"]["median"].get<double>(), 15.0);
}

TEST(Report, ReportDataRoundTrip) {
  lb::eval::Evaluator ev;
  lb::eval::ReportData data;
  fill(ev, data);
  const auto back = lb::eval::report_data_from_json(lb::eval::to_json(data), "mem");
  ASSERT_EQ(back.bev.size(), 2u);
  EXPECT_EQ(back.config_text, data.config_text);
  EXPECT_EQ(back.bev[1].points.size(), 200u);
  ASSERT_EQ(back.bev[1].det.size(), 2u);
  ASSERT_EQ(back.bev[1].det.at("fcnn").size(), 1u);
  EXPECT_NEAR(back.bev[1].det.at("fcnn")[0].centre.x(), data.bev[1].det.at("fcnn")[0].centre.x(),
              0.005);
  EXPECT_FALSE(back.bev[1].det.at("fcnn")[0].yaw_rad.has_value());
  EXPECT_DOUBLE_EQ(back.bev[1].gt[0].length_m, 4.5);
}

TEST(Report, EmptyRunGivesNullsAndAPage) {
  const fs::path dir = fresh_dir("empty");
  lb::eval::Evaluator ev;
  const auto r = lb::report::write_run_report(dir, ev.metrics(), ev.rows(), {});
  const auto j = nlohmann::json::parse(slurp(dir / "results.json"));
  EXPECT_TRUE(j["detectors"].empty());
  EXPECT_TRUE(j["rtk_error"]["x"]["mean_offset_m"].is_null());
  EXPECT_EQ(r.n_plots, 0u);
  const std::string html = slurp(dir / "report.html");
  EXPECT_NE(html.find("No detector ran"), std::string::npos);
  EXPECT_TRUE(images(html).empty());
  fs::remove_all(dir);
}

TEST(Report, MissingGnuplotStillWritesTheTables) {
  const fs::path dir = fresh_dir("nognuplot");
  lb::eval::Evaluator ev;
  lb::eval::ReportData data;
  fill(ev, data);
  lb::report::ReportOptions opt;
  opt.gnuplot = "/nonexistent/gnuplot";
  const auto r = lb::report::write_run_report(dir, ev.metrics(), ev.rows(), data, opt);
  EXPECT_FALSE(r.plots_ok);
  EXPECT_EQ(r.n_plots, 0u);
  EXPECT_NE(slurp(dir / "report.html").find("Figures incomplete"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Report, MalformedInputsAreConfigErrors) {
  const fs::path dir = fresh_dir("bad");
  std::ofstream(dir / "results.json") << "{\"detectors\": {\n  \"a\": [1,,]}}";
  try {
    lb::report::render_report(dir);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  std::ofstream(dir / "per_frame.csv") << "t_s,frame\n1,2\n";
  EXPECT_THROW(lb::eval::read_per_frame_csv(dir / "per_frame.csv"), lb::ConfigError);
  EXPECT_THROW(lb::report::compare_runs({dir / "nothing_here"}), lb::ConfigError);
  fs::remove_all(dir);
}

TEST(Compare, SideBySideTable) {
  const fs::path a = fresh_dir("cmp_a"), b = fresh_dir("cmp_b");
  lb::eval::Evaluator ev;
  lb::eval::ReportData data;
  fill(ev, data);
  lb::eval::write_eval_outputs(a, ev.metrics(), ev.rows(), data);
  lb::eval::Evaluator empty;
  lb::eval::write_eval_outputs(b, empty.metrics(), empty.rows(), {});
  const auto t = lb::report::compare_runs({a, b});
  ASSERT_EQ(t.rows.size(), 2u);  // the empty run has no detectors
  EXPECT_EQ(t.rows[0].run, "lb_report_test_cmp_a");
  EXPECT_EQ(t.rows[0].detector, "fcnn");
  EXPECT_DOUBLE_EQ(*t.rows[1].values[0], 1.0);    // geometric availability
  EXPECT_NEAR(*t.rows[1].values[2], -2.0, 1e-9);  // geometric x_loc mean
  const std::string text = lb::report::compare_text(t);
  EXPECT_NE(text.find("geometric"), std::string::npos);
  EXPECT_NE(text.find("-2.00"), std::string::npos);
  EXPECT_NE(lb::report::compare_html(t).find("<td class=\"l\">fcnn</td>"), std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
}
