// Scenario assertions (parsing, evaluation against results.json), JUnit XML and the `ci`
// process pool.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <lb/ci/ci_suite.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/results.hpp>
#include <lb/scenarios/assertions.hpp>
#include <lb/scenarios/junit.hpp>
#include <map>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;

// A minimal XML reader for the JUnit checks: elements in document order with unescaped
// attributes and text; fails on unbalanced tags, a raw '<' or '&' that starts no entity.
namespace xml_mini {

struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;
};
struct Doc {
  bool ok = false;
  std::string error;
  std::vector<Element> elements;
};

bool unescape(const std::string& in, std::string& out) {
  static const std::map<std::string, std::string> ents = {
      {"amp", "&"}, {"lt", "<"}, {"gt", ">"}, {"quot", "\""}, {"apos", "'"}};
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] == '<') return false;
    if (in[i] != '&') {
      out += in[i];
      continue;
    }
    const std::size_t semi = in.find(';', i);
    if (semi == std::string::npos) return false;
    const std::string e = in.substr(i + 1, semi - i - 1);
    if (!e.empty() && e[0] == '#') {
      out += static_cast<char>(std::stoi(e.substr(1)));
    } else {
      if (!ents.count(e)) return false;
      out += ents.at(e);
    }
    i = semi;
  }
  return true;
}

Doc fail(Doc d, const std::string& why) {
  d.ok = false;
  d.error = why;
  return d;
}

// Parses `name a="v" b="w"` (the inside of a start tag) into el.
bool parse_tag(const std::string& tag, Element& el) {
  std::size_t i = tag.find_first_of(" \n");
  el.name = tag.substr(0, i);
  while (i != std::string::npos && i < tag.size()) {
    i = tag.find_first_not_of(" \n", i);
    if (i == std::string::npos) break;
    const std::size_t eq = tag.find("=\"", i), close = tag.find('"', eq + 2);
    if (eq == std::string::npos || close == std::string::npos) return false;
    if (!unescape(tag.substr(eq + 2, close - eq - 2), el.attrs[tag.substr(i, eq - i)]))
      return false;
    i = close + 1;
  }
  return true;
}

Doc parse(const std::string& xml) {
  Doc d;
  std::vector<std::size_t> open;  // indices into d.elements
  std::size_t i = xml.find('<');
  if (xml.compare(0, 5, "<?xml") == 0) i = xml.find('<', xml.find("?>"));
  while (i != std::string::npos) {
    const std::size_t end = xml.find('>', i);
    if (end == std::string::npos) return fail(d, "unclosed tag");
    std::string tag = xml.substr(i + 1, end - i - 1);
    if (tag[0] == '/') {
      if (open.empty() || d.elements[open.back()].name != tag.substr(1))
        return fail(d, "unbalanced </" + tag.substr(1) + ">");
      open.pop_back();
    } else {
      const bool empty = tag.back() == '/';
      if (empty) tag.pop_back();
      Element el;
      if (!parse_tag(tag, el)) return fail(d, "bad tag <" + tag + ">");
      d.elements.push_back(el);
      if (!empty) open.push_back(d.elements.size() - 1);
    }
    const std::size_t next = xml.find('<', end);
    const std::string text =
        xml.substr(end + 1, next == std::string::npos ? std::string::npos : next - end - 1);
    std::string plain;
    if (!unescape(text, plain)) return fail(d, "bad text '" + text + "'");
    if (!open.empty()) d.elements[open.back()].text += plain;
    i = next;
  }
  if (!open.empty()) return fail(d, "unclosed <" + d.elements[open.back()].name + ">");
  d.ok = !d.elements.empty();
  return d;
}

Doc parse_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str());
}

}  // namespace xml_mini

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "lb_assertions_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// `yaml` is the list (the value of a scenario's `assertions` key), indented under the key on
// line 1: its first line is line 2 of s.yaml.
std::vector<lb::Assertion> parse(const std::string& yaml) {
  std::string text = "assertions:\n";
  std::istringstream lines(yaml);
  for (std::string line; std::getline(lines, line);) text += "  " + line + "\n";
  return lb::read_assertions(lb::Fields(lb::load_yaml_text(text, "s.yaml"), "s.yaml"));
}

