# libFuzzer targets (docs/reliability.md): one executable per fuzz/<parser>_fuzz.cpp, built with
# -DLB_FUZZ=ON (clang). Targets of formats/ and sensors/ parsers link lb_formats or lb_sensors
# only (a shorter build).
set(lb_fuzz_formats_only kitti_bin_fuzz)
set(lb_fuzz_sensors_only pcap_fuzz ros2_objects_fuzz)
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(name IN_LIST lb_fuzz_formats_only)
    target_link_libraries(${name} PRIVATE lb_formats lb_warnings)
  elseif(name IN_LIST lb_fuzz_sensors_only)
    target_link_libraries(${name} PRIVATE lb_sensors lb_warnings)
  else()
    target_link_libraries(${name} PRIVATE lb_sweeps lb_replay lb_offline_eval lb_warnings)
  endif()
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
