# core/: what every module shares: the error kinds and their exit codes, the warning, the
# cooperative interrupt, the process's command line. Depends on nothing of granwave.
file(GLOB GRANWAVE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_core STATIC ${GRANWAVE_CORE_SOURCES})
target_include_directories(granwave_core PUBLIC ${CMAKE_SOURCE_DIR})