std::string parse_error(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const lb::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// A results.json as the evaluator writes it (the keys the assertions address).
json sample_results() {
  return json::parse(R"({"frames": 10, "detectors": {"geometric": {
    "exact": {"availability": 0.95, "availability_by_phase": {"following": 0.9, "leading": null},
              "x_loc": {"mean_offset_m": -2.1, "std_m": 1.25, "n": 10},
              "pr": {"bev_iou_0.5": {"ap": 0.4}}, "by_range": [{"n": 1}, {"n": 7}],
              "label": "text"},
    "rtk": {"availability": 0.5}}}})");
}

lb::AssertionResult eval_one(const std::string& yaml) {
  return lb::evaluate_assertions(sample_results(), parse(yaml)).at(0);
}

}  // namespace

TEST(AssertionParse, ReadsEntriesWithDefaultsAndLines) {
  const auto as = parse(
      "- {detector: geometric, metric: availability_by_phase.following, gt: exact, min: 0.9}\n"
      "- {detector: fcnn, metric: x_loc.mean_offset_m, max_abs: 0.5}\n"
      "- {detector: g, metric: recall, gt: rtk, min: 0.1, max: 0.8}\n");
  ASSERT_EQ(as.size(), 3u);
  EXPECT_EQ(as[0].detector, "geometric");
  EXPECT_EQ(as[0].metric, "availability_by_phase.following");
  EXPECT_EQ(*as[0].min, 0.9);
  EXPECT_FALSE(as[0].max || as[0].max_abs);
  EXPECT_EQ(as[1].gt, "exact");  // the default
  EXPECT_EQ(*as[1].max_abs, 0.5);
  EXPECT_EQ(as[2].gt, "rtk");
  EXPECT_EQ(as[1].line, 3);
  EXPECT_EQ(as[2].file, "s.yaml");
  EXPECT_EQ(lb::bounds_text(as[2]), ">= 0.1, <= 0.8");
  EXPECT_EQ(lb::assertion_label(as[1]), "fcnn/exact x_loc.mean_offset_m |x| <= 0.5");
}

TEST(AssertionParse, AbsentOrNullListIsEmpty) {
  EXPECT_TRUE(
      lb::read_assertions(lb::Fields(lb::load_yaml_text("{}", "s.yaml"), "s.yaml")).empty());
  EXPECT_TRUE(parse("~").empty());
}

TEST(AssertionParse, ErrorsNameFileLineAndField) {
  EXPECT_EQ(
      parse_error("- {detector: g, metric: recall, min: 0.5}\n- {detector: g, metric: recall}\n"),
      "s.yaml:3: field 'assertions[1]': needs at least one of min, max, max_abs");
  EXPECT_EQ(parse_error("- {detector: g, metric: recall, min: high}"),
            "s.yaml:2: field 'assertions[0].min': wrong type");
  EXPECT_EQ(parse_error("- {detector: g, metric: recall, gt: gps, min: 0}"),
            "s.yaml:2: field 'assertions[0].gt': must be exact or rtk");
  EXPECT_EQ(
      parse_error("- {detector: g, metric: recall, minimum: 0}"),
      "s.yaml:2: field 'assertions[0].minimum': unknown key (known: detector, gt, max, max_abs, "
      "metric, min)");
  EXPECT_EQ(parse_error("- {metric: recall, min: 0}"),
            "s.yaml:2: field 'assertions[0].detector': missing");
  EXPECT_EQ(parse_error("- {detector: g, metric: recall, min: 2, max: 1}"),
            "s.yaml:2: field 'assertions[0].max': must not be below min");
  EXPECT_EQ(parse_error("- {detector: g, metric: x..y, min: 0}"),
            "s.yaml:2: field 'assertions[0].metric': expected a dotted path such as "
            "availability_by_phase.following");
  EXPECT_EQ(parse_error("{detector: g}"), "s.yaml:2: field 'assertions': expected a list");
  EXPECT_EQ(parse_error("- recall"), "s.yaml:2: field 'assertions[0]': expected a mapping");
}

