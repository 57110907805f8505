find_package(Catch2 REQUIRED)
include(Catch)

add_executable(clshade_tests
  main.cpp
  test_vertex.cpp
  test_setup.cpp
  test_bin.cpp
  test_raster.cpp
  test_shade.cpp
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
  test_public_header.cpp
  test_interop.cpp
  test_kernel_args.cpp
  test_program_cache.cpp
  test_vertex_colours.cpp
  test_multisample.cpp
  test_textures.cpp
  test_texture_files.cpp)
target_include_directories(clshade_tests PRIVATE ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR}/kernels)
target_link_libraries(clshade_tests PRIVATE clshade Catch2::Catch2)
target_compile_options(clshade_tests PRIVATE -ffp-contract=off)
target_compile_definitions(clshade_tests PRIVATE
  CLSHADE_CLI="$<TARGET_FILE:clshade_cli>"
  CLSHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CLSHADE_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
add_dependencies(clshade_tests clshade_cli)

# Its own binary: it replaces the global operator new and delete to count allocations.
add_executable(clshade_handover_tests main.cpp test_frame_handover.cpp)
target_include_directories(clshade_handover_tests PRIVATE ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR}/kernels)
target_link_libraries(clshade_handover_tests PRIVATE clshade Catch2::Catch2)
target_compile_definitions(clshade_handover_tests PRIVATE
  CLSHADE_CLI="$<TARGET_FILE:clshade_cli>"
  CLSHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CLSHADE_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")

# PoCL: its CPU device only, and its kernel cache inside the build tree.
# (The sanitizer build shares build/'s cache: the kernels are the same, and PoCL's
# compiles are what makes ASan's slow unwinding slow.)
set(CLSHADE_POCL_CACHE_DIR ${CMAKE_BINARY_DIR}/pocl-cache CACHE PATH "PoCL's kernel cache for the tests")
set(CLSHADE_TEST_ENV
    "POCL_DEVICES=pthread;POCL_CACHE_DIR=${CLSHADE_POCL_CACHE_DIR};CLSHADE_CACHE_DIR=${CMAKE_BINARY_DIR}/clshade-cache;CLSHADE_DEVICE=")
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

# The installed package works for a consumer (CMake package, static and shared, and
# pkg-config). Installs into the build tree only.
add_test(NAME installed_package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/consumer-test)
set_tests_properties(installed_package_consumer PROPERTIES ENVIRONMENT "${CLSHADE_TEST_ENV}" TIMEOUT 600)

# The C++ example that chains the caller's kernels and renders by events runs whole.
add_test(NAME interop_example COMMAND clshade_interop_example 6 ${CMAKE_BINARY_DIR}/interop_events.png)
set_tests_properties(interop_example PROPERTIES ENVIRONMENT "${CLSHADE_TEST_ENV}" PASS_REGULAR_EXPRESSION
  "rendered 6 steps on .*interop_events.png")

# The Python module, with pytest; its type stub against the module (mypy's stubtest), and
# the examples under mypy --strict.
if(TARGET _clshade)
  add_test(NAME python_module COMMAND ${Python3_EXECUTABLE} -m pytest -q ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "${CLSHADE_TEST_ENV};PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  add_test(NAME python_types COMMAND bash -c
    "${Python3_EXECUTABLE} -m mypy.stubtest clshade._clshade --allowlist ${CMAKE_SOURCE_DIR}/python/stubtest-allowlist.txt && ${Python3_EXECUTABLE} -m mypy --strict ${CMAKE_SOURCE_DIR}/examples/*.py")
  set_tests_properties(python_types PROPERTIES ENVIRONMENT
    "${CLSHADE_TEST_ENV};PYTHONPATH=${CMAKE_BINARY_DIR}/python;MYPYPATH=${CMAKE_BINARY_DIR}/python")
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
