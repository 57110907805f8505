cmake_minimum_required(VERSION 3.20)
project(clshade VERSION 0.1.0 LANGUAGES CXX)

# clshade on its own, or inside another project (add_subdirectory, FetchContent): there
# it builds the library and the CLI only, and adds no install rules, unless the options
# below say otherwise. Every path here is clshade's own (PROJECT_/CMAKE_CURRENT_), never
# the enclosing project's CMAKE_SOURCE_DIR/CMAKE_BINARY_DIR. (PROJECT_IS_TOP_LEVEL needs
# CMake 3.21.)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CLSHADE_TOP_LEVEL ON)
else()
  set(CLSHADE_TOP_LEVEL OFF)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(CLSHADE_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(CLSHADE_BUILD_TESTS "Build the Catch2 test suite" ${CLSHADE_TOP_LEVEL})
option(CLSHADE_BUILD_BENCH "Build the bench (bench/; the sanitizer build leaves it out)" ${CLSHADE_TOP_LEVEL})
option(CLSHADE_BUILD_PYTHON "Build the Python module" ${CLSHADE_TOP_LEVEL})
option(CLSHADE_BUILD_EXAMPLES "Build the C++ examples (examples/*.cpp)" ${CLSHADE_TOP_LEVEL})
option(CLSHADE_INSTALL "Install rules: headers, both libraries, the CLI, CMake package, pkg-config file"
       ${CLSHADE_TOP_LEVEL})

# Fuzzing (tests/fuzz, tests/fuzz/run.sh): the libFuzzer harnesses, with all of clshade
# instrumented for libFuzzer and built with ASan + UBSan. Needs clang.
option(CLSHADE_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only)" OFF)
if(CLSHADE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CLSHADE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
# OpenImageIO through pkg-config: Debian 12's CMake config for it names OpenCV's
# include directory, which is absent unless libopencv-dev is installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(PNG REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

# Kernels: kernels/clshade.cl with its includes expanded, embedded as a C++ string.
add_executable(clshade_embed_kernels tools/embed_kernels.cpp)
file(GLOB_RECURSE CLSHADE_KERNEL_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/kernels/*.cl ${PROJECT_SOURCE_DIR}/kernels/*.h)
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/kernels_embedded.cpp
  COMMAND clshade_embed_kernels ${PROJECT_SOURCE_DIR}/kernels clshade.cl ${PROJECT_BINARY_DIR}/kernels_embedded.cpp
  DEPENDS clshade_embed_kernels ${CLSHADE_KERNEL_FILES}
  COMMENT "Embedding OpenCL kernels")

# The library, compiled once (position-independent) into a static and a shared copy.
add_library(clshade_objects OBJECT
  host/scene_buffers.cpp
  host/pipeline.cpp
  host/render/async_batches.cpp
  host/render/chained_batches.cpp
  host/render/cl_renderer.cpp
  host/render/interop.cpp
  host/render/program_variants.cpp
  host/render/read_back.cpp
  host/render/uploaded_scene.cpp
  host/render/view_drawer.cpp
  host/render/warmup.cpp
  host/cl/device.cpp
  host/cl/program.cpp
  host/cl/program_cache.cpp
  host/cl/kernel.cpp
  host/stages/view_arrays.cpp
  host/stages/vertex_stage.cpp
  host/stages/setup_stage.cpp
  host/stages/bin_stage.cpp
  host/stages/raster_stage.cpp
  host/stages/shade_stage.cpp
  host/scene/json_file.cpp
  host/scene/scene_json.cpp
  host/scene/scene_objects.cpp
  host/scene/validate.cpp
  host/scene/primitives.cpp
  host/scene/mesh_import.cpp
  host/scene/assimp_import.cpp
  host/scene/framing.cpp
  host/scene/gltf_extensions.cpp
  host/scene/texture.cpp
  host/scene/texture_decode.cpp
  host/scene/texture_child.cpp
  host/io/image_io.cpp
  host/io/child_process.cpp
  host/io/read_formats.cpp
  host/io/image_codec.cpp
  host/io/atomic_write.cpp
  host/reference/lighting_ref.cpp
  host/reference/pbr_ref.cpp
  host/reference/vertex_ref.cpp
  host/reference/setup_ref.cpp
  host/reference/raster_ref.cpp
  host/reference/shade_ref.cpp
  host/reference/texture_ref.cpp
  host/reference/reference_renderer.cpp
  host/batch/batch.cpp
  host/targets.cpp
  host/version.cpp
  ${PROJECT_BINARY_DIR}/kernels_embedded.cpp)
set_target_properties(clshade_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(clshade_objects PRIVATE
  ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR}/kernels)
target_link_libraries(clshade_objects PRIVATE OpenCL::OpenCL glm::glm PNG::PNG assimp::assimp nlohmann_json::nlohmann_json)
# The shared position path must round the same on host and device: no fma contraction.
target_compile_options(clshade_objects PRIVATE -Wall -Wextra -ffp-contract=off)
# The OpenCL API the library is written against: its own business, not its users' (a
# user's <CL/opencl.hpp> picks its own version; include/clshade/interop.hpp copes).
target_compile_definitions(clshade_objects PRIVATE CL_TARGET_OPENCL_VERSION=120)
set_source_files_properties(host/version.cpp PROPERTIES COMPILE_DEFINITIONS CLSHADE_VERSION="${PROJECT_VERSION}")

include(GNUInstallDirs)
# OpenImageIO in a module of its own, loaded on first use (host/io/oiio_module.hpp):
# beside the library (or the executable) that uses it, else where it is installed,
# else in this build tree.
add_library(clshade_oiio MODULE host/io/oiio_module.cpp)
target_include_directories(clshade_oiio PRIVATE ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(clshade_oiio PRIVATE PkgConfig::OIIO)
target_compile_options(clshade_oiio PRIVATE -Wall -Wextra)
set_target_properties(clshade_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
set_source_files_properties(host/io/image_codec.cpp PROPERTIES COMPILE_DEFINITIONS
  "CLSHADE_MODULE_INSTALL_DIR=\"${CMAKE_INSTALL_FULL_LIBDIR}\";CLSHADE_MODULE_BUILD_DIR=\"${PROJECT_BINARY_DIR}\"")
add_dependencies(clshade_objects clshade_oiio)
# The same names inside this build (add_subdirectory, FetchContent) as from the installed
# package (find_package(clshade)): clshade::clshade is the shared library,
# clshade::clshade_static the static one (both libclshade).
add_library(clshade_static STATIC $<TARGET_OBJECTS:clshade_objects>)
add_library(clshade_shared SHARED $<TARGET_OBJECTS:clshade_objects>)
add_library(clshade::clshade_static ALIAS clshade_static)
add_library(clshade::clshade ALIAS clshade_shared)
set_target_properties(clshade_static PROPERTIES OUTPUT_NAME clshade)
set_target_properties(clshade_shared PROPERTIES OUTPUT_NAME clshade EXPORT_NAME clshade
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
foreach(lib clshade_static clshade_shared)
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${lib} PUBLIC cxx_std_17)
  target_link_libraries(${lib} PUBLIC OpenCL::OpenCL glm::glm)
endforeach()
find_package(Threads REQUIRED)
target_link_libraries(clshade_static PRIVATE PNG::PNG assimp::assimp Threads::Threads ${CMAKE_DL_LIBS})
target_link_libraries(clshade_shared PRIVATE PNG::PNG assimp::assimp Threads::Threads ${CMAKE_DL_LIBS})

# clshade's own tests, bench and fuzz harnesses reach inside: the static library plus
# host/ and kernels/ on the include path, with the OpenCL version the library is
# compiled for. Neither exported nor installed, so the libraries' users see include/ and
# choose their own OpenCL version.
add_library(clshade_internal INTERFACE)
target_link_libraries(clshade_internal INTERFACE clshade_static)
target_include_directories(clshade_internal INTERFACE ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR}/kernels)
target_compile_definitions(clshade_internal INTERFACE CL_TARGET_OPENCL_VERSION=120)

add_executable(clshade_cli host/cli/main.cpp)
set_target_properties(clshade_cli PROPERTIES OUTPUT_NAME clshade)
target_link_libraries(clshade_cli PRIVATE clshade_static CLI11::CLI11)

# The Python module, for a python3 that has pybind11 and numpy: -DPython3_EXECUTABLE=...
# (FindPython3's own hint) says which; by default it is the first python3 on PATH that
# imports both, kept in the cache: Debian's /usr/bin/python3 with python3-pybind11 and
# python3-numpy even where a python3 without them (pyenv's, say) comes first on PATH.
# None: FindPython3's own choice. pybind11's CMake package is that python's
# (`python3 -m pybind11 --cmakedir`) unless pybind11_DIR says otherwise. pip's build
# (SKBUILD) is for the python that runs it.
if(CLSHADE_BUILD_PYTHON)
  if(NOT SKBUILD AND NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED Python3_ROOT_DIR)
    string(REPLACE ":" ";" clshade_path "$ENV{PATH}")
    foreach(dir IN LISTS clshade_path)
      if(EXISTS "${dir}/python3" AND NOT IS_DIRECTORY "${dir}/python3")
        execute_process(COMMAND "${dir}/python3" -c "import pybind11, numpy"
                        RESULT_VARIABLE clshade_rc OUTPUT_QUIET ERROR_QUIET)
        if(clshade_rc EQUAL 0)
          set(Python3_EXECUTABLE "${dir}/python3" CACHE FILEPATH
              "The python3 the module is built for (default: the first python3 on PATH with pybind11 and numpy)")
          message(STATUS "Python module for ${Python3_EXECUTABLE}, the first python3 on PATH with pybind11 and numpy")
          break()
        endif()
      endif()
    endforeach()
  endif()
  find_package(Python3 COMPONENTS Interpreter Development)
  if(Python3_FOUND AND NOT DEFINED pybind11_DIR)
    execute_process(COMMAND "${Python3_EXECUTABLE}" -m pybind11 --cmakedir
                    OUTPUT_VARIABLE clshade_pybind11_hint OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  find_package(pybind11 CONFIG HINTS ${clshade_pybind11_hint})
  if(Python3_FOUND AND pybind11_FOUND)
    pybind11_add_module(_clshade python/clshade_py.cpp python/py_frames.cpp python/py_scene.cpp python/py_scene_types.cpp)
    target_link_libraries(_clshade PRIVATE clshade_static)
    # build/python/clshade is an importable package: the module beside __init__.py.
    set_target_properties(_clshade PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/clshade)
    # With its type stub and PEP 561 marker, so that type checkers see the API.
    foreach(f __init__.py _clshade.pyi py.typed)
      configure_file(python/clshade/${f} ${PROJECT_BINARY_DIR}/python/clshade/${f} COPYONLY)
    endforeach()
    if(SKBUILD)
      install(TARGETS _clshade clshade_oiio LIBRARY DESTINATION clshade)
      install(FILES python/clshade/__init__.py python/clshade/_clshade.pyi python/clshade/py.typed DESTINATION clshade)
    endif()
  else()
    message(STATUS "python3-dev or python3-pybind11 missing: the Python module is not built")
  endif()
endif()

if(CLSHADE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(CLSHADE_BUILD_EXAMPLES)
  add_executable(clshade_minimal_example examples/minimal.cpp)
  target_link_libraries(clshade_minimal_example PRIVATE clshade_static)
  add_executable(clshade_batch_views_example examples/batch_views.cpp)
  target_link_libraries(clshade_batch_views_example PRIVATE clshade_static)
  add_executable(clshade_interop_example examples/interop_events.cpp)
  target_link_libraries(clshade_interop_example PRIVATE clshade_static)
  add_executable(clshade_contact_sheet examples/contact_sheet.cpp)
  target_link_libraries(clshade_contact_sheet PRIVATE clshade_static)
endif()

# Installation: headers, both libraries, the CLI, a CMake package and a pkg-config file
# (pip's build of the Python module installs only the module).
if(CLSHADE_INSTALL AND NOT SKBUILD)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/clshade DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS clshade_static clshade_shared EXPORT clshadeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS clshade_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS clshade_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT clshadeTargets NAMESPACE clshade:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clshade)
configure_package_config_file(cmake/clshadeConfig.cmake.in ${PROJECT_BINARY_DIR}/clshadeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clshade)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/clshadeConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/clshadeConfig.cmake ${PROJECT_BINARY_DIR}/clshadeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clshade)
# The prefix relative to the .pc file's own folder (a multiarch libdir is two deep).
file(RELATIVE_PATH CLSHADE_PC_PREFIX_FROM_PCFILEDIR /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" CLSHADE_PC_PREFIX_FROM_PCFILEDIR "${CLSHADE_PC_PREFIX_FROM_PCFILEDIR}")
configure_file(cmake/clshade.pc.in ${PROJECT_BINARY_DIR}/clshade.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/clshade.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

# The bench (run by hand): clshade vs the reference vs Mesa llvmpipe.
if(CLSHADE_BUILD_BENCH)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    add_executable(clshade_bench bench/bench_render.cpp bench/bench_scenes.cpp bench/gl_harness.cpp)
    target_link_libraries(clshade_bench PRIVATE clshade_internal PkgConfig::OSMESA)
    add_executable(clshade_bench_batch bench/bench_batch.cpp bench/bench_scenes.cpp)
    target_link_libraries(clshade_bench_batch PRIVATE clshade_static)
    add_executable(clshade_bench_threads bench/bench_threads.cpp bench/bench_scenes.cpp)
    target_link_libraries(clshade_bench_threads PRIVATE clshade_static)
    add_executable(clshade_bench_roofline bench/bench_roofline.cpp bench/bench_scenes.cpp)
    target_link_libraries(clshade_bench_roofline PRIVATE clshade_internal)
  else()
    message(STATUS "osmesa not found (apt-get install libosmesa6-dev): clshade_bench is not built")
  endif()
endif()
