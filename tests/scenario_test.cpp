// The scenario loader: the shipped scenarios load; malformed ones give one line naming the
// file, the line and the field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kSrc = LB_SOURCE_DIR;

// Per process: ctest runs this file's tests in parallel processes, which must not overwrite
// one another's bad.yaml (a test read another's file, failing now and then).
std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("lb_scenario_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

const char* kValid = R"(name: t
track: monza
start: {section: Serraglio}
duration_s: 10
vehicles:
  - name: ego
    type: quadricycle
    start: {lane: 0, speed_mps: 10}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}
  - name: van
    start: {offset_m: 20}
    behaviours:
      - {at: {t_s: 0}, do: cruise, speed_mps: 12}
)";

// Loads `text` with `from` replaced by `to` and returns the error message ("" when it loads).
std::string error_of(const std::string& from, const std::string& to) {
  std::string text = kValid;
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    lb::load_scenario_file(write_temp("bad.yaml", text));
  } catch (const lb::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* f : {"monza_serraglio_parabolica", "monza_inline_following", "following",
                        "overtake_left", "target_overtakes", "full_lap", "side_by_side"}) {
    const lb::ScenarioConfig c = lb::load_scenario_file(kSrc + "/scenarios/" + f + ".yaml");
    EXPECT_EQ(c.vehicles.size(), 2u) << f;
    EXPECT_GT(c.duration_s, 0) << f;
  }
}

// The keys docs/scenarios.md documents: the first cell (in backticks) of every row of a table
// whose header row starts "| Key |".
std::set<std::string> documented_keys() {
  std::ifstream in(kSrc + "/docs/scenarios.md");
  EXPECT_TRUE(in) << "docs/scenarios.md";
  std::set<std::string> keys;
  bool in_table = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| Key |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (line.rfind("|", 0) != 0) in_table = false;
    if (!in_table || line.rfind("|---", 0) == 0) continue;
    const std::size_t a = line.find('`'), b = line.find('`', a + 1);
    EXPECT_TRUE(a == 2 && b != std::string::npos) << "a key row without a `key`: " << line;
    if (a == 2 && b != std::string::npos) keys.insert(line.substr(a + 1, b - a - 1));
  }
  return keys;
}

// The format reference cannot drift from the loader: the fields load_scenario_file asks for
// while loading every shipped scenario and one with every optional block are exactly the keys
// docs/scenarios.md tabulates.
TEST(Scenario, FormatReferenceListsExactlyTheLoadersKeys) {
  std::vector<std::string> files = {kSrc + "/tests/data/scenario_every_block.yaml"};
  for (const char* dir : {"/scenarios", "/scenarios/ci"})
    for (const auto& e : fs::directory_iterator(kSrc + dir))
      if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  EXPECT_GE(files.size(), 10u);
  lb::FieldLog asked;
  for (const std::string& f : files) lb::load_scenario_file(f, &asked);
  const std::set<std::string> documented = documented_keys();
  for (const std::string& k : asked)
    EXPECT_EQ(documented.count(k), 1u) << "read by the loader, not in docs/scenarios.md: " << k;
  for (const std::string& k : documented)
    EXPECT_EQ(asked.count(k), 1u) << "in docs/scenarios.md, not read by the loader: " << k;
  // List indices are folded, and the track's and the LiDAR model's own keys are not logged.
  EXPECT_EQ(asked.count("vehicles[].behaviours[].at.gap_above_m"), 1u);
  EXPECT_EQ(asked.count("polyline") + asked.count("elevation_deg"), 0u);
}

// The reference's example (the ```yaml block of docs/scenarios.md) is a valid scenario.
TEST(Scenario, FormatReferenceExampleLoads) {
  std::ifstream in(kSrc + "/docs/scenarios.md");
  std::string text, line;
  bool in_block = false;
  while (std::getline(in, line)) {
    if (line == "```yaml" || (in_block && line == "```")) {
      in_block = !in_block;
      continue;
    }
    if (in_block) text += line + "\n";
  }
  ASSERT_NE(text.find("vehicles:"), std::string::npos);
  const lb::ScenarioConfig c = lb::load_scenario_file(write_temp("example.yaml", text));
  EXPECT_EQ(c.vehicles.size(), 2u);
  EXPECT_EQ(c.assertions.size(), 1u);
}

