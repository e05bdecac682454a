# studies/: the paper's study (`granwave paper`): its plan, the cells and ensembles it runs as
# processes of this binary, the numbers gathered from their files, the findings and the report;
# above run/ and analysis/, below cli/ (which parses the flags and prints).
file(GLOB GRANWAVE_STUDIES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_studies STATIC ${GRANWAVE_STUDIES_SOURCES})
target_include_directories(granwave_studies PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granwave_studies PUBLIC granwave_run granwave_analysis granwave_io granwave_sim granwave_core)
add_dependencies(granwave_studies granwave_version)
