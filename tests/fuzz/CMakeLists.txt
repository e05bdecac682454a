# libFuzzer harnesses of the input readers (configure a separate build with clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DGRANWAVE_FUZZ=ON
#   cmake --build build-fuzz --target fuzz
# ). Each harness reads one kind of file; its seed corpus is corpus/<harness>/.
set(GRANWAVE_FUZZ_HARNESSES fuzz_scene fuzz_csv fuzz_packing_h5 fuzz_run_h5)
# The scene harness needs only the parser, not the whole CLI library.
add_executable(fuzz_scene fuzz_scene.cpp ${CMAKE_SOURCE_DIR}/run/scene.cpp)
target_include_directories(fuzz_scene PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(fuzz_scene PRIVATE tomlplusplus::tomlplusplus)
add_executable(fuzz_csv fuzz_csv.cpp)
target_link_libraries(fuzz_csv PRIVATE granwave_io)
add_executable(fuzz_packing_h5 fuzz_packing_h5.cpp)
target_link_libraries(fuzz_packing_h5 PRIVATE granwave_render)
add_executable(fuzz_run_h5 fuzz_run_h5.cpp)
target_link_libraries(fuzz_run_h5 PRIVATE granwave_render granwave_analysis)
add_custom_target(fuzz DEPENDS ${GRANWAVE_FUZZ_HARNESSES})

# Smoke: each harness for GRANWAVE_FUZZ_SECONDS over its corpus (`ctest -L fuzz`). New inputs go
# to a scratch folder in the build tree, so the checked-in corpus is only read.
set(GRANWAVE_FUZZ_SECONDS 15 CACHE STRING "seconds of each fuzz smoke test")
foreach(h ${GRANWAVE_FUZZ_HARNESSES})
  target_link_options(${h} PRIVATE -fsanitize=fuzzer)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${h})
  file(MAKE_DIRECTORY ${scratch})
  set(extra)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${h}.dict)
    list(APPEND extra -dict=${CMAKE_CURRENT_SOURCE_DIR}/${h}.dict)
  endif()
  # HDF5 mallocs lengths read from damaged metadata (a failed malloc is its error path) and leaks
  # in its own error paths (README.md): neither is granwave's to fix.
  set(asan allocator_may_return_null=1)
  if(h MATCHES "_h5$")
    set(asan ${asan}:detect_leaks=0)
  endif()
  add_test(NAME ${h}_smoke
    COMMAND ${h} -max_total_time=${GRANWAVE_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 ${extra}
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${h}- ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
  set_tests_properties(${h}_smoke PROPERTIES LABELS fuzz TIMEOUT 120 ENVIRONMENT "ASAN_OPTIONS=${asan}")
endforeach()