TEST(AssertionParse, DetectorsMustBeInTheScenario) {
  const auto as = parse(
      "- {detector: geometric, metric: recall, min: 0}\n"
      "- {detector: fcnn, metric: recall, min: 0}\n");
  EXPECT_NO_THROW(lb::check_assertion_detectors(as, {"fcnn", "geometric"}));
  try {
    lb::check_assertion_detectors(as, {"geometric"});
    ADD_FAILURE() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "s.yaml:3: field 'assertions[1].detector': no detector 'fcnn' in this "
                 "scenario (detectors: geometric)");
  }
}

std::string metric_error(const std::string& metric) {
  const auto as = parse("[{detector: g, metric: " + metric + ", min: 0}]");
  try {
    lb::check_assertion_metrics(as, lb::eval::metric_schema(lb::eval::MetricsConfig{}));
  } catch (const lb::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(AssertionParse, MetricPathsAreCheckedAgainstTheSchema) {
  for (const char* ok :
       {"availability", "availability_by_phase.following", "by_phase.side_by_side.x_loc.n",
        "pr.bev_iou_0.5.ap", "pr.centre_2m.precision", "by_range.3.availability",
        "stage_ms.cluster.p95", "frame_ms.median", "x_loc.std_m", "id_switches", "tracking.mota",
        "tracking.idf1", "tracking.id_switches_per_100_frames", "roi.precision",
        "roi.pr.centre_1m.ap", "static_detections.barrier", "roi.static_detections.total"})
    EXPECT_EQ(metric_error(ok), "") << ok;
  EXPECT_EQ(metric_error("availabilty"),
            "s.yaml:2: field 'assertions[0].metric': no metric 'availabilty': no 'availabilty' "
            "(valid: availability, availability_by_phase, availability_centre_1m, by_phase, "
            "by_range, centred_1m, detected, "
            "false_positives, frame_ms, frames, hits, id_switches, length, misses, pr, "
            "precision, recall, roi, stage_ms, static_detections, tracking, width, x_loc, "
            "y_loc, yaw_error)");
  EXPECT_EQ(metric_error("x_loc.median"),
            "s.yaml:2: field 'assertions[0].metric': no metric 'x_loc.median': no 'median' "
            "under 'x_loc' (valid: mean_offset_m, n, rms_m, std_m)");
  EXPECT_EQ(metric_error("x_loc"),
            "s.yaml:2: field 'assertions[0].metric': no metric 'x_loc': 'x_loc' is a group, not "
            "a number (valid: mean_offset_m, n, rms_m, std_m)");
  EXPECT_EQ(metric_error("by_range.4.n"),
            "s.yaml:2: field 'assertions[0].metric': no metric 'by_range.4.n': no element '4' "
            "under 'by_range' (valid: 0 to 3)");
  EXPECT_EQ(metric_error("availability_by_phase.folowing"),
            "s.yaml:2: field 'assertions[0].metric': no metric "
            "'availability_by_phase.folowing': no 'folowing' under 'availability_by_phase' "
            "(valid: following, leading, none, offset_following, offset_leading, overtaking, "
            "side_by_side)");
  EXPECT_EQ(metric_error("recall.x"),
            "s.yaml:2: field 'assertions[0].metric': no metric 'recall.x': 'recall' is a "
            "number, it has no 'x'");
  EXPECT_NE(metric_error("stage_ms.cluster"), "");  // a stage is a group of statistics
}

TEST(AssertionEval, PhaseWithoutFramesIsNotATypo) {
  auto r = eval_one("[{detector: geometric, metric: availability_by_phase.overtaking, min: 0}]");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.message, "phase overtaking has no frames");
  r = eval_one("[{detector: geometric, metric: by_phase.side_by_side.x_loc.n, min: 0}]");
  EXPECT_EQ(r.message, "phase side_by_side has no frames");
}

TEST(AssertionEval, PassAndFailOnBounds) {
  auto r = eval_one("[{detector: geometric, metric: availability_by_phase.following, min: 0.9}]");
  EXPECT_TRUE(r.passed) << r.message;  // 0.9 >= 0.9: bounds are inclusive
  EXPECT_EQ(*r.value, 0.9);
  r = eval_one("[{detector: geometric, metric: availability, min: 0.96}]");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.message, "0.95 < min 0.96");
  r = eval_one("[{detector: geometric, metric: x_loc.std_m, max: 1.0}]");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.message, "1.25 > max 1");
  r = eval_one("[{detector: geometric, metric: availability, gt: rtk, max: 0.5}]");
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(AssertionEval, MaxAbsUsesTheMagnitude) {
  EXPECT_TRUE(
      eval_one("[{detector: geometric, metric: x_loc.mean_offset_m, max_abs: 2.1}]").passed);
  const auto r = eval_one("[{detector: geometric, metric: x_loc.mean_offset_m, max_abs: 2.0}]");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.message, "|-2.1| > max_abs 2");
}

