# run/: a scene (the TOML of every stage and its key table), the run loop with its triggers and
# observers, and the pipeline's stages as library functions, above the modules they drive; cli/
# parses flags and shows their work.
file(GLOB GRANWAVE_RUN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_run STATIC ${GRANWAVE_RUN_SOURCES})
target_include_directories(granwave_run PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granwave_run PUBLIC granwave_render granwave_analysis granwave_io granwave_probes granwave_sim
  tomlplusplus::tomlplusplus)
add_dependencies(granwave_run granwave_version)
