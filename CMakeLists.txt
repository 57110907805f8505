cmake_minimum_required(VERSION 3.20)
project(clshade VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(CLSHADE_BUILD_TESTS "Build the Catch2 test suite" ON)

find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
# OpenImageIO through pkg-config: Debian 12's CMake config for it names OpenCV's
# include directory, which is absent unless libopencv-dev is installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(assimp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

# Kernels: kernels/clshade.cl with its includes expanded, embedded as a C++ string.
add_executable(embed_kernels tools/embed_kernels.cpp)
file(GLOB_RECURSE CLSHADE_KERNEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/*.h)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/kernels_embedded.cpp
  COMMAND embed_kernels ${CMAKE_SOURCE_DIR}/kernels clshade.cl ${CMAKE_BINARY_DIR}/kernels_embedded.cpp
  DEPENDS embed_kernels ${CLSHADE_KERNEL_FILES}
  COMMENT "Embedding OpenCL kernels")

add_library(clshade STATIC
  host/frame.cpp
  host/pipeline.cpp
  host/cl/device.cpp
  host/cl/program.cpp
  host/scene/scene_json.cpp
  host/scene/validate.cpp
  host/scene/primitives.cpp
  host/scene/mesh_import.cpp
  host/io/image_io.cpp
  host/reference/lighting_ref.cpp
  host/reference/vertex_ref.cpp
  host/reference/setup_ref.cpp
  host/reference/raster_ref.cpp
  host/reference/shade_ref.cpp
  host/reference/reference_renderer.cpp
  ${CMAKE_BINARY_DIR}/kernels_embedded.cpp)
target_include_directories(clshade
  PUBLIC ${CMAKE_SOURCE_DIR}/include
  PRIVATE ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR}/kernels)
target_link_libraries(clshade PUBLIC OpenCL::OpenCL glm::glm
  PRIVATE PkgConfig::OIIO assimp::assimp nlohmann_json::nlohmann_json)
# The shared position path must round the same on host and device: no fma contraction.
target_compile_options(clshade PRIVATE -Wall -Wextra -ffp-contract=off)
target_compile_definitions(clshade PUBLIC CL_TARGET_OPENCL_VERSION=120)

add_executable(clshade_cli host/cli/main.cpp)
set_target_properties(clshade_cli PROPERTIES OUTPUT_NAME clshade)
target_link_libraries(clshade_cli PRIVATE clshade CLI11::CLI11)

if(CLSHADE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

add_executable(clshade_minimal_example examples/minimal.cpp)
target_link_libraries(clshade_minimal_example PRIVATE clshade)

# The bench (built always, run by hand): clshade vs the reference vs Mesa llvmpipe.
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
if(OSMESA_FOUND)
  add_executable(clshade_bench bench/bench_render.cpp bench/bench_scenes.cpp bench/gl_harness.cpp)
  target_include_directories(clshade_bench PRIVATE ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR}/kernels)
  target_link_libraries(clshade_bench PRIVATE clshade PkgConfig::OSMESA)
else()
  message(STATUS "osmesa not found (apt-get install libosmesa6-dev): clshade_bench is not built")
endif()
