// JUnit XML writer (the de-facto schema of Ant's JUnit report, as Jenkins and GitLab read it).
#include <cstdio>
#include <lb/core/atomic_file.hpp>
#include <lb/formats/escape.hpp>
#include <lb/scenarios/junit.hpp>

namespace lb {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

int failures(const JunitSuite& s) {
  int n = 0;
  for (const JunitCase& c : s.cases) n += c.failure ? 1 : 0;
  return n;
}

void append_case(std::string& out, const JunitCase& c) {
  out += "    <testcase name=\"" + xml_escape(c.name) + "\" classname=\"" +
         xml_escape(c.classname) + "\" time=\"" + seconds(c.time_s) + "\"";
  if (!c.failure && c.system_out.empty()) {
    out += "/>\n";
    return;
  }
  out += ">\n";
  if (c.failure)
    out += "      <failure message=\"" + xml_escape(*c.failure) + "\" type=\"failure\">" +
           xml_escape(c.details) + "</failure>\n";
  if (!c.system_out.empty())
    out += "      <system-out>" + xml_escape(c.system_out) + "</system-out>\n";
  out += "    </testcase>\n";
}

}  // namespace

std::string junit_xml(const std::vector<JunitSuite>& suites) {
  std::size_t tests = 0;
  int failed = 0;
  double time_s = 0.0;
  for (const JunitSuite& s : suites) {
    tests += s.cases.size();
    failed += failures(s);
    time_s += s.time_s;
  }
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<testsuites tests=\"" + std::to_string(tests) + "\" failures=\"" +
         std::to_string(failed) + "\" errors=\"0\" time=\"" + seconds(time_s) + "\">\n";
  for (const JunitSuite& s : suites) {
    out += "  <testsuite name=\"" + xml_escape(s.name) + "\" tests=\"" +
           std::to_string(s.cases.size()) + "\" failures=\"" + std::to_string(failures(s)) +
           "\" errors=\"0\" skipped=\"0\" time=\"" + seconds(s.time_s) + "\">\n";
    for (const JunitCase& c : s.cases) append_case(out, c);
    out += "  </testsuite>\n";
  }
  out += "</testsuites>\n";
  return out;
}

JunitSuite assertion_suite(const std::string& suite_name,
                           const std::vector<AssertionResult>& results) {
  JunitSuite s;
  s.name = suite_name;
  for (const AssertionResult& r : results) {
    JunitCase c;
    c.name = assertion_label(r.a);
    c.classname = suite_name;
    if (!r.passed) {
      c.failure = r.message;
      c.details = r.a.file + ":" + std::to_string(r.a.line) + ": " + assertion_label(r.a) + ": " +
                  r.message;
    }
    s.cases.push_back(std::move(c));
  }
  return s;
}

void write_junit_xml(const std::filesystem::path& path, const std::vector<JunitSuite>& suites) {
  write_file_atomic(path, junit_xml(suites));
}

void write_junit_xml(const std::filesystem::path& path, const std::string& suite_name,
                     const std::vector<AssertionResult>& results) {
  write_junit_xml(path, {assertion_suite(suite_name, results)});
}

}  // namespace lb
