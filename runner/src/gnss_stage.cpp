#include "gnss_stage.hpp"

namespace lb {

GnssStage::GnssStage(const ScenarioConfig& cfg, const GeoOrigin& origin,
                     const std::filesystem::path& dir)
    : cfg_(cfg), csv_(dir / "gnss.csv") {
  for (size_t i = 0; i < cfg.vehicles.size(); ++i) {
    const std::string& name = cfg.vehicles[i].name;
    if (name == cfg.ego) ego_ = i;
    if (name == cfg.target) target_ = i;
    // Each receiver its own stream, derived from the scenario seed and the vehicle's index.
    receivers_.emplace_back(cfg.gnss[i], origin, cfg.seed * 1000003ULL + 17 * i + 1);
    const std::string file = name == cfg.target ? "gnss.nmea" : "gnss_" + name + ".nmea";
    nmea_.push_back(std::make_unique<NmeaWriter>(dir / file));
  }
  epochs_.resize(cfg.vehicles.size());
}

void GnssStage::update(double t_s, const std::vector<ActorState>& states) {
  for (size_t i = 0; i < receivers_.size(); ++i) {
    for (const GnssFix& fix : receivers_[i].update(t_s, states[i].T_world_vehicle)) {
      csv_.append(cfg_.vehicles[i].name, fix);
      nmea_[i]->append(fix, receivers_[i].config());
      epochs_[i].push_back(
          {fix.epoch_s, {fix.easting_m, fix.northing_m}, fix.height_m, fix.heading_rad});
    }
    // Frames only look back a sweep or two: keep the epoch lists short on long runs.
    if (epochs_[i].size() > 400) epochs_[i].erase(epochs_[i].begin(), epochs_[i].begin() + 200);
  }
}

std::optional<Eigen::Vector2d> GnssStage::target_in_ego(double t_s) const {
  if (ego_ == target_) return std::nullopt;
  return target_in_ego_frame(epochs_[ego_], epochs_[target_], t_s);
}

void GnssStage::commit() {
  csv_.commit();
  for (auto& n : nmea_) n->commit();
}

}  // namespace lb
