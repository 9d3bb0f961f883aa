#include <lb/detectors/detector.hpp>
#include <stdexcept>

namespace lb {

// Each built-in detector's translation unit defines its registration function; they are
// called here explicitly (no static-initialisation tricks).
void register_builtin_detectors(DetectorRegistry& registry);

void DetectorRegistry::add(const std::string& name, DetectorFactory factory) {
  factories_[name] = std::move(factory);
}

bool DetectorRegistry::has(const std::string& name) const { return factories_.count(name) > 0; }

std::unique_ptr<Detector> DetectorRegistry::create(const std::string& name,
                                                   const DetectorParams& params) const {
  const auto it = factories_.find(name);
  if (it == factories_.end()) throw std::invalid_argument("unknown detector '" + name + "'");
  return it->second(params);
}

std::vector<std::string> DetectorRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, f] : factories_) out.push_back(name);
  return out;
}

DetectorRegistry& detector_registry() {
  static DetectorRegistry registry = [] {
    DetectorRegistry r;
    register_builtin_detectors(r);
    return r;
  }();
  return registry;
}

}  // namespace lb
