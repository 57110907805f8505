find_package(Catch2 REQUIRED)
include(Catch)

add_executable(clshade_tests
  main.cpp
  test_vertex.cpp
  test_setup.cpp
  test_setup_clipping.cpp
  test_bin.cpp
  test_raster_coverage.cpp
  test_raster_multisample.cpp
  test_raster_determinism.cpp
  test_shade.cpp
  test_pbr.cpp
  test_pbr_files.cpp
  test_asset_root.cpp
  test_end_to_end.cpp
  test_scene.cpp
  test_render_async.cpp
  test_compare.cpp
  test_no_device.cpp
  test_batch.cpp
  test_batch_cli.cpp
  test_bad_input.cpp
  test_output_files.cpp
  test_hostile_input.cpp
  test_framing.cpp
  test_model_files.cpp
  test_public_header.cpp
  test_interop_events.cpp
  test_interop_geometry.cpp
  test_kernel_args.cpp
  test_program_cache.cpp
  test_vertex_colours.cpp
  test_multisample.cpp
  test_textures_filtering.cpp
  test_textures_shading.cpp
  test_textures_upload.cpp
  test_texture_files.cpp
  test_texture_decode.cpp)
target_link_libraries(clshade_tests PRIVATE clshade_internal Catch2::Catch2)
target_compile_options(clshade_tests PRIVATE -ffp-contract=off)
target_compile_definitions(clshade_tests PRIVATE
  CLSHADE_CLI="$<TARGET_FILE:clshade_cli>"
  CLSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CLSHADE_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(clshade_tests clshade_cli)

# Its own binary: it replaces the global operator new and delete to count allocations.
add_executable(clshade_handover_tests main.cpp test_frame_handover.cpp)
target_link_libraries(clshade_handover_tests PRIVATE clshade_internal Catch2::Catch2)
target_compile_definitions(clshade_handover_tests PRIVATE
  CLSHADE_CLI="$<TARGET_FILE:clshade_cli>"
  CLSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CLSHADE_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")

# PoCL: its CPU device only, and its kernel cache inside the build tree.
# (The sanitizer build shares build/'s cache: the kernels are the same, and PoCL's
# compiles are what makes ASan's slow unwinding slow.)
set(CLSHADE_POCL_CACHE_DIR ${PROJECT_BINARY_DIR}/pocl-cache CACHE PATH "PoCL's kernel cache for the tests")
set(CLSHADE_TEST_ENV
    "POCL_DEVICES=pthread;POCL_CACHE_DIR=${CLSHADE_POCL_CACHE_DIR};CLSHADE_CACHE_DIR=${PROJECT_BINARY_DIR}/clshade-cache;CLSHADE_DEVICE=")
# --warn NoTests: a test name CTest cannot pass through to Catch (a ';' splits it) fails
# instead of passing with nothing run.
catch_discover_tests(clshade_tests EXTRA_ARGS --warn NoTests)
catch_discover_tests(clshade_handover_tests EXTRA_ARGS --warn NoTests)
# The environment, set on the discovered tests by a file CTest reads after Catch's list:
# catch_discover_tests(PROPERTIES ENVIRONMENT ...) would split the list and set only its
# first entry.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/clshade_tests_env.cmake
  "set_tests_properties(\${clshade_tests_TESTS} \${clshade_handover_tests_TESTS} PROPERTIES ENVIRONMENT \"${CLSHADE_TEST_ENV}\")\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/clshade_tests_env.cmake)

# A library user's project (tests/consumer/), built with this build's compiler: against
# the installed package (CMake package, static and shared, and pkg-config; installs into
# the build tree only), and with clshade's source tree as its subdirectory (which
# compiles the library again, at the consumer's default build type, without
# optimisation).
set(CLSHADE_CONSUMER_ENV "${CLSHADE_TEST_ENV};CXX=${CMAKE_CXX_COMPILER}")
if(CLSHADE_INSTALL)
  add_test(NAME installed_package_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh install ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/consumer-test)
  set_tests_properties(installed_package_consumer PROPERTIES ENVIRONMENT "${CLSHADE_CONSUMER_ENV}" TIMEOUT 600)
endif()
add_test(NAME subdirectory_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh subdirectory ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/consumer-subdirectory)
set_tests_properties(subdirectory_consumer PROPERTIES ENVIRONMENT "${CLSHADE_CONSUMER_ENV}" TIMEOUT 900)

# The C++ example that chains the caller's kernels and renders by events runs whole.
if(CLSHADE_BUILD_EXAMPLES)
  add_test(NAME interop_example COMMAND clshade_interop_example 6 ${PROJECT_BINARY_DIR}/interop_events.png)
  set_tests_properties(interop_example PROPERTIES ENVIRONMENT "${CLSHADE_TEST_ENV}" PASS_REGULAR_EXPRESSION
    "rendered 6 steps on .*interop_events.png")
endif()

# The Python module, with pytest; its type stub against the module (mypy's stubtest), and
# the examples under mypy --strict.
if(TARGET _clshade)
  add_test(NAME python_module COMMAND ${Python3_EXECUTABLE} -m pytest -q ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "${CLSHADE_TEST_ENV};PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  add_test(NAME python_types COMMAND bash -c
    "${Python3_EXECUTABLE} -m mypy.stubtest clshade._clshade --allowlist ${PROJECT_SOURCE_DIR}/python/stubtest-allowlist.txt && ${Python3_EXECUTABLE} -m mypy --strict ${PROJECT_SOURCE_DIR}/examples/*.py")
  set_tests_properties(python_types PROPERTIES ENVIRONMENT
    "${CLSHADE_TEST_ENV};PYTHONPATH=${PROJECT_BINARY_DIR}/python;MYPYPATH=${PROJECT_BINARY_DIR}/python")
endif()

# The mutation list's anchoring rules (tests/mutate/anchor.py), and that every entry of
# tests/mutate/mutations.txt still finds its one place in this tree (a second; when it
# fails, tests/mutate/run.py --check says which entries are stale and where they went).
if(NOT Python3_Interpreter_FOUND)
  find_package(Python3 COMPONENTS Interpreter)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME mutate_anchor COMMAND ${Python3_EXECUTABLE} -m unittest test_anchor
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/mutate)
  set_tests_properties(mutate_anchor PROPERTIES ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
endif()
