# bench/: timing and cross-checks against another code. Not part of the default build or ctest;
# enable with -DGRANWAVE_BUILD_BENCH=ON. Nothing here asserts on a time.
find_package(benchmark REQUIRED)

# Google Benchmark of Engine::step (particle-steps per second).
add_executable(granwave_bench_engine bench_engine.cpp)
target_link_libraries(granwave_bench_engine PRIVATE granwave_probes granwave_sim benchmark::benchmark)

# Google Benchmark of each part of ResponseEngine::step (grain-steps per second).
add_executable(granwave_bench_response bench_response.cpp)
target_link_libraries(granwave_bench_response PRIVATE granwave_probes granwave_sim benchmark::benchmark)

# Exports a packing to LAMMPS, compares forces with LAMMPS dumps, times our engine.
add_executable(granwave_lammps_crosscheck lammps_crosscheck.cpp crosscheck_export.cpp crosscheck_compare.cpp crosscheck_time.cpp)
target_link_libraries(granwave_lammps_crosscheck PRIVATE granwave_io granwave_sim)

set_target_properties(granwave_bench_engine granwave_bench_response granwave_lammps_crosscheck PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# Google Benchmark of the static solve against other sparse solvers (CHOLMOD comes with granwave_sim
# when SuiteSparse is installed: Debian libsuitesparse-dev).
add_executable(granwave_bench_static_solve bench_static_solve.cpp)
target_link_libraries(granwave_bench_static_solve PRIVATE granwave_probes granwave_sim benchmark::benchmark)
set_target_properties(granwave_bench_static_solve PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
  target_include_directories(granwave_bench_static_solve PRIVATE ${METIS_INCLUDE_DIR})
  target_link_libraries(granwave_bench_static_solve PRIVATE ${METIS_LIBRARY})
  target_compile_definitions(granwave_bench_static_solve PRIVATE GRANWAVE_HAVE_METIS)
endif()

# Google Benchmark of one probe sample and one whole-field snapshot (beside one response step).
add_executable(granwave_bench_probes bench_probes.cpp)
target_link_libraries(granwave_bench_probes PRIVATE granwave_probes granwave_sim benchmark::benchmark)

# The feature-cost table (issue 9 item 8): the same transient with each optional piece on or off.
add_executable(granwave_feature_cost feature_cost.cpp)
target_link_libraries(granwave_feature_cost PRIVATE granwave_run)
set_target_properties(granwave_bench_probes granwave_feature_cost PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
