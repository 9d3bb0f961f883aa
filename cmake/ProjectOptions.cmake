# Compiler settings for the project's own targets (third-party headers are SYSTEM includes).
add_library(lb_warnings INTERFACE)
target_compile_options(lb_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror
  -Wno-deprecated-declarations
  # GCC 12 reports false positives inside nlohmann::json and Eigen at -O2/-O3 (clang has no
  # such warning).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
# Sanitizers (docs/reliability.md): every target of the build, the tests included. UBSan does
# not recover, so the first finding aborts the process and ctest reports the test as failed.
option(LB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(LB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# libFuzzer (clang only): the libraries get coverage instrumentation (fuzzer-no-link) plus
# ASan/UBSan; fuzz/ links each target with -fsanitize=fuzzer, which supplies main().
option(LB_FUZZ "Build the libFuzzer targets under fuzz/ (needs clang)" OFF)
if(LB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LB_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # clang's warning set differs from GCC's; the GCC build stays the -Werror gate.
  target_compile_options(lb_warnings INTERFACE -Wno-error)
endif()

# lb_add_library(NAME DIR DEPS...): one static library per top-level folder; sources are the
# folder's src/*.cpp, public headers under DIR/include/lb/<folder>/.
function(lb_add_library name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/src/*.cpp)
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/${dir}/include)
  target_link_libraries(${name} PUBLIC ${ARGN} PRIVATE lb_warnings)
  target_compile_features(${name} PUBLIC cxx_std_17)
endfunction()
