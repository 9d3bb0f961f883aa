// The paper's findings beside the run's own metrics (docs/evaluation.md, "The paper's
// findings"). The paper's figures are data here, each with the section that states it; every
// bench figure comes from the run's RunMetrics.
#include <cmath>
#include <cstdio>
#include <lb/eval/paper_findings.hpp>

namespace lb::eval {

namespace {

using Values = std::vector<FindingValue>;

// The paper's figures (../shared/docs/paper.tex; docs/paper.md quotes none of its sentences).
struct PaperOffset {
  double mean_m, std_m;
};
constexpr PaperOffset kGeomX{-2.09, 1.25};  // Sec. VI: delta_G, sigma_G against RTK
constexpr PaperOffset kFcnnX{1.77, 0.54};   // Sec. VI: delta_F, sigma_F against RTK
struct PaperSizes {
  double e_l, sigma_l, e_w, sigma_w;  // [m]
};
constexpr PaperSizes kGeomSizes{4.03, 1.7, 2.12, 0.37};  // Table I, column Geom
constexpr PaperSizes kFcnnSizes{4.48, 0.6, 2.25, 0.23};  // Table I, column FCNN
constexpr int kFcnnCells = 672;      // Sec. III, step 2: a 6 x 672 x 672 BEV input
constexpr int kFcnnChannels = 6;     // Sec. III, step 2
constexpr double kLeverArmX = -1.3;  // Sec. VI: the antenna 1.2 m ahead of the back of the 5 m
                                     // van, 1.3 m behind its centroid [m]
constexpr double kLeverArmY = 0.0;   // Sec. VI: 1 m in from the lateral edge of the 2 m van [m]

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

std::string fmt(std::optional<double> v, const char* spec = "%+.2f") {
  if (!v) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, spec, *v);
  return b;
}

// "following -1.20 (n 300), ..." over the phases with data.
std::string by_phase(const GtMetrics& g, OffsetStats TargetMetrics::*field) {
  std::string s;
  for (const auto& [phase, t] : g.by_phase) {
    const OffsetStats& o = t.*field;
    if (o.n == 0) continue;
    s += (s.empty() ? "" : ", ") + phase + " " + fmt(o.mean) + " (n " + std::to_string(o.n) + ")";
  }
  return s.empty() ? "no phase with data" : s;
}

PaperFinding x_offset(const std::string& name, const DetectorMetrics& d, const PaperOffset& p,
                      const char* finding) {
  PaperFinding f{finding, name,  "Sec. VI", {{"mean_m", p.mean_m}, {"std_m", p.std_m}},
                 {},      false, ""};
  const OffsetStats& x = d.rtk.target.x_loc;
  f.bench = {{"mean_m", x.mean}, {"std_m", x.std}};
  if (!x.mean) {
    f.reason = "no frame with the target detected and an RTK fix";
    return f;
  }
  // The paper explains the sign (Sec. VI: centroid of the visible points vs the antenna behind
  // the centre), so the sign is the finding; the size is in the reason.
  f.reproduced = (*x.mean < 0) == (p.mean_m < 0);
  f.reason = "mean " + fmt(x.mean) + " m, sigma " + fmt(x.std, "%.2f") + " m (n " +
             std::to_string(x.n) + "): " + (f.reproduced ? "the paper's sign" : "sign differs") +
             ", " + fmt(std::abs(*x.mean - p.mean_m), "%.2f") +
             " m from its mean; by phase: " + by_phase(d.rtk, &TargetMetrics::x_loc);
  return f;
}

// Frames, detections and detections centred within 1 m over every phase but `except`.
struct PhaseCounts {
  std::size_t frames = 0, detected = 0, centred_1m = 0;
};

PhaseCounts other_phases(const GtMetrics& g, const std::string& except) {
  PhaseCounts n;
  for (const auto& [phase, t] : g.by_phase)
    if (phase != except) {
      n.frames += t.frames;
      n.detected += t.detected;
      n.centred_1m += t.centred_1m;
    }
  return n;
}

PaperFinding inline_blindness(const std::string& name, const DetectorMetrics& d,
                              const PaperFindingsConfig& c) {
  PaperFinding f{"FCNN gives no detection while following in line",
                 name,
                 "Sec. VI (Time in [100, 130] s), Sec. VII",
                 {{"availability_following", 0.0}},
                 {},
                 false,
                 ""};
  const auto it = d.exact.by_phase.find("following");
  const TargetMetrics inline_m = it == d.exact.by_phase.end() ? TargetMetrics{} : it->second;
  const PhaseCounts n = other_phases(d.exact, "following");
  const std::size_t frames = n.frames;
  const auto share = [frames](std::size_t k) {
    return frames ? std::optional<double>(double(k) / double(frames)) : std::nullopt;
  };
  const std::optional<double> other = share(n.detected);
  f.bench = {{"availability_following", inline_m.availability},
             {"availability_other_phases", other},
             {"centre_1m_following", inline_m.availability_centre_1m},
             {"centre_1m_other_phases", share(n.centred_1m)}};
  if (!inline_m.availability || !other) {
    f.reason = "no in-line following frames with the target (or no other phase) in this run";
    return f;
  }
  f.reproduced =
      *inline_m.availability < c.blind_max_availability && *other >= c.seen_min_availability;
  f.reason = "in-line following " + fmt(inline_m.availability, "%.2f") + " (n " +
             std::to_string(inline_m.frames) + " frames), other phases " + fmt(other, "%.2f") +
             " (n " + std::to_string(frames) + "); bounds < " +
             fmt(c.blind_max_availability, "%.1f") +
             " and >= " + fmt(c.seen_min_availability, "%.1f") + "; centre within 1 m: in line " +
             fmt(inline_m.availability_centre_1m, "%.2f") + ", other phases " +
             fmt(share(n.centred_1m), "%.2f") +
             " (a box on the face it sees counts in availability, within the 4 m gate)";
  return f;
}

bool within(std::optional<double> v, double centre, double half) {
  return v && std::abs(*v - centre) <= half + 1e-12;
}

PaperFinding sizes(const std::string& name, const DetectorMetrics& d, const PaperSizes& p,
                   const char* finding) {
  PaperFinding f{
      finding,
      name,
      "Sec. VI, Table I",
      {{"E_l_m", p.e_l}, {"sigma_l_m", p.sigma_l}, {"E_w_m", p.e_w}, {"sigma_w_m", p.sigma_w}},
      {},
      false,
      ""};
  const SizeStats &l = d.rtk.target.length, &w = d.rtk.target.width;
  f.bench = {
      {"E_l_m", l.mean_m}, {"sigma_l_m", l.std_m}, {"E_w_m", w.mean_m}, {"sigma_w_m", w.std_m}};
  if (!l.mean_m || !w.mean_m) {
    f.reason = "no detection of the target with an RTK fix";
    return f;
  }
  // Each mean within the paper's mean +- its own spread.
  const bool l_ok = within(l.mean_m, p.e_l, p.sigma_l), w_ok = within(w.mean_m, p.e_w, p.sigma_w);
  f.reproduced = l_ok && w_ok;
  f.reason = "E[l] " + fmt(l.mean_m, "%.2f") + (l_ok ? " within " : " outside ") +
             fmt(p.e_l, "%.2f") + " +- " + fmt(p.sigma_l, "%.2f") + ", E[w] " +
             fmt(w.mean_m, "%.2f") + (w_ok ? " within " : " outside ") + fmt(p.e_w, "%.2f") +
             " +- " + fmt(p.sigma_w, "%.2f") + " (n " + std::to_string(l.n) + ")";
  return f;
}

PaperFinding input_grid(const std::string& name, const PaperDetectorInfo* info) {
  PaperFinding f{"FCNN input: Apollo cnnseg, 672 x 672 cells, 6 channels",
                 name,
                 "Sec. III (step 2)",
                 {{"grid_cells", kFcnnCells}, {"channels", kFcnnChannels}},
                 {},
                 false,
                 ""};
  auto opt = [](std::optional<int> v) { return v ? std::optional<double>(*v) : std::nullopt; };
  const std::optional<int> cells = info ? info->grid_cells : std::nullopt;
  const std::optional<int> ch = info ? info->channels : std::nullopt;
  f.bench = {{"grid_cells", opt(cells)},
             {"channels", opt(ch)},
             {"range_m", info ? info->range_m : std::nullopt}};
  if (!cells || !ch) {
    f.reason = "the detector's grid is not known to the evaluation";
    return f;
  }
  f.reproduced = *cells == kFcnnCells && *ch == kFcnnChannels;
  f.reason = std::to_string(*cells) + " cells over +-" + fmt(info->range_m, "%.0f") + " m (" +
             fmt(info->range_m ? std::optional<double>(2 * *info->range_m / *cells) : std::nullopt,
                 "%.3f") +
             " m a cell), " + std::to_string(*ch) + " channels";
  return f;
}

PaperFinding sigma_below(const std::string& name, const DetectorMetrics& fcnn,
                         const std::string& geom_name, const DetectorMetrics* geom) {
  PaperFinding f{"FCNN sigma_x below geometric sigma_x",
                 name,
                 "Sec. VI",
                 {{"fcnn_std_m", kFcnnX.std_m}, {"geometric_std_m", kGeomX.std_m}},
                 {},
                 false,
                 ""};
  const std::optional<double> a = fcnn.rtk.target.x_loc.std;
  const std::optional<double> b = geom ? geom->rtk.target.x_loc.std : std::nullopt;
  f.bench = {{"fcnn_std_m", a}, {"geometric_std_m", b}};
  if (!a || !b) {
    f.reason = geom ? "too few detections for a spread" : "no geometric detector in the run";
    return f;
  }
  f.reproduced = *a < *b;
  f.reason = name + " " + fmt(a, "%.2f") + " m vs " + geom_name + " " + fmt(b, "%.2f") + " m";
  return f;
}

PaperFinding lever_arm(const RunMetrics& m, const PaperFindingsConfig& c) {
  PaperFinding f{"RTK ground truth carries the antenna's lever-arm offset",
                 "",
                 "Sec. VI",
                 {{"x_m", kLeverArmX}, {"y_m", kLeverArmY}},
                 {{"x_m", m.rtk_minus_exact_x.mean}, {"y_m", m.rtk_minus_exact_y.mean}},
                 false,
                 ""};
  if (!m.rtk_minus_exact_x.mean) {
    f.reason = "no frame with an RTK fix";
    return f;
  }
  f.reproduced = within(m.rtk_minus_exact_x.mean, kLeverArmX, c.lever_arm_tolerance_m);
  f.reason = "RTK - exact x mean " + fmt(m.rtk_minus_exact_x.mean) + " m (sigma " +
             fmt(m.rtk_minus_exact_x.std, "%.2f") + ", n " + std::to_string(m.rtk_minus_exact_x.n) +
             "), y mean " + fmt(m.rtk_minus_exact_y.mean) + " m; " +
             (f.reproduced ? "within " : "outside ") + fmt(c.lever_arm_tolerance_m, "%.2f") +
             " m of " + fmt(kLeverArmX);
  return f;
}

const PaperDetectorInfo* info_of(const PaperFindingsInput& in, const std::string& name) {
  for (const PaperDetectorInfo& i : in.detectors)
    if (i.name == name) return &i;
  return nullptr;
}

// The geometric detector the FCNN's spread is compared with: `geometric` itself, else the
// first geometric* one.
const std::string* reference_geometric(const RunMetrics& m) {
  if (m.detectors.count("geometric")) return &m.detectors.find("geometric")->first;
  for (const auto& [name, d] : m.detectors)
    if (starts_with(name, "geometric")) return &name;
  return nullptr;
}

}  // namespace

