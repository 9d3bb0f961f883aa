# Every third-party dependency of lidarbench, found once, as imported targets.
# All are Debian 12 packages (see the ./lidarbench script for the package names).

# PCL's VTK config needs the C language and MPI's C component found first.
find_package(MPI COMPONENTS C QUIET)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io sample_consensus segmentation filters search kdtree)
# Boost.Random's ziggurat normal distribution (header only; PCL needs Boost anyway).
find_package(Boost 1.74 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc dnn videoio imgcodecs)
# oneDNN (Debian's libdnnl-dev 2.6), the FCNN's second inference backend
# (detectors/src/fcnn/onednn_adapter.cpp). Debian builds it on OpenMP (GNU libgomp), whose
# omp_set_num_threads sets its thread count, hence OpenMP too.
find_package(dnnl 2.6 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# MCAP chunk compression (sensors/src/mcap_compression.cpp): zstd and lz4 frames. Neither ships a
# CMake config in Debian 12; their pkg-config files do.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LB_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LB_LZ4 REQUIRED IMPORTED_TARGET liblz4)
add_library(lb::zstd ALIAS PkgConfig::LB_ZSTD)
add_library(lb::lz4 ALIAS PkgConfig::LB_LZ4)

# libsumo (C++ binding shipped by Debian's sumo package) has no CMake config: wrap it.
find_path(LIBSUMO_INCLUDE_DIR libsumo/Simulation.h PATHS /usr/include /usr/share/sumo/include)
find_library(LIBSUMO_LIBRARY NAMES sumocpp libsumocpp)
if(NOT LIBSUMO_INCLUDE_DIR OR NOT LIBSUMO_LIBRARY)
  message(FATAL_ERROR "libsumo not found: install Debian's 'sumo' package")
endif()
add_library(lb::libsumo UNKNOWN IMPORTED)
set_target_properties(lb::libsumo PROPERTIES
  IMPORTED_LOCATION "${LIBSUMO_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${LIBSUMO_INCLUDE_DIR}")
find_program(NETCONVERT_EXECUTABLE netconvert REQUIRED)
find_program(SUMO_EXECUTABLE sumo REQUIRED)

# PCL exports plain variables, not one imported target: wrap them once.
add_library(lb::pcl INTERFACE IMPORTED)
target_include_directories(lb::pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(lb::pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(lb::pcl INTERFACE ${PCL_DEFINITIONS})

add_library(lb::opencv INTERFACE IMPORTED)
target_include_directories(lb::opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lb::opencv INTERFACE ${OpenCV_LIBS})

add_library(lb::geographiclib INTERFACE IMPORTED)
target_include_directories(lb::geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(lb::geographiclib INTERFACE ${GeographicLib_LIBRARIES})
