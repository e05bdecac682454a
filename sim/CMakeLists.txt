# sim/: the engine. Knows nothing of files or pictures (DESIGN §2); uses Eigen, Spectra (Debian
# libspectra-dev, header-only: the lowest eigenmodes), and CHOLMOD (Debian libsuitesparse-dev) for
# large static solves when it is installed.
file(GLOB GRANWAVE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_sim STATIC ${GRANWAVE_SIM_SOURCES})
target_include_directories(granwave_sim PUBLIC ${CMAKE_SOURCE_DIR})
find_package(spectra REQUIRED CONFIG PATHS /usr/share/spectra/cmake)
target_link_libraries(granwave_sim PUBLIC granwave_core Eigen3::Eigen Spectra::Spectra OpenMP::OpenMP_CXX)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  target_include_directories(granwave_sim PUBLIC ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(granwave_sim PUBLIC ${CHOLMOD_LIBRARY})
  target_compile_definitions(granwave_sim PUBLIC GRANWAVE_HAVE_CHOLMOD)
else()
  message(STATUS "CHOLMOD not found (Debian libsuitesparse-dev): static solves use Eigen's simplicial LDLT at every size")
endif()
