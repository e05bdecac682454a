# Test folders mirror the source folders: one GoogleTest executable per module.
find_package(GTest REQUIRED)
include(GoogleTest)
# The synthetic run.h5 of the analysis tests, shared with the CLI tests.
add_library(granwave_test_synthetic_run STATIC analysis/synthetic_run.cpp)
target_link_libraries(granwave_test_synthetic_run PUBLIC granwave_analysis)
# Inputs shared by the test processes (tests/shared_folder.h: prepared packings, runs, ensembles)
# live in the build tree; this fixture test empties the folder at the start of every ctest run
# (also of `ctest -R <one test>`), so each of them is made once per run, by the first test that
# asks, with the binaries of that run.
set(shared_test_data ${CMAKE_CURRENT_BINARY_DIR}/shared_test_data)
add_test(NAME shared_test_data COMMAND ${CMAKE_COMMAND} -E rm -rf ${shared_test_data})
set_tests_properties(shared_test_data PROPERTIES FIXTURES_SETUP shared_test_data)
foreach(module sim probes io analysis render run studies cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/test_*.cpp)
  if(sources)
    add_executable(test_${module} ${sources})
    target_link_libraries(test_${module} PRIVATE granwave_cli granwave_test_synthetic_run GTest::gtest_main)
    target_compile_definitions(test_${module} PRIVATE
      GRANWAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GRANWAVE_BINARY="$<TARGET_FILE:granwave>"
      GRANWAVE_TEST_SHARED_DIR="${shared_test_data}")
    add_dependencies(test_${module} granwave)
    # ctest runs two test processes at once on 2 cores: one thread each. (The no-spinning waits,
    # OMP_WAIT_POLICY=PASSIVE, come from scripts/test.sh's environment: gtest_discover_tests
    # splits a second variable off ENVIRONMENT into a property of its own.)
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED shared_test_data
                 ENVIRONMENT OMP_NUM_THREADS=1)
  endif()
endforeach()
# The closed form test_crystal_dispersion measures the crystal against.
target_sources(test_sim PRIVATE sim/crystal_dispersion.cpp)

# The same pictures through both GL backends (render/gl), where both are available: test_render
# compares them (RenderBackends.*). One program per backend: both define the gl* symbols.
if(TARGET granwave_render_osmesa AND TARGET granwave_render_egl AND TARGET test_render)
  foreach(backend osmesa egl)
    add_executable(render_sample_${backend} render/backend_sample.cpp)
    target_link_libraries(render_sample_${backend} PRIVATE granwave_render_core granwave_render_${backend})
    add_dependencies(test_render render_sample_${backend})
  endforeach()
  target_compile_definitions(test_render PRIVATE
    GRANWAVE_RENDER_SAMPLE_OSMESA="$<TARGET_FILE:render_sample_osmesa>"
    GRANWAVE_RENDER_SAMPLE_EGL="$<TARGET_FILE:render_sample_egl>")
endif()

add_subdirectory(docs)

if(GRANWAVE_FUZZ)
  add_subdirectory(fuzz)
endif()
