#include <lb/detectors/detector.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/geometric.hpp>

namespace lb {

// Add one line per built-in detector as it lands (each declared in its own header). Each
// validator is its factory's parsing (the ParamSpec table and the cross checks) and, for the
// networks, the model file's checks, without building the detector.
void register_builtin_detectors(DetectorRegistry& registry) {
  registry.add("geometric", make_geometric_detector,
               [](const DetectorParams& p) { parse_geometric_params(p, false); });
  registry.add("geometric_lshape", make_geometric_lshape_detector,
               [](const DetectorParams& p) { parse_geometric_params(p, true); });
  registry.add("fcnn", make_fcnn_detector,
               [](const DetectorParams& p) { check_fcnn_config(parse_fcnn_params(p)); });
  registry.add("fcnn_apollo", make_fcnn_apollo_detector, [](const DetectorParams& p) {
    check_fcnn_config(parse_fcnn_params(fcnn_apollo_params(p)));
  });
  registry.add("fcnn_apollo16", make_fcnn_apollo16_detector, [](const DetectorParams& p) {
    check_fcnn_config(parse_fcnn_params(fcnn_apollo16_params(p)));
  });
}

}  // namespace lb
