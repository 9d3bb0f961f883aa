// Studies and sweeps (docs/sweeps.md): grid expansion, bad study files, patched scenarios,
// resume, failures and shard/merge equivalence (a scripted stand-in for `run`), and the real
// binary on studies/quick.yaml.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <lb/sweeps/study.hpp>
#include <lb/sweeps/sweep.hpp>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kSrc = LB_SOURCE_DIR;
const std::string kQuick = kSrc + "/studies/quick.yaml";

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("lb_sweep_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A study text whose base is the following scenario (labelled as if in studies/).
lb::Study study(const std::string& body) {
  return lb::load_study_text("base: ../scenarios/following.yaml\n" + body,
                             kSrc + "/studies/test.yaml");
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The ConfigError's field ("" when none was thrown).
std::string error_field(const std::string& body, std::string* what = nullptr) {
  try {
    study(body);
  } catch (const lb::ConfigError& e) {
    if (what) *what = e.what();
    return e.field();
  }
  return "";
}

}  // namespace

TEST(Study, QuickGridOrderAndCount) {
  const lb::Study s = lb::load_study_file(kQuick);
  EXPECT_EQ(s.name, "quick");
  EXPECT_EQ(s.base, kSrc + "/scenarios/following.yaml");
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].path, "sensors.lidar.rotation_hz");
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"0.2", "0.4"}));
  ASSERT_EQ(s.point_count(), 4u);
  // The last axis varies fastest.
  EXPECT_EQ(lb::study_point_values(s, 0), (std::vector<std::string>{"10", "0.2"}));
  EXPECT_EQ(lb::study_point_values(s, 1), (std::vector<std::string>{"10", "0.4"}));
  EXPECT_EQ(lb::study_point_values(s, 2), (std::vector<std::string>{"20", "0.2"}));
  EXPECT_EQ(lb::study_point_values(s, 3), (std::vector<std::string>{"20", "0.4"}));
  EXPECT_THROW(lb::study_point_values(s, 4), std::out_of_range);
  EXPECT_EQ(s.metrics, lb::default_study_metrics());
}

TEST(Study, RangesWithFloatSteps) {
  const lb::Study s = study(
      "axes:\n  sensors.lidar.mount.z_m: {from: 1.6, to: 1.9, step: 0.3}\n"
      "  sensors.lidar.dropout_probability: {from: 0, to: 0.3, step: 0.1}\n"
      "  seed: [1, 2, 3]\n");
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"1.6", "1.9"}));
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(s.point_count(), 2u * 4u * 3u);
  EXPECT_EQ(lb::study_point_values(s, 23), (std::vector<std::string>{"1.9", "0.3", "3"}));
  EXPECT_EQ(lb::study_point_values(s, 13), (std::vector<std::string>{"1.9", "0", "2"}));
  // No axes: the base alone is the one point.
  EXPECT_EQ(study("name: one\n").point_count(), 1u);
}

