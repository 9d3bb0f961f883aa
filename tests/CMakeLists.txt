include(GoogleTest)
# One executable per tests/<module>_test.cpp; each links the whole stack.
file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${test_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lb_sweeps lb_replay lb_ci lb_offline_eval lb_bench lb_testing GTest::gtest_main lb_warnings)
  target_compile_definitions(${name} PRIVATE
    LB_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    LB_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    LB_TEST_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LB_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
# The browser test reads Chromium's screenshot and the figures with OpenCV.
target_link_libraries(report_browser_test PRIVATE lb::opencv)
# The PCL adapter's test runs PCL's own RANSAC beside the adapter's.
target_link_libraries(pcl_adapter_test PRIVATE lb::pcl)
# The dataset test reads the camera images back; the SUMO tests call libsumo themselves.
target_link_libraries(dataset_test PRIVATE lb::opencv)
target_link_libraries(robustness_test PRIVATE lb::libsumo)
target_link_libraries(sumo_net_test PRIVATE lb::libsumo)