TEST(AssertionEval, MissingDetectorBlockOrMetricFails) {
  auto r = eval_one("[{detector: fcnn, metric: availability, min: 0}]");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.message, "no detector 'fcnn' in the results (detectors: geometric)");
  r = eval_one("[{detector: geometric, metric: x_loc.median, min: 0}]");
  EXPECT_EQ(r.message, "no metric 'x_loc.median' for detector 'geometric' (exact)");
  EXPECT_FALSE(r.passed || r.value);
  const auto rs = lb::evaluate_assertions(json::parse(R"({"detectors": {"geometric": {}}})"),
                                          parse("[{detector: geometric, metric: a, min: 0}]"));
  EXPECT_EQ(rs.at(0).message, "detector 'geometric' has no 'exact' results");
  const auto none = lb::evaluate_assertions(json(), parse("[{detector: g, metric: a, min: 0}]"));
  EXPECT_EQ(none.at(0).message, "results have no 'detectors' block");
}

TEST(AssertionEval, NullAndNonNumbersFail) {
  auto r = eval_one("[{detector: geometric, metric: availability_by_phase.leading, min: 0}]");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.message, "metric is null (no data)");
  r = eval_one("[{detector: geometric, metric: label, min: 0}]");
  EXPECT_EQ(r.message, "metric is a string, not a number");
  r = eval_one("[{detector: geometric, metric: x_loc, min: 0}]");
  EXPECT_EQ(r.message, "metric is a object, not a number");
  EXPECT_FALSE(r.passed);
}

TEST(AssertionEval, KeysWithDotsAndArrayIndices) {
  auto r = eval_one("[{detector: geometric, metric: pr.bev_iou_0.5.ap, min: 0.4}]");
  EXPECT_TRUE(r.passed) << r.message;
  r = eval_one("[{detector: geometric, metric: by_range.1.n, min: 7, max: 7}]");
  EXPECT_TRUE(r.passed) << r.message;
  r = eval_one("[{detector: geometric, metric: by_range.2.n, min: 0}]");
  EXPECT_FALSE(r.passed);
}

TEST(AssertionTable, ShowsEachRowAndCount) {
  const auto rs = lb::evaluate_assertions(
      sample_results(), parse("[{detector: geometric, metric: availability, min: 0.9},"
                              " {detector: geometric, metric: recall, min: 0.9}]"));
  const std::string t = lb::assertion_table(rs);
  EXPECT_NE(t.find("ok    geometric"), std::string::npos) << t;
  EXPECT_NE(t.find("FAIL  geometric"), std::string::npos) << t;
  EXPECT_NE(t.find("1 of 2 assertions passed"), std::string::npos) << t;
  EXPECT_EQ(lb::assertion_table({}),
            lb::assertion_table({}).substr(0, t.find('\n') + 1) + "0 of 0 assertions passed\n");
}

