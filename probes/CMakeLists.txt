# probes/: the online observation (coarse-graining, response stress, events, the recorder); the
# recorder writes run.h5 through io/.
file(GLOB GRANWAVE_PROBES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_probes STATIC ${GRANWAVE_PROBES_SOURCES})
target_include_directories(granwave_probes PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granwave_probes PUBLIC granwave_io granwave_sim nlohmann_json::nlohmann_json)
add_dependencies(granwave_probes granwave_version)
