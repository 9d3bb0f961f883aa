// Validation before a run goes through the detector registry without building the detector
// (issue 24 item 2): a validator per entry, the fcnn model file checked but not loaded, and
// check_detector (scenarios, `detect --config`) on top of it with its messages unchanged.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/detectors/detector.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <lb/detectors/fcnn_network.hpp>
#include <lb/scenarios/detector_yaml.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;

// Counts what a registry entry was asked to do.
struct Counts {
  int built = 0;
  int checked = 0;
};

void add_counted(lb::DetectorRegistry& r, const std::string& name, Counts& n, bool validator) {
  auto factory = [&n](const lb::DetectorParams&) -> std::unique_ptr<lb::Detector> {
    ++n.built;
    return nullptr;
  };
  if (!validator) return r.add(name, factory);
  r.add(name, factory, [&n](const lb::DetectorParams& p) {
    ++n.checked;
    if (p.count("bad")) throw std::invalid_argument("bad: refused");
  });
}

// The message of what `f` throws, "" when it throws nothing.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// A folder per process: ctest runs this file's tests as parallel processes.
fs::path temp_dir() {
  const fs::path d =
      fs::temp_directory_path() / ("lb_detector_validate_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void validate_fcnn(const std::string& model) {
  lb::detector_registry().validate("fcnn", {{"model", model}});
}

void create_fcnn(const std::string& model) {
  lb::detector_registry().create("fcnn", {{"model", model}});
}

TEST(DetectorValidate, RunsTheValidatorNotTheFactory) {
  lb::DetectorRegistry r;
  Counts n;
  add_counted(r, "counted", n, true);
  r.validate("counted", {});
  EXPECT_EQ(n.checked, 1);
  EXPECT_EQ(n.built, 0);
  EXPECT_EQ(error_of([&] { r.validate("counted", {{"bad", "1"}}); }), "bad: refused");
  EXPECT_EQ(error_of([&] { r.validate("nosuch", {}); }), "unknown detector 'nosuch'");
  // An entry without a validator is built and dropped (a detector registered the old way).
  Counts plain;
  add_counted(r, "plain", plain, false);
  r.validate("plain", {});
  EXPECT_EQ(plain.built, 1);
}

TEST(DetectorValidate, CheckDetectorDoesNotConstruct) {
  Counts n;
  add_counted(lb::detector_registry(), "counted", n, true);
  const lb::Fields f(lb::load_yaml_text("detectors: [counted]\n", "s.yaml"), "s.yaml");
  lb::check_detector(f, "detectors", {"counted", "", {}});
  EXPECT_EQ(n.checked, 1);
  EXPECT_EQ(n.built, 0);
  EXPECT_EQ(error_of([&] {
              lb::check_detector(f, "detectors", {"counted", "", {{"bad", "1"}}});
            }),
            "s.yaml:1: field 'detectors': bad: refused");
}

TEST(DetectorValidate, FcnnMissingModelSaysWhatLoadingSays) {
  const std::string missing = "/nonexistent/m.onnx";
  EXPECT_EQ(error_of([&] { validate_fcnn(missing); }),
            "model: file '/nonexistent/m.onnx' not found");
  EXPECT_EQ(error_of([&] { create_fcnn(missing); }), error_of([&] { validate_fcnn(missing); }));
  const fs::path txt = temp_dir() / "m.txt";
  std::ofstream(txt) << "x";
  EXPECT_EQ(error_of([&] { validate_fcnn(txt.string()); }),
            "model: '" + txt.string() + "' is neither .onnx nor .prototxt");
  EXPECT_EQ(error_of([&] { create_fcnn(txt.string()); }),
            "model: '" + txt.string() + "' is neither .onnx nor .prototxt");
  const fs::path proto = temp_dir() / "m.prototxt";
  std::ofstream(proto) << "name: \"x\"\n";
  const std::string weights = (temp_dir() / "m.caffemodel").string();
  EXPECT_EQ(error_of([&] { validate_fcnn(proto.string()); }),
            "weights: file '" + weights + "' not found");
  fs::remove_all(temp_dir());
}

TEST(DetectorValidate, FcnnReadsTheModelsTagsNotTheNetwork) {
  // A well-formed ONNX file of another network (the compact layers without the last
  // deconvolution): building the detector refuses it; validation, which does not load the
  // network, lets it pass.
  lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  const lb::FcnnWeights w = lb::random_fcnn_weights(arch, 2);
  arch.layers.pop_back();
  arch.output_name = arch.layers.back().name;
  const fs::path other = temp_dir() / "other.onnx";
  lb::write_fcnn_onnx(other, arch, w);
  EXPECT_EQ(error_of([&] { validate_fcnn(other.string()); }), "");
  EXPECT_NE(error_of([&] { create_fcnn(other.string()); }).find("is not the project's FCNN"),
            std::string::npos);
  // Bytes that are no protocol-buffers message fail validation ('n' is field 13, wire type 6).
  const fs::path garbage = temp_dir() / "g.onnx";
  std::ofstream(garbage) << "not a network\n";
  EXPECT_EQ(error_of([&] { validate_fcnn(garbage.string()); }),
            "fcnn: '" + garbage.string() + "' is not an ONNX model (wire type 6 at byte 0)");
  // The shipped models pass, with each built-in entry's defaults.
  for (const char* name : {"fcnn", "fcnn_apollo", "fcnn_apollo16", "geometric", "geometric_lshape"})
    EXPECT_EQ(error_of([&] { lb::detector_registry().validate(name, {}); }), "") << name;
  EXPECT_EQ(error_of([&] {
              lb::detector_registry().validate("geometric", {{"tracking", "maybe"}});
            }),
            error_of([&] {
              lb::detector_registry().create("geometric", {{"tracking", "maybe"}});
            }));
  fs::remove_all(temp_dir());
}

}  // namespace