std::vector<PaperFinding> paper_findings(const RunMetrics& m, const PaperFindingsInput& in) {
  std::vector<PaperFinding> out;
  for (const auto& [name, d] : m.detectors)
    if (starts_with(name, "geometric")) {
      out.push_back(x_offset(name, d, kGeomX, "geometric x offset vs RTK"));
      out.push_back(sizes(name, d, kGeomSizes, "geometric E[l], sigma_l, E[w], sigma_w"));
    }
  const std::string* geom = reference_geometric(m);
  for (const auto& [name, d] : m.detectors)
    if (starts_with(name, "fcnn")) {
      out.push_back(x_offset(name, d, kFcnnX, "FCNN x offset vs RTK"));
      out.push_back(inline_blindness(name, d, in.config));
      out.push_back(sizes(name, d, kFcnnSizes, "FCNN E[l], sigma_l, E[w], sigma_w"));
      out.push_back(input_grid(name, info_of(in, name)));
      out.push_back(sigma_below(name, d, geom ? *geom : "geometric",
                                geom ? &m.detectors.at(*geom) : nullptr));
    }
  out.push_back(lever_arm(m, in.config));
  return out;
}

nlohmann::json to_json(const std::vector<PaperFinding>& findings) {
  auto values = [](const Values& v) {
    nlohmann::json j = nlohmann::json::object();
    for (const FindingValue& e : v)
      j[e.key] = e.value && std::isfinite(*e.value) ? nlohmann::json(*e.value) : nullptr;
    return j;
  };
  nlohmann::json a = nlohmann::json::array();
  for (const PaperFinding& f : findings)
    a.push_back({{"finding", f.finding},
                 {"detector", f.detector},
                 {"source", f.source},
                 {"paper", values(f.paper)},
                 {"bench", values(f.bench)},
                 {"reproduced", f.reproduced},
                 {"reason", f.reason}});
  return a;
}

}  // namespace lb::eval