TEST(Junit, EscapesAndParsesBack) {
  lb::JunitSuite s{"suite <1>", 1.5, {}};
  s.cases.push_back({"ok case", "cls", 0.25, std::nullopt, "", ""});
  s.cases.push_back(
      {"bad & \"case\"", "cls", 0, std::string("x < 1 & y > \"2\""), "body <&>", "out"});
  const auto doc = xml_mini::parse(lb::junit_xml({s}));
  ASSERT_TRUE(doc.ok) << doc.error;
  ASSERT_EQ(doc.elements.size(), 6u);  // testsuites, testsuite, 2 testcase, failure, system-out
  EXPECT_EQ(doc.elements[0].name, "testsuites");
  EXPECT_EQ(doc.elements[0].attrs.at("tests"), "2");
  EXPECT_EQ(doc.elements[0].attrs.at("failures"), "1");
  EXPECT_EQ(doc.elements[1].attrs.at("name"), "suite <1>");
  EXPECT_EQ(doc.elements[2].attrs.at("time"), "0.250");
  EXPECT_EQ(doc.elements[3].attrs.at("name"), "bad & \"case\"");
  EXPECT_EQ(doc.elements[4].name, "failure");
  EXPECT_EQ(doc.elements[4].attrs.at("message"), "x < 1 & y > \"2\"");
  EXPECT_EQ(doc.elements[4].text, "body <&>");
  EXPECT_EQ(doc.elements[5].text, "out");
  EXPECT_FALSE(xml_mini::parse("<a><b></a>").ok);  // the checker itself can fail
}

TEST(Junit, CheckRunAssertionsWritesTheReport) {
  const fs::path dir = temp_dir("check");
  const auto as = parse("[{detector: geometric, metric: availability, min: 0.9}]");
  EXPECT_EQ(lb::check_run_assertions(dir, as, "run"), 1);  // no results.json yet
  auto doc = xml_mini::parse_file(dir / "junit.xml");
  ASSERT_TRUE(doc.ok) << doc.error;
  EXPECT_EQ(doc.elements.at(0).attrs.at("failures"), "1");
  std::ofstream(dir / "results.json") << sample_results().dump();
  EXPECT_EQ(lb::check_run_assertions(dir, as, "run"), 0);
  doc = xml_mini::parse_file(dir / "junit.xml");
  EXPECT_EQ(doc.elements.at(0).attrs.at("failures"), "0");
  EXPECT_EQ(doc.elements.at(2).attrs.at("name"), "geometric/exact availability >= 0.9");
  EXPECT_EQ(lb::check_run_assertions(
                dir, parse("[{detector: geometric, metric: availability, max: 0.5}]"), "run"),
            1);
}

namespace {

// Stands in for `lidarbench run FILE --out DIR`: copies FILE's results (FILE.json),
// or crashes, hangs or fails by the scenario file's name.
fs::path fake_runner(const fs::path& dir) {
  const fs::path exe = dir / "fake_lidarbench.sh";
  std::ofstream(exe) << "#!/bin/sh\n"
                        "[ \"$1\" = run ] && [ \"$3\" = --out ] && [ $# = 4 ] || exit 9\n"
                        "echo \"running $2\"\n"
                        "case \"$2\" in\n"
                        "  *crash*) kill -SEGV $$ ;;\n"
                        "  *hang*) exec sleep 30 ;;\n"
                        "  *broken*) echo 'error: boom' >&2; exit 1 ;;\n"
                        "esac\n"
                        "cp \"$2.json\" \"$4/results.json\"\n";
  fs::permissions(exe, fs::perms::owner_all);
  return exe;
}

lb::CiScenario fake_scenario(const fs::path& dir, const std::string& name, const json& results,
                             const std::string& assertions) {
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << "name: " << name << "\n";
  std::ofstream(file.string() + ".json") << results.dump();
  return {file.string(), name, parse(assertions)};
}

}  // namespace