// A model named relative to the scenario resolves once, whatever params follow it and however
// the scenario itself is named (a relative path from the working folder used to be re-prefixed
// once per later param: scenarios/scenarios/.../models/...).
TEST(Scenario, ModelPathResolvesOnceFromARelativeScenarioPath) {
  const fs::path cwd = fs::current_path();
  fs::current_path(kSrc);
  try {
    const lb::ScenarioConfig c =
        lb::load_scenario_file("scenarios/monza_serraglio_parabolica.yaml");
    fs::current_path(cwd);
    ASSERT_EQ(c.detectors.size(), 4u);
    EXPECT_EQ(c.detectors[2].params.at("model"), "models/fcnn672.onnx");
    EXPECT_EQ(c.detectors[3].params.at("model"), "models/fcnn_apollo.onnx");
    // Every FCNN of the paper's run at the paper's input (issue 19 item 3).
    for (const std::size_t i : {std::size_t(2), std::size_t(3)}) {
      EXPECT_EQ(c.detectors[i].params.at("grid"), "672") << c.detectors[i].name;
      EXPECT_EQ(c.detectors[i].params.at("range_m"), "70") << c.detectors[i].name;
      EXPECT_EQ(c.detectors[i].params.at("channels"), "6") << c.detectors[i].name;
    }
    EXPECT_TRUE(c.paper_findings);  // evaluation.paper_findings: the paper's run only
    EXPECT_FALSE(
        lb::load_scenario_file(kSrc + "/scenarios/monza_inline_following.yaml").paper_findings);
  } catch (...) {
    fs::current_path(cwd);
    throw;
  }
}

TEST(Scenario, ValidFileFillsTheConfig) {
  const lb::ScenarioConfig c = lb::load_scenario_file(write_temp("ok.yaml", kValid));
  EXPECT_EQ(c.name, "t");
  EXPECT_DOUBLE_EQ(c.duration_s, 10);
  EXPECT_DOUBLE_EQ(c.traffic.step_s, 0.05);
  ASSERT_EQ(c.vehicles.size(), 2u);
  EXPECT_EQ(c.vehicles[0].type.name, "quadricycle");
  EXPECT_NEAR(c.vehicles[1].start_s_m - c.vehicles[0].start_s_m, 20.0, 1e-9);
  EXPECT_EQ(c.vehicles[0].timeline[0].kind, lb::BehaviourKind::kFollow);
}

// The track is loaded once, by the loader, and kept: the runner and `lidar --time` take that one;
// a config built in code has none and gets its track by name.
TEST(Scenario, TrackLoadedOnceAndKept) {
  const lb::ScenarioConfig c = lb::load_scenario_file(write_temp("track.yaml", kValid));
  ASSERT_NE(c.track_loaded, nullptr);
  EXPECT_EQ(lb::scenario_track(c), c.track_loaded);  // the same object, not a second load
  lb::ScenarioConfig in_code;
  in_code.track = c.track;
  ASSERT_EQ(in_code.track_loaded, nullptr);
  const auto loaded = lb::scenario_track(in_code);
  ASSERT_NE(loaded, nullptr);
  EXPECT_DOUBLE_EQ(loaded->length_m(), c.track_loaded->length_m());
  in_code.track = "no_such_track";
  EXPECT_THROW(lb::scenario_track(in_code), lb::ConfigError);
}

TEST(Scenario, UnknownKeyNamesFileLineAndField) {
  const std::string e = error_of("duration_s: 10", "duration_s: 10\ncolour: red");
  EXPECT_NE(e.find("bad.yaml:5: field 'colour': unknown key"), std::string::npos) << e;
}

TEST(Scenario, WrongType) {
  const std::string e = error_of("duration_s: 10", "duration_s: ten");
  EXPECT_NE(e.find(":4: field 'duration_s': wrong type"), std::string::npos) << e;
}

TEST(Scenario, NegativeDuration) {
  const std::string e = error_of("duration_s: 10", "duration_s: -3");
  EXPECT_NE(e.find(":4: field 'duration_s': must be positive"), std::string::npos) << e;
}

TEST(Scenario, KittiTrackingNeedsALidar) {
  const std::string e =
      error_of("duration_s: 10", "duration_s: 10\noutputs: {kitti_tracking: true}");
  EXPECT_NE(e.find(":5: field 'outputs.kitti_tracking': needs a sensors.lidar block"),
            std::string::npos)
      << e;
  EXPECT_EQ(error_of("duration_s: 10",
                     "duration_s: 10\noutputs: {kitti_tracking: true}\n"
                     "sensors: {lidar: {model: vlp16}}"),
            "");
}

TEST(Scenario, UnknownSection) {
  const std::string e = error_of("section: Serraglio", "section: Nowhere");
  EXPECT_NE(e.find(":3: field 'start.section'"), std::string::npos) << e;
  EXPECT_NE(e.find("Nowhere"), std::string::npos) << e;
}

TEST(Scenario, UnknownBehaviourAndTarget) {
  EXPECT_NE(error_of("do: cruise", "do: fly").find("field 'vehicles[1].behaviours[0].do'"),
            std::string::npos);
  EXPECT_NE(error_of("target: van", "target: bus").find("behaviour target 'bus'"),
            std::string::npos);
}

TEST(Scenario, UnknownTriggerListsTheKnownOnes) {
  EXPECT_NE(error_of("{t_s: 0}, do: cruise", "{t_sec: 0}, do: cruise")
                .find(":14: field 'vehicles[1].behaviours[0].at.t_sec': unknown key (known: "
                      "gap_above_m, gap_below_m, s_m, t_s)"),
            std::string::npos);
}

