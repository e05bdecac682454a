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
add_executable(granwave_lammps_crosscheck lammps_crosscheck.cpp)
target_link_libraries(granwave_lammps_crosscheck PRIVATE granwave_probes granwave_sim)

set_target_properties(granwave_bench_engine granwave_bench_response granwave_lammps_crosscheck PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# Google Benchmark of the static solve against other sparse solvers (CHOLMOD when SuiteSparse is
# installed: Debian libsuitesparse-dev).
add_executable(granwave_bench_static_solve bench_static_solve.cpp)
target_link_libraries(granwave_bench_static_solve PRIVATE granwave_probes granwave_sim benchmark::benchmark)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  target_include_directories(granwave_bench_static_solve PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(granwave_bench_static_solve PRIVATE ${CHOLMOD_LIBRARY})
  target_compile_definitions(granwave_bench_static_solve PRIVATE GRANWAVE_HAVE_CHOLMOD)
endif()
set_target_properties(granwave_bench_static_solve PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
