# The example detector plugin, a bad-ABI fixture for tests/e2e/plugin_test.cpp and a faulty one
# (throws / crashes on chosen frames) for tests/e2e/robustness_test.cpp.
# Added from the top-level CMakeLists.txt after add_subdirectory(tests):
#   add_subdirectory(examples/plugin)
# A plugin uses only lidarbench's headers (lb_plugin_sdk: never its static libraries), and Eigen
# for types.hpp. examples/plugin/sdk/ builds the example out of tree against the installed SDK.
set(lb_plugin_dir ${CMAKE_CURRENT_LIST_DIR})
function(lb_add_plugin name src)
  add_library(${name} MODULE ${lb_plugin_dir}/${src})
  target_link_libraries(${name} PRIVATE lb_plugin_sdk lb_warnings)
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
endfunction()

lb_add_plugin(lb_example_plugin height_grid_detector.cpp)
lb_add_plugin(lb_bad_abi_plugin bad_abi_plugin.cpp)
lb_add_plugin(lb_faulty_plugin faulty_plugin.cpp)

# The end-to-end tests load them by path: tests/e2e/plugin_test.cpp the example and the bad-ABI
# fixture, tests/e2e/robustness_test.cpp the throwing / crashing one.
if(TARGET e2e_test)
  add_dependencies(e2e_test lb_example_plugin lb_bad_abi_plugin lb_faulty_plugin)
  target_compile_definitions(e2e_test PRIVATE
    LB_EXAMPLE_PLUGIN="$<TARGET_FILE:lb_example_plugin>"
    LB_BAD_ABI_PLUGIN="$<TARGET_FILE:lb_bad_abi_plugin>"
    LB_FAULTY_PLUGIN="$<TARGET_FILE:lb_faulty_plugin>")
endif()
