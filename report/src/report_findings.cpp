// report.html: the table of the paper's findings (results.json `paper_findings`).
#include <lb/report/report.hpp>
#include <lb/report/report_format.hpp>

namespace lb::report {

// A report renders eval's results, metrics and ground truth.
using namespace lb::eval;

namespace {

// "mean_m -2.09; std_m 1.25" from {"mean_m": -2.09, "std_m": 1.25}.
std::string values_text(const nlohmann::json& v) {
  if (!v.is_object()) return "–";
  std::string s;
  for (const auto& [key, value] : v.items())
    s += (s.empty() ? "" : "; ") + html_escape(key) + " " + cell(value, 2);
  return s.empty() ? "–" : s;
}

std::string text_of(const nlohmann::json& v) {
  return v.is_string() ? html_escape(v.get<std::string>()) : "";
}

}  // namespace

std::string findings_table(const nlohmann::json& results) {
  const nlohmann::json f =
      results.contains("paper_findings") ? results["paper_findings"] : nlohmann::json();
  if (!f.is_array()) return "";
  std::string s =
      "<h2>The paper's findings</h2><p>Each finding of the paper beside this run's figures "
      "(offsets, sizes and spreads against the RTK ground truth, availability against the exact "
      "one); the rules: docs/evaluation.md, the reconstruction: docs/paper.md.</p><table>\n"
      "<tr><th class=\"l\">finding</th><th class=\"l\">detector</th><th class=\"l\">paper</th>"
      "<th class=\"l\">bench</th><th>reproduced</th><th class=\"l\">reason (measured)</th>"
      "<th class=\"l\">source</th></tr>\n";
  for (const nlohmann::json& r : f) {
    if (!r.is_object()) continue;
    const bool yes =
        r.contains("reproduced") && r["reproduced"].is_boolean() && r["reproduced"].get<bool>();
    s += "<tr><td class=\"l\">" + text_of(r.value("finding", nlohmann::json())) +
         "</td><td class=\"l\">" + text_of(r.value("detector", nlohmann::json())) +
         "</td><td class=\"l paper\">" + values_text(r.value("paper", nlohmann::json())) +
         "</td><td class=\"l\">" + values_text(r.value("bench", nlohmann::json())) + "</td><td>" +
         (yes ? "yes" : "no") + "</td><td class=\"l\">" +
         text_of(r.value("reason", nlohmann::json())) + "</td><td class=\"l\">" +
         text_of(r.value("source", nlohmann::json())) + "</td></tr>\n";
  }
  return s + "</table>\n";
}

}  // namespace lb::report
