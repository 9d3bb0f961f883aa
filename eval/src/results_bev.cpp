// report_data.json: the run's configuration text and the BEV snapshots, for `lidarbench report`.
#include <cmath>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/results.hpp>

namespace lb::eval {

using nlohmann::json;

namespace {

// Centimetres are plenty for a plot and keep the file small.
double cm(double v) { return std::round(v * 100.0) / 100.0; }

json box_json(const Box3& b) {
  return {{"x", cm(b.centre.x())}, {"y", cm(b.centre.y())}, {"z", cm(b.centre.z())},
          {"l", cm(b.length_m)},   {"w", cm(b.width_m)},    {"h", cm(b.height_m)},
          {"yaw", b.yaw_rad}};
}

double get_num(const json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number())
    throw ConfigError(file, 0, key, "missing or not a number");
  return j[key].get<double>();
}

Box3 box_from(const json& j, const std::string& file) {
  Box3 b;
  b.centre = {get_num(j, "x", file), get_num(j, "y", file), get_num(j, "z", file)};
  b.length_m = get_num(j, "l", file);
  b.width_m = get_num(j, "w", file);
  b.height_m = get_num(j, "h", file);
  b.yaw_rad = get_num(j, "yaw", file);
  return b;
}

}  // namespace

json to_json(const ReportData& d) {
  json snaps = json::array();
  for (const BevSnapshot& s : d.bev) {
    json pts = json::array(), gt = json::array(), det = json::object();
    for (const Eigen::Vector3f& p : s.points) pts.push_back({cm(p.x()), cm(p.y()), cm(p.z())});
    for (const Box3& b : s.gt) gt.push_back(box_json(b));
    for (const auto& [name, obs] : s.det) {
      json list = json::array();
      for (const Obstacle& o : obs) {
        json b = box_json(obstacle_box(o));
        b["has_yaw"] = o.yaw_rad.has_value();
        b["id"] = o.id;
        b["confidence"] = o.confidence;
        list.push_back(b);
      }
      det[name] = list;
    }
    snaps.push_back({{"t_s", s.t_s}, {"points", pts}, {"gt", gt}, {"det", det}});
  }
  return {{"config_text", d.config_text}, {"bev", snaps}};
}

ReportData report_data_from_json(const json& j, const std::string& file) {
  ReportData d;
  if (!j.is_object()) throw ConfigError(file, 0, "", "not a JSON object");
  if (j.contains("config_text") && j["config_text"].is_string())
    d.config_text = j["config_text"].get<std::string>();
  if (!j.contains("bev")) return d;
  if (!j["bev"].is_array()) throw ConfigError(file, 0, "bev", "not an array");
  for (const json& s : j["bev"]) {
    BevSnapshot b;
    b.t_s = get_num(s, "t_s", file);
    for (const json& p : s.value("points", json::array())) {
      if (!p.is_array() || p.size() != 3) throw ConfigError(file, 0, "points", "not [x, y, z]");
      b.points.emplace_back(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
    }
    for (const json& g : s.value("gt", json::array())) b.gt.push_back(box_from(g, file));
    const json dets = s.value("det", json::object());
    for (const auto& [name, list] : dets.items()) {
      auto& out = b.det[name];
      for (const json& o : list) {
        const Box3 bx = box_from(o, file);
        Obstacle ob;
        ob.centre = bx.centre;
        ob.length_m = bx.length_m;
        ob.width_m = bx.width_m;
        ob.height_m = bx.height_m;
        if (o.value("has_yaw", false)) ob.yaw_rad = bx.yaw_rad;
        ob.id = o.value("id", -1);
        ob.confidence = o.value("confidence", 1.0);
        out.push_back(ob);
      }
    }
    d.bev.push_back(std::move(b));
  }
  return d;
}

void write_report_data(const std::filesystem::path& file, const ReportData& d) {
  write_file_atomic(file, to_json(d).dump() + "\n");
}

ReportData read_report_data(const std::filesystem::path& file) {
  return report_data_from_json(read_json_file(file), file.string());
}

void write_eval_outputs(const std::filesystem::path& run_dir, const RunMetrics& m,
                        const std::vector<FrameRow>& rows, const ReportData& d) {
  std::filesystem::create_directories(run_dir);
  write_results_json(run_dir / kResultsJson, m);
  write_per_frame_csv(run_dir / kPerFrameCsv, rows);
  write_report_data(run_dir / kReportDataJson, d);
}

void write_eval_outputs(const std::filesystem::path& run_dir, const RunMetrics& m,
                        const ReportData& d) {
  std::filesystem::create_directories(run_dir);
  write_results_json(run_dir / kResultsJson, m);
  write_report_data(run_dir / kReportDataJson, d);
}

}  // namespace lb::eval
