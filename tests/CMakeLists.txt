include(GoogleTest)
set(lb_test_defs
  LB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  LB_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
  LB_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  LB_TEST_CXX_COMPILER="${CMAKE_CXX_COMPILER}")

# lb_add_test(NAME LIBS...): the module tests, one executable per tests/NAME.cpp, linked with
# the library it tests (and lb_testing's synthetic scenes where it uses them) and nothing else:
# a module's test that compiles only against the whole stack is a layering error.
function(lb_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main lb_warnings)
  target_compile_definitions(${name} PRIVATE ${lb_test_defs})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LB_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

lb_add_test(assertions_test lb_ci)
lb_add_test(behaviour_test lb_scenarios)
lb_add_test(bench_report_test lb_bench)
lb_add_test(child_process_test lb_core)
lb_add_test(cloud_io_test lb_formats)
lb_add_test(core_test lb_core)
lb_add_test(dataset_test lb_runner lb::opencv)  # + the camera images read back
lb_add_test(detector_params_test lb_detectors)
lb_add_test(detector_validate_test lb_scenarios)
lb_add_test(fcnn_cluster_test lb_detectors)
lb_add_test(fcnn_mirror_test lb_detectors)
lb_add_test(fcnn_onednn_test lb_detectors)
lb_add_test(fcnn_onnx_equivalence_test lb_dataset)
lb_add_test(fcnn_test lb_detectors)
lb_add_test(formats_test lb_formats)
lb_add_test(geometric_emulator_test lb_detectors lb_testing)
lb_add_test(geometric_golden_test lb_detectors lb_testing)
lb_add_test(geometric_test lb_detectors lb_testing)
lb_add_test(gnss_test lb_scenarios)
lb_add_test(ground_truth_test lb_eval)
lb_add_test(kitti_test lb_formats)
lb_add_test(lidar_drops_test lb_sweeps lb_testing)
lb_add_test(lidar_faults_test lb_scenarios lb_testing)
lb_add_test(lidar_fidelity_test lb_eval lb_testing)
lb_add_test(lidar_paths_test lb_testing)
lb_add_test(lidar_returns_test lb_testing)
lb_add_test(lidar_test lb_scenarios lb_testing)
lb_add_test(lidar_weather_test lb_sweeps lb_testing)
lb_add_test(lshape_test lb_detectors lb_testing)
lb_add_test(mcap_export_test lb_replay lb_offline_eval)
lb_add_test(mcap_test lb_sensors)
lb_add_test(metrics_test lb_eval)
lb_add_test(nmea_test lb_formats)
lb_add_test(offline_eval_objects_test lb_offline_eval)
lb_add_test(offline_eval_test lb_offline_eval)
lb_add_test(paper_findings_test lb_report)
lb_add_test(pcap_test lb_formats)
lb_add_test(pcl_adapter_test lb_detectors lb::pcl)  # + PCL's own RANSAC beside the adapter's
lb_add_test(point_stats_test lb_replay)
lb_add_test(ray_scene_test lb_sim)
lb_add_test(report_test lb_report)
lb_add_test(roi_filter_test lb_detectors lb_testing)
lb_add_test(ros2_msgs_test lb_sensors)
lb_add_test(ros2_objects_test lb_sensors)
lb_add_test(scenario_test lb_scenarios)
lb_add_test(streaming_outputs_test lb_eval)
lb_add_test(sumo_net_test lb_scenarios lb::libsumo)  # + libsumo called directly
lb_add_test(sweep_costs_test lb_sweeps)
lb_add_test(track_test lb_scenarios)
lb_add_test(tracker_test lb_detectors lb_testing)
lb_add_test(tracking_test lb_eval)
lb_add_test(traffic_test lb_runner)
lb_add_test(vlp16_pcap_test lb_sensors)
lb_add_test(world_families_test lb_scenarios)
lb_add_test(world_test lb_scenarios)

# The end-to-end tests (tests/e2e/: the CLI, bad and hostile input, validation, robustness,
# sweeps, replay, the shipped models, Slurm, Kubernetes, the report in a browser, interrupted
# runs, plugins, the workflows' commands) in one executable that runs the built binary. The
# binary is a ctest fixture: `e2e.lidarbench_binary` runs it first, and a missing or broken
# binary fails that test and every end-to-end test, instead of each skipping.
file(GLOB e2e_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*_test.cpp)
add_executable(e2e_test ${e2e_srcs})
target_link_libraries(e2e_test PRIVATE lb_sweeps lb_replay lb_ci lb_offline_eval lb_testing GTest::gtest_main
  lb_warnings)
# The browser test reads Chromium's screenshot and the figures with OpenCV; the robustness test
# calls libsumo and logs through spdlog itself.
target_link_libraries(e2e_test PRIVATE lb::opencv lb::libsumo spdlog::spdlog)
target_compile_definitions(e2e_test PRIVATE ${lb_test_defs})
add_dependencies(e2e_test lidarbench)
add_test(NAME e2e.lidarbench_binary COMMAND lidarbench --help)
set_tests_properties(e2e.lidarbench_binary PROPERTIES FIXTURES_SETUP lidarbench_binary)
gtest_discover_tests(e2e_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "LB_SOURCE_DIR=${CMAKE_SOURCE_DIR}" FIXTURES_REQUIRED lidarbench_binary)
