#include <lb/detectors/detector.hpp>
#include <stdexcept>

namespace lb {

// Each built-in detector's translation unit defines its registration function; they are
// called here explicitly (no static-initialisation tricks).
void register_builtin_detectors(DetectorRegistry& registry);

void DetectorRegistry::add(const std::string& name, DetectorFactory factory,
                           DetectorValidator validate) {
  entries_[name] = {std::move(factory), std::move(validate)};
}

bool DetectorRegistry::has(const std::string& name) const { return entries_.count(name) > 0; }

const DetectorRegistry::Entry& DetectorRegistry::entry(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) throw std::invalid_argument("unknown detector '" + name + "'");
  return it->second;
}

std::unique_ptr<Detector> DetectorRegistry::create(const std::string& name,
                                                   const DetectorParams& params) const {
  return entry(name).create(params);
}

void DetectorRegistry::validate(const std::string& name, const DetectorParams& params) const {
  const Entry& e = entry(name);
  if (e.validate)
    e.validate(params);
  else
    e.create(params);
}

std::vector<std::string> DetectorRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : entries_) out.push_back(name);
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
