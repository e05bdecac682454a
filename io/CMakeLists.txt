# io/: the file formats other tools open (LAMMPS data, dump and input; extended XYZ; CSV; XDMF).
# Issue 10 §1 moves every granwave file format here; today it builds on probes/h5 and
# probes/packing_io for packing.h5 and run.h5.
file(GLOB GRANWAVE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_io STATIC ${GRANWAVE_IO_SOURCES})
target_include_directories(granwave_io PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granwave_io PUBLIC granwave_probes granwave_sim)
add_dependencies(granwave_io granwave_version)
