# probes/: the online observation (coarse-graining, response stress, events, the recorder) and the
# files (HDF5).
file(GLOB GRANWAVE_PROBES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# A placeholder source keeps the library valid while the folder has no .cpp of its own.
if(NOT GRANWAVE_PROBES_SOURCES)
  set(GRANWAVE_PROBES_SOURCES ${CMAKE_SOURCE_DIR}/cli/empty.cpp)
endif()
add_library(granwave_probes STATIC ${GRANWAVE_PROBES_SOURCES})
target_include_directories(granwave_probes PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_INCLUDE_DIRS}
  ${CMAKE_BINARY_DIR}/generated)
# The recorder writes run.h5 through io/run_file (io builds on probes/h5 until those move to io/:
# a cycle of static libraries, which CMake links by repeating them).
target_link_libraries(granwave_probes PUBLIC granwave_sim granwave_io ${HDF5_C_LIBRARIES})
add_dependencies(granwave_probes granwave_version)
