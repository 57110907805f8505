# A project that uses clshade the way a library user would, with the same target names
# either way: an installed clshade (find_package), or, with -DCLSHADE_SOURCE_DIR=...,
# clshade's source tree as a subdirectory of this build (add_subdirectory, which is what
# FetchContent does). run.sh builds and runs both.
cmake_minimum_required(VERSION 3.20)
project(clshade_consumer LANGUAGES CXX)

if(CLSHADE_SOURCE_DIR)
  add_subdirectory(${CLSHADE_SOURCE_DIR} clshade)
  # As a subproject clshade builds its library and CLI only, and installs nothing.
  foreach(t clshade_tests _clshade clshade_bench clshade_bench_batch clshade_minimal_example)
    if(TARGET ${t})
      message(FATAL_ERROR "clshade as a subproject builds ${t} by default")
    endif()
  endforeach()
  if(CLSHADE_INSTALL)
    message(FATAL_ERROR "clshade as a subproject adds install rules by default")
  endif()
else()
  find_package(clshade REQUIRED)
  if(TARGET clshade::clshade_internal OR TARGET clshade_internal)
    message(FATAL_ERROR "clshade's package exports its internal target")
  endif()
endif()

# No CMAKE_CXX_STANDARD here: the targets ask for C++17 themselves.
set(sources consumer.cpp interop_opencl_hpp_first.cpp interop_opencl_hpp_after.cpp)
add_executable(consumer_shared ${sources})
target_link_libraries(consumer_shared PRIVATE clshade::clshade)
add_executable(consumer_static ${sources})
target_link_libraries(consumer_static PRIVATE clshade::clshade_static)