TEST(Study, BadStudiesNameTheField) {
  std::string what;
  EXPECT_EQ(error_field("axes:\n  sensors.lidar.rotaton_hz: [10]\n", &what),
            "axes.sensors.lidar.rotaton_hz");
  EXPECT_NE(what.find("test.yaml:3:"), std::string::npos) << what;
  EXPECT_NE(what.find("rotaton_hz"), std::string::npos) << what;
  EXPECT_EQ(error_field("axes:\n  seed: []\n"), "axes.seed");
  EXPECT_EQ(error_field("axes:\n  seed: 3\n"), "axes.seed");
  EXPECT_EQ(error_field("axes:\n  seed: [1, 1]\n"), "axes.seed");
  EXPECT_EQ(error_field("axes:\n  duration_s: {from: 1, to: 2, step: 0}\n"),
            "axes.duration_s.step");
  EXPECT_EQ(error_field("axes:\n  duration_s: {from: 3, to: 2, step: 1}\n"), "axes.duration_s.to");
  EXPECT_EQ(error_field("axes:\n  duration_s: {from: 1, to: 2}\n"), "axes.duration_s.step");
  EXPECT_EQ(error_field("axes:\n  duration_s: {from: 0, to: 1e9, step: 1e-3}\n"),
            "axes.duration_s.step");
  // A value the scenario loader rejects fails at study load, on that axis.
  EXPECT_EQ(error_field("axes:\n  sensors.lidar.rotation_hz: [10, 50]\n", &what),
            "axes.sensors.lidar.rotation_hz");
  EXPECT_NE(what.find("value 50"), std::string::npos) << what;
  EXPECT_EQ(error_field("axes:\n  sensors.lidar.model: [vlp16, nosuch]\n"),
            "axes.sensors.lidar.model");
  // Values that pass alone but not together (the HDL-64E tops out at 15 Hz): the point.
  EXPECT_EQ(error_field("axes:\n  sensors.lidar.model: [vlp16, hdl64e]\n"
                        "  sensors.lidar.rotation_hz: [10, 20]\n",
                        &what),
            "axes");
  EXPECT_NE(what.find("point 3 (sensors.lidar.model=hdl64e, sensors.lidar.rotation_hz=20)"),
            std::string::npos)
      << what;
  EXPECT_EQ(error_field("axes:\n  detectors.nosuch.params.cell_size_m: [0.2]\n"),
            "axes.detectors.nosuch.params.cell_size_m");
  EXPECT_EQ(error_field("axes:\n  detectors.geometric.params.cell_size_m: [-1]\n"),
            "axes.detectors.geometric.params.cell_size_m");
  EXPECT_EQ(error_field("axes:\n  duration_s.x: [1]\n"), "axes.duration_s.x");
  EXPECT_EQ(error_field("axes:\n  a..b: [1]\n"), "axes.a..b");
  EXPECT_EQ(error_field("axes:\n  name: [a, b]\n"), "axes.name");
  EXPECT_EQ(error_field("overrides:\n  duration_s: -1\n"), "overrides");
  EXPECT_EQ(error_field("metrics: []\n"), "metrics");
  EXPECT_EQ(error_field("metrics: [exact.availability, 'a b']\n"), "metrics");
  EXPECT_EQ(error_field("colour: red\n"), "colour");
  EXPECT_THROW(lb::load_study_text("name: x\n", "x.yaml"), lb::ConfigError);  // no base
  EXPECT_THROW(lb::load_study_text("base: [", "x.yaml"), lb::ConfigError);
  EXPECT_THROW(lb::load_study_text("- 1\n", "x.yaml"), lb::ConfigError);
  EXPECT_THROW(lb::load_study_text("base: nosuch.yaml\n", "x.yaml"), lb::ConfigError);
  EXPECT_THROW(lb::load_study_file("/nonexistent/study.yaml"), lb::ConfigError);
}

TEST(Study, PatchedScenarioContent) {
  const lb::Study s = lb::load_study_file(kQuick);
  const std::string text = lb::study_point_scenario(s, 3);
  const lb::YamlNode doc = lb::load_yaml_text(text, "point.yaml");
  const lb::YamlNode lidar = doc.get("sensors").get("lidar");
  EXPECT_EQ(doc.get("name").scalar(), "quick-0003");
  EXPECT_EQ(doc.get("duration_s").number().value_or(-1), 3.0);
  EXPECT_EQ(lidar.get("rotation_hz").number().value_or(-1), 20.0);
  EXPECT_EQ(lidar.get("model").scalar(), "vlp16");
  ASSERT_EQ(doc.get("detectors").size(), 1u);
  EXPECT_EQ(doc.get("detectors")[0].get("name").scalar(), "geometric");
  EXPECT_EQ(doc.get("detectors")[0].get("params").get("cell_size_m").number().value_or(-1), 0.4);
  EXPECT_EQ(doc.get("outputs").get("report").scalar(), "false");
  // The scenario loads from anywhere and says what the point says.
  const fs::path file = temp_dir("patched") / "scenario.yaml";
  std::ofstream(file) << text;
  const lb::ScenarioConfig cfg = lb::load_scenario_file(file.string());
  EXPECT_EQ(cfg.lidar.rotation_hz, 20.0);
  EXPECT_EQ(cfg.duration_s, 3.0);
  EXPECT_EQ(cfg.detectors.at(0).params.at("cell_size_m"), "0.4");
  EXPECT_EQ(cfg.seed, 11u);
  // The same point, the same bytes.
  EXPECT_EQ(lb::study_point_scenario(lb::load_study_file(kQuick), 3), text);
}

