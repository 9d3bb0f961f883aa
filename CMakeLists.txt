cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's VTK config needs it.
project(lidarbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(cmake/Dependencies.cmake)
include(cmake/ProjectOptions.cmake)

# One static library per folder, linked one way (docs/architecture.md):
#   core <- formats ; core <- sim ; sim, formats <- sensors ; core <- detectors ;
#   formats <- eval <- report ; all of those <- scenarios <- dataset <- runner (+ report) <-
#   offline_eval, sweeps, replay, ci ;
#   detectors <- bench ; everything <- apps ; sensors <- testing (tests and benchmarks only)
lb_add_library(lb_core core Eigen3::Eigen nlohmann_json::nlohmann_json)
# spdlog is no public header's: each library that logs links it PRIVATE itself.
# The on-disk formats (PCD, KITTI, pcap/VLP-16 packets, NMEA) and the text helpers every reader
# and writer shares (CSV lines, XML/HTML escaping, KITTI's types).
lb_add_library(lb_formats formats lb_core)
target_link_libraries(lb_formats PRIVATE lb::pcl)  # PCD, in formats/src/pcl_adapter.cpp only
lb_add_library(lb_sim sim lb_core)
# Embree, GeographicLib and libsumo stay behind sim's own sources (ray_scene_impl.hpp, geo.cpp,
# sumo_adapter.cpp): none of their headers is in a public one.
target_link_libraries(lb_sim PRIVATE embree lb::geographiclib lb::libsumo spdlog::spdlog)
target_compile_definitions(lb_sim PRIVATE
  LB_NETCONVERT="${NETCONVERT_EXECUTABLE}" LB_SUMO="${SUMO_EXECUTABLE}")
lb_add_library(lb_sensors sensors lb_sim lb_formats)
# Boost.Random (the range noise), the MCAP chunk codecs (mcap_compression.cpp) and GeographicLib
# (the receiver's geodesy, through sim/geo.hpp): private to sensors' sources.
target_link_libraries(lb_sensors PRIVATE lb::geographiclib Boost::headers lb::zstd lb::lz4
  spdlog::spdlog)
lb_add_library(lb_detectors detectors lb_core)
# PCL and OpenCV only behind detectors' adapters (pcl_adapter.cpp, opencv_adapter.cpp,
# fcnn/dnn_adapter.cpp).
target_link_libraries(lb_detectors PRIVATE lb::pcl lb::opencv)
target_link_libraries(lb_detectors PUBLIC ${CMAKE_DL_LIBS})  # detector plugins (dlopen)
# oneDNN and OpenMP only inside detectors/src/fcnn/onednn_adapter.cpp.
target_link_libraries(lb_detectors PRIVATE DNNL::dnnl OpenMP::OpenMP_CXX)
# The shipped models' folder (models/) for detectors' default model files (fcnn/params.cpp).
target_compile_definitions(lb_detectors PRIVATE LB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
lb_add_library(lb_eval eval lb_core lb_formats)
target_link_libraries(lb_eval PRIVATE Boost::headers)  # Boost.Graph's matching (tracking.cpp)
# The run's report: HTML pages, gnuplot figures, the compare page (report/), on eval's results.
lb_add_library(lb_report report lb_eval lb_formats)
# The scenario model and its loaders (every YAML file through Fields, validated once). yaml-cpp
# only behind scenarios' adapter (yaml_fields.cpp): the loaders' headers name lb::Fields and
# lb::YamlNode, never a YAML:: type.
lb_add_library(lb_scenarios scenarios lb_sim lb_sensors lb_detectors lb_eval)
target_link_libraries(lb_scenarios PRIVATE yaml-cpp)
target_compile_definitions(lb_scenarios PUBLIC LB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# KITTI-format data: a frame's labels (objects, occlusion from the camera, calib), dataset
# export (`lidarbench dataset`), merges. OpenCV for the camera images (dataset_camera.cpp).
lb_add_library(lb_dataset dataset lb_scenarios)
target_link_libraries(lb_dataset PRIVATE lb::opencv)
# The runner: the tick loop, its stages, checkpoints, the run folder, the run's frames read
# back and the run as an MCAP bag; the KITTI tracking output through lb_dataset's labels.
lb_add_library(lb_runner runner lb_dataset lb_report)
target_link_libraries(lb_runner PRIVATE Threads::Threads spdlog::spdlog)  # Threads: the detector lanes
# The workflows on top of the runner, each its own library: offline evaluation of external
# detections (`eval`), sweeps (study files, points as child processes, the table and figures),
# replay of recordings (`detect`), and the scenario CI suite.
lb_add_library(lb_offline_eval offline_eval lb_runner)
target_link_libraries(lb_offline_eval PRIVATE spdlog::spdlog)
lb_add_library(lb_sweeps sweeps lb_runner)
# Sweeps patch a scenario's YAML tree (sweeps/src/sweep_patch.cpp): yaml-cpp of their own, private.
target_link_libraries(lb_sweeps PRIVATE yaml-cpp)
lb_add_library(lb_replay replay lb_runner)
target_link_libraries(lb_replay PRIVATE spdlog::spdlog)
lb_add_library(lb_ci ci lb_runner)
# The bench report (`lidarbench bench`): figures from the benchmarks' JSON against their targets
# (bench/src; the benchmark executables are bench/*_bench.cpp).
lb_add_library(lb_bench bench lb_detectors)
# Synthetic scenes and hand-made meshes for the tests and the benchmarks (testing/).
lb_add_library(lb_testing testing lb_sensors)

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.cpp)
add_executable(lidarbench ${app_srcs})
target_link_libraries(lidarbench PRIVATE lb_sweeps lb_replay lb_ci lb_offline_eval lb_bench CLI11::CLI11
  spdlog::spdlog lb_warnings)

# The plugin SDK: the headers a detector plugin uses, as one INTERFACE target (the in-tree
# example plugins use it too), installed with a package config so that a plugin builds out of
# tree with find_package(lidarbench) (docs/scenario_ci.md).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
add_library(lb_plugin_sdk INTERFACE)
target_include_directories(lb_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/core/include>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/detectors/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lb_plugin_sdk INTERFACE Eigen3::Eigen)
target_compile_features(lb_plugin_sdk INTERFACE cxx_std_17)
set_target_properties(lb_plugin_sdk PROPERTIES EXPORT_NAME plugin_sdk)
# The binary keeps the run path its libraries need (OpenMPI's folder, for PCL's VTK) when
# installed: built with its install run path, so `cmake --install` copies it as it is.
set_target_properties(lidarbench PROPERTIES BUILD_WITH_INSTALL_RPATH ON
  INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS lidarbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS lb_plugin_sdk EXPORT lidarbenchTargets)
install(FILES core/include/lb/core/types.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lb/core)
install(FILES detectors/include/lb/detectors/detector.hpp detectors/include/lb/detectors/plugin.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lb/detectors)
set(lb_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/lidarbench)
install(EXPORT lidarbenchTargets NAMESPACE lidarbench:: DESTINATION ${lb_cmake_dir})
file(STRINGS detectors/include/lb/detectors/plugin.hpp lb_abi_line
  REGEX "^#define LB_PLUGIN_ABI_VERSION [0-9]+")
# The number only: the line may carry a comment after it.
string(REGEX REPLACE "^#define LB_PLUGIN_ABI_VERSION ([0-9]+).*" "\\1" LB_PLUGIN_ABI_VERSION
  "${lb_abi_line}")
configure_package_config_file(cmake/lidarbenchConfig.cmake.in
  ${CMAKE_BINARY_DIR}/lidarbenchConfig.cmake INSTALL_DESTINATION ${lb_cmake_dir}
  PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/lidarbenchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/lidarbenchConfig.cmake
  ${CMAKE_BINARY_DIR}/lidarbenchConfigVersion.cmake DESTINATION ${lb_cmake_dir})

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
  add_subdirectory(examples/plugin)  # the example detector plugin, loaded by plugin_test
endif()
if(LB_FUZZ)
  add_subdirectory(fuzz)  # libFuzzer targets, docs/reliability.md
endif()
option(LB_BUILD_BENCH "Build the Google Benchmark suites under bench/" ON)
if(LB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
