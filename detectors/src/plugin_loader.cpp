// Detector plugins through dlopen/dlsym (detectors/include/lb/detectors/plugin.hpp).
#include <dlfcn.h>

#include <filesystem>
#include <lb/core/error.hpp>
#include <lb/detectors/plugin.hpp>
#include <stdexcept>

namespace lb {
namespace {

using AbiFn = int (*)();
using CreateFn = Detector* (*)(const DetectorParams*);
using DestroyFn = void (*)(Detector*);

// An open library and its three entry points; dlclose'd when the last owner goes.
struct PluginLibrary {
  std::shared_ptr<void> handle;
  CreateFn create = nullptr;
  DestroyFn destroy = nullptr;
};

[[noreturn]] void plugin_fail(const std::string& path, const std::string& why) {
  throw RuntimeError("detector plugin '" + path + "': " + why);
}

void* find_symbol(void* handle, const std::string& path, const char* symbol) {
  dlerror();  // clear a stale error: a symbol's address may legitimately be null
  void* p = dlsym(handle, symbol);
  if (!p || dlerror())
    plugin_fail(path, std::string("not a lidarbench plugin: no symbol '") + symbol +
                          "' (see lb/detectors/plugin.hpp)");
  return p;
}

PluginLibrary open_plugin(const std::string& path) {
  // A plugin is always a file, relative to the current directory when not absolute. dlopen
  // would search the system paths for a name without a slash (`libfoo.so`), so it gets the
  // absolute path.
  if (!std::filesystem::is_regular_file(path)) plugin_fail(path, "no such file");
  const std::string file = std::filesystem::absolute(path).string();
  // RTLD_LOCAL: two plugins may define the same internal symbols without clashing.
  void* raw = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!raw) {
    const char* err = dlerror();
    plugin_fail(path, std::string("cannot load: ") + (err ? err : "unknown dlopen error"));
  }
  PluginLibrary lib;
  lib.handle = std::shared_ptr<void>(raw, [](void* h) { dlclose(h); });
  const auto abi = reinterpret_cast<AbiFn>(find_symbol(raw, path, "lb_plugin_abi_version"));
  lib.create = reinterpret_cast<CreateFn>(find_symbol(raw, path, "lb_create_detector"));
  lib.destroy = reinterpret_cast<DestroyFn>(find_symbol(raw, path, "lb_destroy_detector"));
  const int version = abi();
  if (version != LB_PLUGIN_ABI_VERSION)
    plugin_fail(path, "built for plugin ABI version " + std::to_string(version) +
                          ", this lidarbench needs version " +
                          std::to_string(LB_PLUGIN_ABI_VERSION) + " (rebuild the plugin)");
  return lib;
}

// Forwards to the plugin's detector; destroys it through the plugin, then lets the library go.
class PluginDetector : public Detector {
 public:
  PluginDetector(PluginLibrary lib, Detector* inner, std::string name)
      : lib_(std::move(lib)), inner_(inner), name_(std::move(name)) {}
  ~PluginDetector() override { lib_.destroy(inner_); }
  PluginDetector(const PluginDetector&) = delete;
  PluginDetector& operator=(const PluginDetector&) = delete;
  DetectionResult detect(const LidarFrame& frame) override { return inner_->detect(frame); }
  void reset() override { inner_->reset(); }
  std::string name() const override { return name_; }
  bool carries_state() const override { return inner_->carries_state(); }

 private:
  PluginLibrary lib_;  // declared first: destroyed after inner_ is released
  Detector* inner_;
  std::string name_;
};

}  // namespace

std::unique_ptr<Detector> load_detector_plugin(const std::string& path, const std::string& name,
                                               const DetectorParams& params) {
  PluginLibrary lib = open_plugin(path);
  Detector* inner = nullptr;
  try {
    inner = lib.create(&params);
  } catch (const std::exception& e) {
    plugin_fail(path, std::string("bad parameter: ") + e.what());
  }
  if (!inner) plugin_fail(path, "lb_create_detector returned no detector");
  return std::make_unique<PluginDetector>(std::move(lib), inner, name);
}

void check_detector_plugin(const std::string& path) { open_plugin(path); }

}  // namespace lb
