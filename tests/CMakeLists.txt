# Test folders mirror the source folders: one GoogleTest executable per module.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(module sim probes analysis render cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(sources)
    add_executable(test_${module} ${sources})
    target_link_libraries(test_${module} PRIVATE granwave_cli GTest::gtest_main)
    target_compile_definitions(test_${module} PRIVATE
      GRANWAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GRANWAVE_BINARY="$<TARGET_FILE:granwave>")
    add_dependencies(test_${module} granwave)
    # ctest runs two test processes at once on 2 cores: one thread each, and no spinning waits.
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
  endif()
endforeach()

if(GRANWAVE_FUZZ)
  add_subdirectory(fuzz)
endif()
