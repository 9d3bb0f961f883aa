#pragma once
// The RTK-GNSS stage of the runner: one receiver per vehicle fed the exact pose every tick,
// gnss.csv (all vehicles), gnss.nmea (the target's GGA; gnss_<name>.nmea for the others), and
// the epochs the paper's eq. 1 needs (RTK ground truth of the target in the ego frame).
#include <filesystem>
#include <lb/eval/ego_frame.hpp>
#include <lb/scenarios/scenario.hpp>
#include <lb/sensors/gnss.hpp>
#include <lb/sensors/gnss_io.hpp>
#include <memory>
#include <optional>
#include <vector>

namespace lb {

class GnssStage {
 public:
  GnssStage(const ScenarioConfig& cfg, const GeoOrigin& origin, const std::filesystem::path& dir);
  void update(double t_s, const std::vector<ActorState>& states);
  // The target's antenna in the ego frame at t via eq. 1 (antenna to antenna, as the paper
  // had it); nullopt without epochs around t.
  std::optional<Eigen::Vector2d> target_in_ego(double t_s) const;
  void commit();

 private:
  const ScenarioConfig& cfg_;
  size_t ego_ = 0, target_ = 0;
  std::vector<GnssReceiver> receivers_;
  std::vector<std::vector<GnssSample>> epochs_;
  GnssCsvWriter csv_;
  std::vector<std::unique_ptr<NmeaWriter>> nmea_;
};

}  // namespace lb
