// Detector plugins: the example plugin (examples/plugin/) loads by path, relative paths too, and
// detects; a missing file, a library without the entry points and a wrong ABI version give
// errors naming the path; the plugin SDK (`cmake --install` + find_package(lidarbench)) builds
// the example out of tree, and what it builds loads and detects.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <link.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <lb/core/error.hpp>
#include <lb/detectors/plugin.hpp>
#include <string>

namespace {

#ifdef LB_EXAMPLE_PLUGIN
const std::string kPlugin = LB_EXAMPLE_PLUGIN;
const std::string kBadAbi = LB_BAD_ABI_PLUGIN;
#else
const std::string kPlugin, kBadAbi;
#endif

#define REQUIRE_PLUGINS()                                                                \
  if (kPlugin.empty())                                                                   \
  GTEST_SKIP() << "the lb_example_plugin target is not in this build (add_subdirectory(" \
                  "examples/plugin) after the tests in CMakeLists.txt)"

std::string load_error(const std::string& path, const lb::DetectorParams& params = {}) {
  try {
    lb::load_detector_plugin(path, "x", params);
  } catch (const lb::RuntimeError& e) {
    return e.what();
  }
  return "no error";
}

// A frame with flat ground 1.8 m below the sensor and a block of points per entry of `blocks`
// (x0, y0: near corner; 2 m x 1.5 m footprint, 0.2 m spacing, 1 m tall).
lb::LidarFrame frame_with_blocks(const std::vector<std::pair<double, double>>& blocks) {
  lb::LidarFrame f;
  f.mount.height_above_ground_m = 1.8;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j)
      f.points.push_back({static_cast<float>(i), static_cast<float>(j), -1.8f});
  for (const auto& [x0, y0] : blocks)
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 7; ++j)
        for (int k = 0; k <= 4; ++k)
          f.points.push_back({static_cast<float>(x0 + 0.2 * i), static_cast<float>(y0 + 0.2 * j),
                              static_cast<float>(-1.4 + 0.2 * k)});
  return f;
}

// The log of the last shell() command (in the current directory).
std::string lb_test_log() {
  std::ifstream in("plugin_sdk.log");
  return {std::istreambuf_iterator<char>(in), {}};
}

bool library_loaded(const std::string& path) {
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (h) dlclose(h);  // RTLD_NOLOAD took a reference when it found the library
  return h != nullptr;
}

}  // namespace

TEST(Plugin, ExamplePluginDetectsBlocks) {
  REQUIRE_PLUGINS();
  auto det = lb::load_detector_plugin(kPlugin, "mine", {{"cell_m", "0.5"}, {"min_points", "10"}});
  ASSERT_TRUE(det);
  EXPECT_EQ(det->name(), "mine");
  EXPECT_FALSE(det->carries_state());  // the plugin's own answer, through the loader's wrapper
  const lb::DetectionResult r = det->detect(frame_with_blocks({{10.0, -0.7}, {-8.0, 5.0}}));
  ASSERT_EQ(r.obstacles.size(), 2u);
  std::vector<lb::Obstacle> obs = r.obstacles;
  std::sort(obs.begin(), obs.end(), [](auto& a, auto& b) { return a.centre.x() > b.centre.x(); });
  EXPECT_NEAR(obs[0].centre.x(), 11.0, 1e-5);
  EXPECT_NEAR(obs[0].centre.y(), 0.0, 1e-5);
  EXPECT_NEAR(obs[0].length_m, 2.0, 1e-5);
  EXPECT_NEAR(obs[0].width_m, 1.4, 1e-5);
  EXPECT_NEAR(obs[0].height_m, 1.2, 1e-5);                // top at -0.6 m, ground at -1.8 m
  EXPECT_EQ(obs[0].point_indices.size(), 11u * 8u * 5u);  // the ground grid is left out
  EXPECT_NEAR(obs[1].centre.x(), -7.0, 1e-5);
  EXPECT_NEAR(obs[1].centre.y(), 5.7, 1e-5);
  det->reset();
}

TEST(Plugin, EmptyAndSparseFramesGiveNoObstacles) {
  REQUIRE_PLUGINS();
  auto det = lb::load_detector_plugin(kPlugin, "mine", {});
  EXPECT_TRUE(det->detect(lb::LidarFrame{}).obstacles.empty());
  lb::LidarFrame f = frame_with_blocks({});
  f.points.push_back({5.0f, 0.0f, 0.0f});  // one point above the ground: below min_points
  f.points.push_back({0.5f, 0.2f, 0.0f});  // inside min_range_m: the ego itself
  EXPECT_TRUE(det->detect(f).obstacles.empty());
}

TEST(Plugin, BadParametersNameThePlugin) {
  REQUIRE_PLUGINS();
  EXPECT_EQ(load_error(kPlugin, {{"radius", "3"}}),
            "detector plugin '" + kPlugin + "': bad parameter: radius: unknown parameter");
  EXPECT_EQ(load_error(kPlugin, {{"cell_m", "big"}}),
            "detector plugin '" + kPlugin + "': bad parameter: cell_m: not a number ('big')");
  EXPECT_EQ(load_error(kPlugin, {{"cell_m", "0"}}),
            "detector plugin '" + kPlugin + "': bad parameter: cell_m: must be positive");
}