TEST(CiSuite, RunsProcessesAndCombinesTheReport) {
  const fs::path dir = temp_dir("ci");
  const std::string pass = "[{detector: geometric, metric: availability, min: 0.9}]";
  std::vector<lb::CiScenario> ss = {
      fake_scenario(dir, "good", sample_results(), pass),
      fake_scenario(dir, "weak", sample_results(),
                    "[{detector: geometric, metric: recall, min: 0}]"),
      fake_scenario(dir, "crash", sample_results(), pass),
      fake_scenario(dir, "broken", sample_results(), pass),
      fake_scenario(dir, "hang", sample_results(), pass)};
  lb::CiOptions opt;
  opt.jobs = 3;
  opt.out_dir = dir / "out";
  opt.exe = fake_runner(dir).string();
  opt.timeout_s = 1.0;
  opt.progress = false;
  const lb::CiReport rep = lb::run_ci_suite(ss, opt);
  ASSERT_EQ(rep.runs.size(), 5u);
  EXPECT_EQ(rep.exit_code, 1);
  EXPECT_TRUE(rep.runs[0].passed) << rep.runs[0].failure;
  EXPECT_TRUE(rep.runs[1].run_ok);
  EXPECT_FALSE(rep.runs[1].passed);  // no recall in the results
  EXPECT_EQ(rep.runs[2].exit_code, 128 + SIGSEGV);
  EXPECT_EQ(rep.runs[2].failure, "exit code 139 (signal 11)");
  EXPECT_EQ(rep.runs[3].exit_code, 1);
  EXPECT_NE(rep.runs[3].log_tail.find("error: boom"), std::string::npos);
  EXPECT_TRUE(rep.runs[4].timed_out);
  EXPECT_LT(rep.runs[4].wall_s, 10.0);
  EXPECT_EQ(rep.runs[0].log_tail, "running " + ss[0].file + "\n");
  const auto doc = xml_mini::parse_file(opt.out_dir / "junit.xml");
  ASSERT_TRUE(doc.ok) << doc.error;
  // A run case and one assertion each; failed: weak's assertion, and the run and the
  // assertion (no results) of crash, broken and hang.
  EXPECT_EQ(doc.elements[0].attrs.at("tests"), "10");
  EXPECT_EQ(doc.elements[0].attrs.at("failures"), "7");
  const std::string table = lb::ci_summary_table(rep);
  EXPECT_NE(table.find("1 of 5 scenarios passed"), std::string::npos) << table;
}

TEST(CiSuite, AllPassingSuiteExitsZero) {
  const fs::path dir = temp_dir("ci_pass");
  lb::CiOptions opt;
  opt.out_dir = dir / "out";
  opt.exe = fake_runner(dir).string();
  opt.progress = false;
  const lb::CiReport rep =
      lb::run_ci_suite({fake_scenario(dir, "a", sample_results(),
                                      "[{detector: geometric, metric: availability, min: 0.9}]"),
                        fake_scenario(dir, "b", sample_results(), "[]")},
                       opt);
  EXPECT_EQ(rep.exit_code, 0);
  EXPECT_EQ(xml_mini::parse_file(opt.out_dir / "junit.xml").elements.at(0).attrs.at("failures"),
            "0");
  EXPECT_EQ(lb::run_ci_suite({}, opt).exit_code, 0);
}

TEST(CiSuite, CollectsTheShippedSuiteAndRejectsBadInput) {
  const auto ss = lb::collect_ci_scenarios({std::string(LB_SOURCE_DIR) + "/scenarios/ci"});
  ASSERT_GE(ss.size(), 2u);
  for (const auto& s : ss) EXPECT_FALSE(s.assertions.empty()) << s.file;
  const fs::path dir = temp_dir("ci_bad");
  EXPECT_THROW(lb::collect_ci_scenarios({dir.string()}), lb::ConfigError);  // no files
  EXPECT_THROW(lb::collect_ci_scenarios({(dir / "missing.yaml").string()}), lb::ConfigError);
  EXPECT_THROW(lb::collect_ci_scenarios({ss[0].file, ss[0].file}), lb::ConfigError);  // same name
}