TEST(Study, RelativePathsBecomeAbsolute) {
  // The paper scenario names its FCNN model relative to itself; a study overrides the track
  // with a path relative to the study file.
  const lb::Study s = lb::load_study_text(
      "base: ../scenarios/monza_serraglio_parabolica.yaml\n"
      "overrides:\n  track: ../sim/tracks/monza.yaml\n",
      kSrc + "/studies/paths.yaml");
  const lb::YamlNode doc = lb::load_yaml_text(lb::study_point_scenario(s, 0), "point.yaml");
  EXPECT_EQ(doc.get("track").scalar(), kSrc + "/sim/tracks/monza.yaml");
  EXPECT_EQ(doc.get("detectors")[2].get("params").get("model").scalar(),
            kSrc + "/models/fcnn672.onnx");
  EXPECT_EQ(doc.get("detectors")[0].scalar(), "geometric");
}

// studies/weather.yaml (docs/sweeps.md): the whole paper run at every point, fog down to MOR
// 10 m (the van stays within 22 m: at 30 m it keeps its returns), with the range-bin metrics.
TEST(Study, WeatherCoversTheWholePaperRunAndFiveVisibilities) {
  const lb::Study s = lb::load_study_file(kSrc + "/studies/weather.yaml");
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"1000", "100", "30", "20", "10"}));
  EXPECT_EQ(s.point_count(), 20u);
  EXPECT_NE(std::find(s.metrics.begin(), s.metrics.end(), "exact.by_range.2.availability"),
            s.metrics.end());
  for (const std::size_t i : {std::size_t(0), std::size_t(19)}) {
    const fs::path file = temp_dir("weather") / "scenario.yaml";
    std::ofstream(file) << lb::study_point_scenario(s, i);
    const lb::ScenarioConfig cfg = lb::load_scenario_file(file.string());
    EXPECT_EQ(cfg.duration_s, 240.0);
    EXPECT_EQ(cfg.detectors.size(), 4u);
  }
}

// studies/training_domain.yaml (docs/paper.md): the 64- and the 16-beam-trained FCNNs, both on
// every point (paired on the same frames), at 16, 32 and 64 beams, in one window holding
// staggered and in-line following.
TEST(Study, TrainingDomainPairsTheModelsOnEachSensor) {
  const lb::Study s = lb::load_study_file(kSrc + "/studies/training_domain.yaml");
  ASSERT_EQ(s.axes.size(), 1u);
  EXPECT_EQ(s.axes[0].path, "sensors.lidar.model");
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"vlp16", "hdl32e", "hdl64e"}));
  for (std::size_t i = 0; i < s.point_count(); ++i) {
    const fs::path file = temp_dir("domain") / "scenario.yaml";
    std::ofstream(file) << lb::study_point_scenario(s, i);
    const lb::ScenarioConfig cfg = lb::load_scenario_file(file.string());
    EXPECT_EQ(cfg.lidar.spec.name, s.axes[0].values[i]);
    ASSERT_EQ(cfg.detectors.size(), 3u);
    EXPECT_EQ(cfg.detectors[0].name, "fcnn_apollo");  // the 64-beam recipe, retrained
    EXPECT_EQ(cfg.detectors[0].params.at("model"), kSrc + "/models/fcnn_apollo_park.onnx");
    EXPECT_EQ(cfg.detectors[1].name, "fcnn_apollo16");
    EXPECT_EQ(cfg.detectors[1].params.count("model"), 0u);  // its card's default model
    EXPECT_EQ(cfg.detectors[2].params.at("model"), kSrc + "/models/fcnn_apollo.onnx");
    EXPECT_EQ(cfg.detectors[2].params.at("grid"), "672");
    EXPECT_EQ(cfg.duration_s, 30.0);
  }
  const auto has = [&](const std::string& m) {
    return std::find(s.metrics.begin(), s.metrics.end(), m) != s.metrics.end();
  };
  EXPECT_TRUE(has("exact.by_phase.following.availability_centre_1m"));
  EXPECT_TRUE(has("exact.by_phase.offset_following.availability_centre_1m"));
}

