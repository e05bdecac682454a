# io/: the file formats, one owner per format: the HDF5 layer (the only code that includes
# <hdf5.h>); the one writer and the one reader of each of granwave's files (packing.h5 and CSV
# packings, run.h5 with its /resume state, analysis.h5, trade.h5, elastic.h5, modes.h5); and what other
# tools open (LAMMPS data, dump and input; extended XYZ; CSV; XDMF).
file(GLOB GRANWAVE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_io STATIC ${GRANWAVE_IO_SOURCES})
target_include_directories(granwave_io PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_INCLUDE_DIRS}
  ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granwave_io PUBLIC granwave_sim ${HDF5_C_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
add_dependencies(granwave_io granwave_version)
