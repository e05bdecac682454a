# probes/: the online observation (coarse-graining, response stress, events, the recorder); the
# recorder writes run.h5 through io/.
file(GLOB GRANWAVE_PROBES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# A placeholder source keeps the library valid while the folder has no .cpp of its own.
if(NOT GRANWAVE_PROBES_SOURCES)
  set(GRANWAVE_PROBES_SOURCES ${CMAKE_SOURCE_DIR}/cli/empty.cpp)
endif()
add_library(granwave_probes STATIC ${GRANWAVE_PROBES_SOURCES})
target_include_directories(granwave_probes PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granwave_probes PUBLIC granwave_io granwave_sim)
add_dependencies(granwave_probes granwave_version)
