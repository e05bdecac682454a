# analysis/: the offline work on run files: waves and spectra (FFTW), statics, profiles and fits,
# elastic references, summary.json, report.md and analysis.h5.
file(GLOB GRANWAVE_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_analysis STATIC ${GRANWAVE_ANALYSIS_SOURCES})
target_include_directories(granwave_analysis PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granwave_analysis PUBLIC granwave_probes granwave_io PkgConfig::FFTW3 nlohmann_json::nlohmann_json)
add_dependencies(granwave_analysis granwave_version)
# The paper's values (scenes/paper/paper_values.json, the one copy) built in as a string; a change
# of the file reconfigures and so rebuilds analysis/paper_values.cpp.
set(GRANWAVE_PAPER_VALUES ${CMAKE_SOURCE_DIR}/scenes/paper/paper_values.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GRANWAVE_PAPER_VALUES})
file(READ ${GRANWAVE_PAPER_VALUES} GRANWAVE_PAPER_VALUES_TEXT)
configure_file(${CMAKE_SOURCE_DIR}/cmake/paper_values_json.h.in ${CMAKE_BINARY_DIR}/generated/paper_values_json.h @ONLY)
