file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lb_runner lb_testing benchmark::benchmark lb_warnings)
endforeach()
# The geometric benchmark's baseline is PCL's own pipeline.
target_link_libraries(geometric_bench PRIVATE lb::pcl)
