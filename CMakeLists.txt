cmake_minimum_required(VERSION 3.20)
project(granwave VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the tests integrate real dynamics and Debug would be too slow for CI.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRANWAVE_NATIVE "Tune for this CPU (-march=native); off: portable, and measured no faster (a 1e4-grain run took 1.05-1.3x longer)" OFF)
option(GRANWAVE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANWAVE_BUILD_BENCH "Build Google Benchmark programs in bench/" OFF)
option(GRANWAVE_WITH_MPI "Spread granwave green over the ranks of mpirun when an MPI is installed" ON)
option(GRANWAVE_FUZZ "Build the libFuzzer harnesses of tests/fuzz, everything with ASan+UBSan (clang; own build dir)" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(GRANWAVE_NATIVE)
  add_compile_options(-march=native)
endif()
if(GRANWAVE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRANWAVE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Every library is instrumented, so a fault anywhere in a reader stops the fuzzer; undefined
  # behaviour is a crash, not a warning.
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=fuzzer-no-link,address,undefined>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=all> -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# Offscreen GL for render/: OSMesa where Mesa still has it (gone from Mesa 25.1), else EGL's
# surfaceless platform (libegl-dev, libopengl-dev via libglvnd). Both run Mesa's llvmpipe.
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
pkg_check_modules(OPENGL IMPORTED_TARGET opengl)
if(OSMESA_FOUND)
  set(GRANWAVE_GL_DEFAULT osmesa)
else()
  set(GRANWAVE_GL_DEFAULT egl)
endif()
set(GRANWAVE_GL_BACKEND ${GRANWAVE_GL_DEFAULT} CACHE STRING "offscreen GL of the pictures: osmesa or egl")
set_property(CACHE GRANWAVE_GL_BACKEND PROPERTY STRINGS osmesa egl)
if(GRANWAVE_GL_BACKEND STREQUAL "osmesa" AND NOT OSMESA_FOUND)
  message(FATAL_ERROR "GRANWAVE_GL_BACKEND=osmesa but pkg-config finds no osmesa (libosmesa6-dev); use -DGRANWAVE_GL_BACKEND=egl")
elseif(GRANWAVE_GL_BACKEND STREQUAL "egl" AND NOT (EGL_FOUND AND OPENGL_FOUND))
  message(FATAL_ERROR "GRANWAVE_GL_BACKEND=egl needs pkg-config's egl and opengl (libegl-dev, libopengl-dev)")
elseif(NOT GRANWAVE_GL_BACKEND MATCHES "^(osmesa|egl)$")
  message(FATAL_ERROR "GRANWAVE_GL_BACKEND must be osmesa or egl, not '${GRANWAVE_GL_BACKEND}'")
endif()
message(STATUS "granwave pictures: GL backend ${GRANWAVE_GL_BACKEND}")
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_package(HDF5 REQUIRED COMPONENTS C HL)  # HL: dimension scales (H5DS)
find_package(PNG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED)
# Optional: without an MPI the build is the same, and `green` uses processes on one machine only.
if(GRANWAVE_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(MPI_C_FOUND)
  message(STATUS "granwave green over MPI: ${MPI_C_LIBRARIES} (launcher ${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "granwave green over MPI: off (no MPI found, or GRANWAVE_WITH_MPI=OFF)")
endif()

# Version and git hash are stamped into every output file; regenerated at every build.
add_custom_target(granwave_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUTPUT=${CMAKE_BINARY_DIR}/generated/granwave_version.h -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/granwave_version.h
  COMMENT "granwave version header")

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(probes)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(render)
add_subdirectory(run)
add_subdirectory(studies)
add_subdirectory(cli)

if(GRANWAVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANWAVE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