TEST(Sweep, SelectsPointsAndShards) {
  lb::SweepOptions opt;
  EXPECT_EQ(lb::sweep_selected_points(3, opt).size(), 3u);
  opt.shard = lb::parse_sweep_shard("1/3");
  EXPECT_EQ(lb::sweep_selected_points(10, opt), (std::vector<std::size_t>{1, 4, 7}));
  opt.shard.reset();
  opt.point = 2;
  EXPECT_EQ(lb::sweep_selected_points(3, opt), (std::vector<std::size_t>{2}));
  opt.point = 3;
  EXPECT_THROW(lb::sweep_selected_points(3, opt), lb::ConfigError);
  for (const char* bad : {"3/3", "1", "/2", "1/", "a/2", "1/0", "1/2/3", "-1/2"})
    EXPECT_THROW(lb::parse_sweep_shard(bad), lb::ConfigError) << bad;
  EXPECT_EQ(lb::sweep_point_folder(7), "points/0007");
}

namespace {

// Stands in for `lidarbench run FILE --out DIR`: writes results (availability 0.5,
// or 0.25 at 20 Hz), a complete run.json and gt.csv; fails for rotation 20 Hz with cell 0.4 m
// when FAIL_POINT3 exists; logs every call.
fs::path fake_runner(const fs::path& dir) {
  const fs::path exe = dir / "fake_lidarbench.sh";
  std::ofstream(exe)
      << "#!/bin/sh\n"
         "[ \"$1\" = run ] && [ \"$3\" = --out ] && [ $# = 4 ] || exit 9\n"
         "echo \"$2\" >> "
      << (dir / "calls.log").string()
      << "\n"
         "a=0.5; grep -q 'rotation_hz: 20' \"$2\" && a=0.25\n"
         "if [ -e "
      << (dir / "FAIL_POINT3").string()
      << " ] && grep -q 'rotation_hz: 20' \"$2\""
         " && grep -q 'cell_size_m: 0.4' \"$2\"; then echo boom >&2; exit 1; fi\n"
         "echo '{\"detectors\": {\"geometric\": {\"frames\": 30, \"exact\": {\"availability\": "
         "'$a', \"by_range\": [{\"availability\": 0.1}, {\"availability\": 0.9}], "
         "\"pr\": {\"bev_iou_0.5\": {\"ap\": 0.7}}}},"
         " \"other\": {\"frames\": 30}}}' > \"$4/results.json\"\n"
         "printf 'frame,name,n_points\\n0,van,10\\n0,ego,99\\n1,van,20\\n' > \"$4/gt.csv\"\n"
         "echo '{\"status\": \"complete\", \"wall_s\": 1.5}' > \"$4/run.json\"\n";
  fs::permissions(exe, fs::perms::owner_all);
  return exe;
}

int count_lines(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

lb::SweepOptions fake_options(const fs::path& dir, const fs::path& out) {
  lb::SweepOptions opt;
  opt.out_dir = out;
  opt.exe = fake_runner(dir).string();
  opt.progress = false;
  return opt;
}

}  // namespace

TEST(Sweep, LocalRunWritesTheTableAndResumes) {
  const fs::path dir = temp_dir("local");
  const lb::Study s = lb::load_study_file(kQuick);
  lb::SweepOptions opt = fake_options(dir, dir / "out");
  lb::SweepReport rep = lb::run_sweep(s, opt);
  ASSERT_EQ(rep.points.size(), 4u);
  EXPECT_EQ(rep.failed, 0u);
  EXPECT_TRUE(rep.table_written);
  EXPECT_EQ(count_lines(dir / "calls.log"), 4);
  const std::string csv = read(opt.out_dir / "sweep.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "index,sensors.lidar.rotation_hz,detectors.geometric.params.cell_size_m,detector,"
            "exact.availability,exact.pr.centre_1m.recall,exact.pr.centre_1m.precision,"
            "exact.x_loc.mean_offset_m,exact.y_loc.mean_offset_m,points_on_target,frames");
  EXPECT_NE(csv.find("\n0,10,0.2,geometric,0.5,,,,,15,30\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n3,20,0.4,other,,,,,,15,30\n"), std::string::npos) << csv;
  EXPECT_EQ(count_lines(opt.out_dir / "sweep.csv"), 1 + 4 * 2);
  EXPECT_TRUE(fs::exists(opt.out_dir / "report.html"));
  EXPECT_TRUE(fs::exists(opt.out_dir / "points/0002/scenario.yaml"));
  // A rerun skips every complete point; a killed point (its .tmp folder) is redone.
  fs::rename(opt.out_dir / "points/0002", opt.out_dir / "points/0002.tmp");
  rep = lb::run_sweep(s, opt);
  EXPECT_EQ(count_lines(dir / "calls.log"), 5);
  EXPECT_TRUE(rep.points[0].skipped);
  EXPECT_FALSE(rep.points[2].skipped);
  EXPECT_TRUE(lb::sweep_point_complete(opt.out_dir, 2));
  EXPECT_FALSE(fs::exists(opt.out_dir / "points/0002.tmp"));
  EXPECT_EQ(read(opt.out_dir / "sweep.csv"), csv);
  // Other metrics over the same grid: nothing reruns, the table has the new columns.
  const lb::Study frames_only = lb::load_study_text(read(kQuick) + "metrics: [frames]\n", kQuick);
  EXPECT_EQ(lb::run_sweep(frames_only, opt).failed, 0u);
  EXPECT_EQ(count_lines(dir / "calls.log"), 5);
  EXPECT_EQ(
      read(opt.out_dir / "sweep.csv")
          .find("index,sensors.lidar.rotation_hz,detectors.geometric.params.cell_size_m,detector,"
                "frames\n0,10,0.2,geometric,30\n0,10,0.2,other,30\n"),
      0u);
  // A metric may index a results.json list (the range bins: by_range.1 is the second bin) and
  // name a key with dots in it (bev_iou_0.5), as assertions do (json_path.hpp).
  const lb::Study by_range = lb::load_study_text(
      read(kQuick) +
          "metrics: [exact.by_range.1.availability, exact.by_range.2.availability, "
          "exact.pr.bev_iou_0.5.ap]\n",
      kQuick);
  EXPECT_EQ(lb::run_sweep(by_range, opt).failed, 0u);
  EXPECT_NE(read(opt.out_dir / "sweep.csv").find("\n0,10,0.2,geometric,0.9,,0.7\n"),
            std::string::npos)
      << read(opt.out_dir / "sweep.csv");
  // A metric no point has (the empty bin) gets no figure and a line in the report; the figures
  // after it are still drawn (its empty plot used to stop gnuplot's script).
  EXPECT_NE(read(opt.out_dir / "report.html")
                .find("No point has a value of exact.by_range.2.availability (no figure)."),
            std::string::npos);
  EXPECT_FALSE(fs::exists(opt.out_dir / "plots/axis0_exact.by_range.2.availability.png"));
  EXPECT_GT(fs::file_size(opt.out_dir / "plots/axis1_exact.by_range.1.availability.png"), 0u);
  // Another grid (other overrides, other axes) in the same folder is refused.
  EXPECT_THROW(lb::run_sweep(lb::load_study_text(read(kQuick) + "  seed: [3]\n", kQuick), opt),
               lb::ConfigError);
  EXPECT_THROW(lb::run_sweep(study("axes:\n  seed: [1, 2]\n"), opt), lb::ConfigError);
}

TEST(Sweep, FailedPointIsReportedAndRetried) {
  const fs::path dir = temp_dir("failed");
  std::ofstream(dir / "FAIL_POINT3") << "";
  const lb::Study s = lb::load_study_file(kQuick);
  lb::SweepOptions opt = fake_options(dir, dir / "out");
  lb::SweepReport rep = lb::run_sweep(s, opt);
  EXPECT_EQ(rep.failed, 1u);
  EXPECT_FALSE(rep.table_written);
  EXPECT_FALSE(rep.points[3].ok);
  EXPECT_EQ(rep.points[3].exit_code, 1);
  EXPECT_NE(rep.points[3].failure.find("exit code 1"), std::string::npos);
  EXPECT_EQ(read(opt.out_dir / "points/0003.failed/sweep.log"), "boom\n");
  EXPECT_FALSE(fs::exists(opt.out_dir / "sweep.csv"));
  EXPECT_THROW(lb::merge_sweep(opt.out_dir), lb::RuntimeError);
  const lb::SweepMerge partial = lb::merge_sweep(opt.out_dir, true);
  EXPECT_EQ(partial.missing, (std::vector<std::size_t>{3}));
  EXPECT_EQ(partial.rows, 3u * 2u);
  // The merge's reason for the point, from its failure.txt.
  const std::vector<lb::SweepMissingPoint> why = lb::sweep_missing_points(opt.out_dir);
  ASSERT_EQ(why.size(), 1u);
  EXPECT_EQ(why[0].index, 3u);
  EXPECT_EQ(why[0].reason.rfind("failed: exit code 1; ", 0), 0u) << why[0].reason;
  EXPECT_NE(why[0].reason.find("0003.failed/sweep.log"), std::string::npos) << why[0].reason;
  fs::remove(dir / "FAIL_POINT3");
  rep = lb::run_sweep(s, opt);  // only the failed point runs again
  EXPECT_EQ(rep.failed, 0u);
  EXPECT_EQ(count_lines(dir / "calls.log"), 5);
  EXPECT_FALSE(fs::exists(opt.out_dir / "points/0003.failed"));
}

TEST(Sweep, ShardsThenMergeEqualTheLocalRun) {
  const fs::path dir = temp_dir("shards");
  const lb::Study s = lb::load_study_file(kQuick);
  lb::SweepOptions local = fake_options(dir, dir / "local");
  ASSERT_TRUE(lb::run_sweep(s, local).table_written);
  lb::SweepOptions sharded = fake_options(dir, dir / "sharded");
  for (const char* k : {"1/2", "0/2"}) {
    sharded.shard = lb::parse_sweep_shard(k);
    const lb::SweepReport rep = lb::run_sweep(s, sharded);
    EXPECT_EQ(rep.points.size(), 2u);
    EXPECT_FALSE(rep.table_written);
  }
  EXPECT_FALSE(fs::exists(sharded.out_dir / "sweep.csv"));
  lb::merge_sweep(sharded.out_dir);
  EXPECT_EQ(read(sharded.out_dir / "sweep.csv"), read(local.out_dir / "sweep.csv"));
  EXPECT_THROW(lb::merge_sweep(dir / "nosuch"), lb::ConfigError);
}

namespace {

int run_cli(const std::string& args, const fs::path& out) {
  const std::string cmd = "CI=1 LB_PROGRESS_INTERVAL_S=0.1 " + std::string(LB_TEST_BIN_DIR) +
                          "/lidarbench " + args + " >" + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// The real binary on studies/quick.yaml (4 points of 3 simulated seconds): two shards, the
// local run over them (all skipped) and `sweep merge` give the same table.
TEST(SweepCli, QuickStudyShardsMergeAndResume) {
  const fs::path exe = fs::path(LB_TEST_BIN_DIR) / "lidarbench";
  const fs::path dir = temp_dir("cli"), out = dir / "sweep", log = dir / "log.txt";
  ASSERT_EQ(run_cli("sweep " + kQuick + " --count", log), 0);
  EXPECT_EQ(read(log), "4\n");
  for (const char* shard : {"0/2", "1/2"})
    ASSERT_EQ(run_cli("sweep " + kQuick + " --out " + out.string() + " --shard " + shard, log), 0)
        << read(log);
  // Output to a file, not a terminal: progress lines at their interval, each with the running
  // point's latest line, and the run's own lines in its log.
  const std::string progress = read(log);
  EXPECT_NE(progress.find("sweep quick: 0/2 points, "), std::string::npos) << progress;
  EXPECT_NE(progress.find("; quick-0001: "), std::string::npos) << progress;
  EXPECT_NE(read(out / "points/0003/sweep.log").find("quick-0003: "), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const auto stamp = fs::last_write_time(out / "points/0001/results.json");
  ASSERT_EQ(run_cli("sweep " + kQuick + " --out " + out.string() + " --point 1", log), 0);
  EXPECT_EQ(fs::last_write_time(out / "points/0001/results.json"), stamp);  // skipped
  ASSERT_EQ(run_cli("sweep " + kQuick + " --out " + out.string(), log), 0) << read(log);
  const std::string csv = read(out / "sweep.csv");
  EXPECT_EQ(count_lines(out / "sweep.csv"), 5) << csv;  // header + 4 points x geometric
  EXPECT_NE(csv.find("\n0,10,0.2,geometric,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n3,20,0.4,geometric,"), std::string::npos) << csv;
  fs::remove(out / "sweep.csv");
  ASSERT_EQ(run_cli("sweep merge " + out.string(), log), 0) << read(log);
  EXPECT_EQ(read(out / "sweep.csv"), csv);
  EXPECT_EQ(run_cli("sweep " + kQuick + " --out " + out.string() + " --point 4", log), 2);
  EXPECT_EQ(run_cli("sweep merge " + (dir / "nosuch").string(), log), 2);
}
