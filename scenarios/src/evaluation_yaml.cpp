// The scenario's `evaluation` block: the scoring ROI, the warm-up and the paper's findings.
#include <algorithm>
#include <cmath>
#include <lb/detectors/detector.hpp>
#include <lb/scenarios/evaluation_yaml.hpp>

namespace lb {

double default_warmup_s(const ScenarioConfig& cfg) {
  int sweeps = 0;
  for (const DetectorSpec& d : cfg.detectors) {
    // The loader has already created this detector once, so its parameters parse.
    if (d.plugin.empty()) sweeps = std::max(sweeps, confirmation_sweeps(d.name, d.params));
  }
  // A target seen from the first frame is confirmed on its n-th hit, the frame that ends n - 1
  // sweep periods after the first one; the frames before it are the warm-up.
  return sweeps > 1 ? (sweeps - 1) / cfg.lidar.rotation_hz : 0.0;
}

void read_evaluation(const Fields& top, ScenarioConfig& cfg) {
  std::optional<double> warmup;
  if (top.has("evaluation")) {
    const Fields e = top.child("evaluation");
    if (e.has("warmup_s")) {
      double w = 0;
      e.opt("warmup_s", w);
      if (!(w >= 0 && w <= cfg.duration_s))
        e.fail("warmup_s", "must be in [0, duration_s = " + std::to_string(cfg.duration_s) + "]");
      warmup = w;
    }
    if (e.has("roi")) {
      const Fields r = e.child("roi");
      std::string kind = "track";
      r.opt("kind", kind).opt("margin_m", cfg.roi.margin_m);
      r.finish();
      if (kind != "track" && kind != "none") r.fail("kind", "must be track or none");
      cfg.roi.kind = kind == "track" ? RoiConfig::Kind::kTrack : RoiConfig::Kind::kNone;
      if (!(cfg.roi.margin_m >= 0 && cfg.roi.margin_m <= 50))
        r.fail("margin_m", "must be in [0, 50] m");
    }
    e.opt("paper_findings", cfg.paper_findings);
    e.finish();
  }
  cfg.evaluation.warmup_s = warmup ? *warmup : default_warmup_s(cfg);
}

}  // namespace lb
