# render/: offscreen OSMesa drawing, colour maps, text (FreeType), PNG (libpng).
file(GLOB GRANWAVE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# A placeholder source keeps the library valid while the folder has no .cpp of its own.
if(NOT GRANWAVE_RENDER_SOURCES)
  set(GRANWAVE_RENDER_SOURCES ${CMAKE_SOURCE_DIR}/cli/empty.cpp)
endif()
add_library(granwave_render STATIC ${GRANWAVE_RENDER_SOURCES})
target_include_directories(granwave_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granwave_render PUBLIC granwave_probes granwave_io PkgConfig::OSMESA PkgConfig::FREETYPE PNG::PNG)
