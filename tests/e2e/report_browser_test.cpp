// report.html as a person sees it (issue 26): Debian's headless Chromium renders the report of
// a short run with the network blocked; no console message, and every figure of the run folder
// is found on the screenshot as drawn and is not blank. (The bird's-eye views' window and
// canvas: Report.BevViewIsTheInterestingPartAtEqualScale in report_test.cpp.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <string>
#include <vector>

#include "../test_util.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(LB_TEST_BIN_DIR) + "/lidarbench";
const char* const kChromium = "/usr/bin/chromium";
const fs::path kDir = fs::temp_directory_path() / "lb_report_browser_test";

const char* const kScenario = R"(name: browser
track: monza
start: {section: Serraglio}
duration_s: 4
vehicles:
  - name: ego
    type: quadricycle
  - name: van
    start: {offset_m: 15}
sensors:
  lidar: {model: vlp16, rotation_hz: 10}
detectors: [geometric]
)";

#define REQUIRE_TOOLS()       \
  if (!fs::exists(kChromium)) \
  GTEST_SKIP() << kChromium << " missing (./lidarbench test installs Debian's chromium)"

struct Rendered {
  int code = -1;
  std::string log;  // Chromium's stderr: console messages are lines with ":CONSOLE"
  cv::Mat screenshot;
};

// Headless, as root needs it (--no-sandbox), with every network access sent to a closed port
// and every host name unresolvable: the report must not need the network.
Rendered render(const fs::path& html, const std::string& name, int width_px, int height_px) {
  const fs::path png = kDir / (name + "_screenshot.png"), log = kDir / (name + "_chromium.log");
  fs::remove(png);
  const std::string cmd =
      std::string("timeout 120 ") + kChromium +
      " --headless --no-sandbox --disable-gpu --hide-scrollbars --enable-logging=stderr"
      " --log-level=0 --proxy-server=http://127.0.0.1:9 --host-resolver-rules='MAP * ~NOTFOUND'"
      " --user-data-dir=" +
      (kDir / (name + "_profile")).string() + " --window-size=" + std::to_string(width_px) + "," +
      std::to_string(height_px) + " --screenshot=" + png.string() + " file://" + html.string() +
      " >/dev/null 2>" + log.string();
  Rendered r;
  r.code = lb_test::capture(cmd).code;
  r.log = lb_test::slurp(log);
  r.screenshot = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
  return r;
}

std::vector<std::string> console_lines(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find(":CONSOLE") != std::string::npos) out.push_back(line);
  return out;
}

// How well `figure` is found in `page` (normalised cross-correlation, 1 = exactly as drawn).
double found_on_page(const cv::Mat& page, const cv::Mat& figure) {
  if (figure.cols > page.cols || figure.rows > page.rows) return 0.0;
  cv::Mat score;
  cv::matchTemplate(page, figure, score, cv::TM_CCOEFF_NORMED);
  double best = 0.0;
  cv::minMaxLoc(score, nullptr, &best);
  return best;
}

// The share of a figure's pixels that are not background: a plot that drew nothing is white.
double ink(const cv::Mat& gray) {
  return double(cv::countNonZero(gray < 250)) / double(gray.total());
}

// The console check can fail: a page that logs an error is caught.
TEST(ReportBrowser, AConsoleErrorIsSeen) {
  REQUIRE_TOOLS();
  fs::create_directories(kDir);
  const fs::path page = kDir / "noisy.html";
  std::ofstream(page) << "<html><body><script>console.error('boom')</script></body></html>";
  const Rendered r = render(page, "noisy", 400, 300);
  ASSERT_EQ(r.code, 0) << r.log;
  const std::vector<std::string> lines = console_lines(r.log);
  ASSERT_EQ(lines.size(), 1u) << r.log;
  EXPECT_NE(lines[0].find("\"boom\""), std::string::npos) << lines[0];
}

TEST(ReportBrowser, AShortRunsReportRendersWithEveryFigure) {
  REQUIRE_TOOLS();
  fs::create_directories(kDir);
  const fs::path scenario = kDir / "browser.yaml", run = kDir / "run";
  std::ofstream(scenario) << kScenario;
  fs::remove_all(run);
  const auto ran = lb_test::capture(kBin + " run " + scenario.string() + " --out " + run.string() +
                                    " --quiet 2>&1");
  ASSERT_EQ(ran.code, 0) << ran.out;
  const fs::path html = run / "report.html";
  const std::string text = lb_test::slurp(html);
  // Self-contained: figures inline, nothing fetched from anywhere.
  EXPECT_FALSE(std::regex_search(text, std::regex("(src|href)\\s*=\\s*\"(https?:|//)")));
  const Rendered r = render(html, "report", 1400, 12000);
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_TRUE(console_lines(r.log).empty()) << r.log;
  ASSERT_FALSE(r.screenshot.empty());
  int figures = 0, bevs = 0;
  for (const auto& e : fs::directory_iterator(run / "plots")) {
    if (e.path().extension() != ".png") continue;
    const cv::Mat figure = cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(figure.empty()) << e.path();
    ++figures;
    EXPECT_GT(found_on_page(r.screenshot, figure), 0.98) << e.path().filename() << " not drawn";
    EXPECT_GT(ink(figure), 0.02) << e.path().filename() << " is blank";
    if (e.path().filename().string().rfind("bev_", 0) == 0) ++bevs;
  }
  EXPECT_GE(figures, 5);  // x_loc, y_loc, error vs range, availability, a BEV at least
  EXPECT_GE(bevs, 1);
}

}  // namespace
