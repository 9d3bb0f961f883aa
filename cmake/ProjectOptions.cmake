# Compiler settings for the project's own targets (third-party headers are SYSTEM includes).
add_library(lb_warnings INTERFACE)
target_compile_options(lb_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror
  -Wno-deprecated-declarations
  # GCC 12 reports false positives inside nlohmann::json and Eigen at -O2/-O3.
  -Wno-maybe-uninitialized)
option(LB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(LB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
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
