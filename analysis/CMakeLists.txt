# analysis/: the offline work on run files: waves and spectra (FFTW), statics, profiles and fits,
# elastic references, summary.json, report.md and analysis.h5.
file(GLOB GRANWAVE_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_analysis STATIC ${GRANWAVE_ANALYSIS_SOURCES})
target_include_directories(granwave_analysis PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granwave_analysis PUBLIC granwave_probes granwave_io PkgConfig::FFTW3 nlohmann_json::nlohmann_json)
add_dependencies(granwave_analysis granwave_version)