TEST(Scenario, BadLaneAndTrigger) {
  EXPECT_NE(error_of("lane: 0", "lane: 7").find("field 'vehicles[0].start.lane'"),
            std::string::npos);
  EXPECT_NE(error_of("{t_s: 0}, do: cruise", "{}, do: cruise")
                .find("needs exactly one of t_s, s_m, gap_below_m, gap_above_m"),
            std::string::npos);
}

TEST(Scenario, MissingFileAndSyntaxError) {
  try {
    lb::load_scenario_file("/nonexistent/x.yaml");
    FAIL();
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
  EXPECT_THROW(lb::load_scenario_file(write_temp("syntax.yaml", "name: [unclosed\n")),
               lb::ConfigError);
  EXPECT_THROW(lb::load_scenario_file(write_temp("empty.yaml", "")), lb::ConfigError);
}

}  // namespace

namespace {

lb::ScenarioConfig load_with(const std::string& extra) {
  return lb::load_scenario_file(write_temp("eval.yaml", std::string(kValid) + extra));
}

}  // namespace

TEST(Scenario, EvaluationBlockDefaults) {
  // No detectors: no tracker, no warm-up; the ROI is the track's with a 1 m margin.
  lb::ScenarioConfig c = load_with("");
  EXPECT_DOUBLE_EQ(c.evaluation.warmup_s, 0.0);
  EXPECT_EQ(c.roi.kind, lb::RoiConfig::Kind::kTrack);
  EXPECT_DOUBLE_EQ(c.roi.margin_m, 1.0);
  // geometric tracks: confirmed on the 3rd frame, 2 periods after the first; at 20 Hz 0.1 s.
  c = load_with("sensors:\n  lidar: {model: vlp16}\ndetectors: [geometric]\n");
  EXPECT_DOUBLE_EQ(c.evaluation.warmup_s, 0.2);
  c = load_with("sensors:\n  lidar: {model: vlp16, rotation_hz: 20}\ndetectors: [geometric]\n");
  EXPECT_DOUBLE_EQ(c.evaluation.warmup_s, 0.1);
  c = load_with(
      "sensors:\n  lidar: {model: vlp16}\n"
      "detectors: [{name: geometric, params: {track_confirm_hits: 5}},"
      " {name: geometric_lshape, params: {output_unconfirmed: true}}]\n");
  EXPECT_DOUBLE_EQ(c.evaluation.warmup_s, 0.4);
  c = load_with(
      "sensors:\n  lidar: {model: vlp16}\n"
      "detectors: [{name: geometric, params: {tracking: false}}]\n");
  EXPECT_DOUBLE_EQ(c.evaluation.warmup_s, 0.0);
}

TEST(Scenario, EvaluationBlockValues) {
  const lb::ScenarioConfig c = load_with("evaluation:\n  warmup_s: 1.5\n  roi: {kind: none}\n");
  EXPECT_DOUBLE_EQ(c.evaluation.warmup_s, 1.5);
  EXPECT_EQ(c.roi.kind, lb::RoiConfig::Kind::kNone);
  EXPECT_DOUBLE_EQ(load_with("evaluation: {roi: {margin_m: 0.5}}\n").roi.margin_m, 0.5);
  const auto error = [](const std::string& extra) {
    try {
      load_with(extra);
    } catch (const lb::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("evaluation: {roi: {kind: map}}\n")
                .find("field 'evaluation.roi.kind': must be track or none"),
            std::string::npos);
  EXPECT_NE(error("evaluation: {warmup_s: 11}\n")
                .find("field 'evaluation.warmup_s': must be in [0, duration_s"),
            std::string::npos);
  EXPECT_NE(error("evaluation: {roi: {margin_m: -1}}\n").find("field 'evaluation.roi.margin_m'"),
            std::string::npos);
  EXPECT_NE(error("evaluation: {gate: 3}\n").find("field 'evaluation.gate': unknown key"),
            std::string::npos);
}

TEST(Scenario, AssertionsAreCheckedWhenTheScenarioLoads) {
  const std::string base = "sensors:\n  lidar: {model: vlp16}\ndetectors: [geometric]\n";
  EXPECT_NO_THROW(
      load_with(base + "assertions:\n  - {detector: geometric, metric: tracking.mota, min: 0}\n"
                       "  - {detector: geometric, metric: roi.precision, min: 0}\n"));
  try {
    load_with(base + "assertions:\n  - {detector: geometric, metric: roi.precison, min: 0}\n");
    ADD_FAILURE() << "no error";
  } catch (const lb::ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("field 'assertions[0].metric': no metric 'roi.precison': no "
                     "'precison' under 'roi' (valid: false_positives, false_positives_near_static, "
                     "hits, misses, pr, precision, recall, static_detections)"),
              std::string::npos)
        << w;
  }
  try {
    load_with(base + "assertions:\n  - {detector: fcnn, metric: recall, min: 0}\n");
    ADD_FAILURE() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no detector 'fcnn' in this scenario"), std::string::npos)
        << e.what();
  }
}
