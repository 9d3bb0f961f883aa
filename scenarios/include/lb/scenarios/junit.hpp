#pragma once
// JUnit XML (the format CI servers read: <testsuites><testsuite><testcase><failure>), for
// scenario assertions and the `ci` command's combined report.
#include <filesystem>
#include <lb/scenarios/assertions.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lb {

struct JunitCase {
  std::string name;
  std::string classname;               // e.g. the scenario name
  double time_s = 0.0;                 // [s]
  std::optional<std::string> failure;  // the failure's one-line message; nullopt = passed
  std::string details;                 // the failure's text body
  std::string system_out;              // captured output, may be empty
};

struct JunitSuite {
  std::string name;
  double time_s = 0.0;  // [s]
  std::vector<JunitCase> cases;
};

// The whole document: <?xml?><testsuites tests= failures=>, one <testsuite> per suite.
std::string junit_xml(const std::vector<JunitSuite>& suites);

// One case per assertion (name: assertion_label, classname: suite_name).
JunitSuite assertion_suite(const std::string& suite_name,
                           const std::vector<AssertionResult>& results);

// Written atomically (write_file_atomic); RuntimeError naming the path on failure.
void write_junit_xml(const std::filesystem::path& path, const std::vector<JunitSuite>& suites);
void write_junit_xml(const std::filesystem::path& path, const std::string& suite_name,
                     const std::vector<AssertionResult>& results);

}  // namespace lb
