#include <lb/detectors/detector.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/geometric.hpp>

namespace lb {

// Add one line per built-in detector as it lands (each declared in its own header).
void register_builtin_detectors(DetectorRegistry& registry) {
  registry.add("geometric", make_geometric_detector);
  registry.add("geometric_lshape", make_geometric_lshape_detector);
  registry.add("fcnn", make_fcnn_detector);
  registry.add("fcnn_apollo", make_fcnn_apollo_detector);
  registry.add("fcnn_apollo16", make_fcnn_apollo16_detector);
}

}  // namespace lb