TEST(Plugin, LibraryStaysLoadedWhileTheDetectorLives) {
  REQUIRE_PLUGINS();
  EXPECT_FALSE(library_loaded(kPlugin));
  {
    auto det = lb::load_detector_plugin(kPlugin, "a", {});
    EXPECT_TRUE(library_loaded(kPlugin));
    auto det2 = lb::load_detector_plugin(kPlugin, "b", {});
    det.reset();
    EXPECT_TRUE(library_loaded(kPlugin));  // det2 still holds it
    EXPECT_TRUE(det2->detect(frame_with_blocks({{10.0, 0.0}})).obstacles.size() == 1);
  }
  EXPECT_FALSE(library_loaded(kPlugin));
  EXPECT_NO_THROW(lb::check_detector_plugin(kPlugin));
  EXPECT_FALSE(library_loaded(kPlugin));
}

TEST(Plugin, MissingFileIsAnError) {
  EXPECT_EQ(load_error("/nonexistent/libnothing.so"),
            "detector plugin '/nonexistent/libnothing.so': no such file");
  EXPECT_THROW(lb::check_detector_plugin("libm.so.6"), lb::RuntimeError);  // a file, not a name
}

TEST(Plugin, LibraryWithoutEntryPointsIsAnError) {
  void* h = dlopen("libm.so.6", RTLD_NOW);
  ASSERT_NE(h, nullptr);
  link_map* lm = nullptr;
  ASSERT_EQ(dlinfo(h, RTLD_DI_LINKMAP, &lm), 0);
  const std::string libm = lm->l_name;
  dlclose(h);
  EXPECT_EQ(load_error(libm), "detector plugin '" + libm +
                                  "': not a lidarbench plugin: no symbol 'lb_plugin_abi_version' "
                                  "(see lb/detectors/plugin.hpp)");
  const std::string text_file = std::string(LB_SOURCE_DIR) + "/CMakeLists.txt";
  EXPECT_NE(load_error(text_file).find("detector plugin '" + text_file + "': cannot load: "),
            std::string::npos);
}

TEST(Plugin, AbiMismatchIsAnError) {
  REQUIRE_PLUGINS();
  EXPECT_EQ(load_error(kBadAbi), "detector plugin '" + kBadAbi +
                                     "': built for plugin ABI version 1003, this lidarbench needs "
                                     "version 3 (rebuild the plugin)");
}

// `plugin: liblb_example_plugin.so` (a bare relative name) is a file of the current directory,
// not a name for dlopen's system search.
TEST(Plugin, ARelativeBareNameIsAFileOfTheCurrentDirectory) {
  REQUIRE_PLUGINS();
  const std::filesystem::path here = std::filesystem::current_path();
  std::filesystem::current_path(std::filesystem::path(kPlugin).parent_path());
  const std::string bare = std::filesystem::path(kPlugin).filename().string();
  EXPECT_EQ(load_error(bare), "no error");
  EXPECT_NO_THROW(lb::check_detector_plugin("./" + bare));
  std::filesystem::current_path(here);
}

namespace {

int shell(const std::string& cmd) {
  const int status = std::system((cmd + " >plugin_sdk.log 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// The SDK as a user gets it: installed with `cmake --install`, the example plugin configured
// and built out of tree with find_package(lidarbench), then loaded and run.
TEST(PluginSdk, TheExampleBuildsOutOfTreeAgainstTheInstalledPackage) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("lb_plugin_sdk_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path here = fs::current_path();
  fs::current_path(dir);
  const std::string build_dir = fs::path(LB_TEST_BIN_DIR).parent_path().string();
  const std::string src = LB_SOURCE_DIR;
  ASSERT_EQ(shell("cmake --install " + build_dir + " --prefix " + (dir / "prefix").string()), 0)
      << lb_test_log();
  EXPECT_TRUE(fs::exists(dir / "prefix/include/lb/detectors/plugin.hpp"));
  EXPECT_TRUE(fs::exists(dir / "prefix/lib/cmake/lidarbench/lidarbenchConfig.cmake"));
  EXPECT_TRUE(fs::exists(dir / "prefix/bin/lidarbench"));
  ASSERT_EQ(shell("cmake -S " + src + "/examples/plugin/sdk -B " + (dir / "b").string() +
                  " -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=" LB_TEST_CXX_COMPILER
                  " -DCMAKE_PREFIX_PATH=" +
                  (dir / "prefix").string()),
            0)
      << lb_test_log();
  ASSERT_EQ(shell("cmake --build " + (dir / "b").string()), 0) << lb_test_log();
  const std::string plugin = (dir / "b/liblb_example_plugin.so").string();
  ASSERT_TRUE(fs::exists(plugin)) << lb_test_log();
  auto det = lb::load_detector_plugin(plugin, "sdk", {{"cell_m", "0.5"}, {"min_points", "10"}});
  EXPECT_EQ(det->detect(frame_with_blocks({{10.0, -0.7}, {-8.0, 5.0}})).obstacles.size(), 2u);
  det.reset();
  fs::current_path(here);
  if (!HasFailure()) fs::remove_all(dir);
}
