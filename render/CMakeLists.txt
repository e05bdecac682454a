# render/: offscreen OSMesa drawing, colour maps, text (FreeType), PNG (libpng).
file(GLOB GRANWAVE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_render STATIC ${GRANWAVE_RENDER_SOURCES})
target_include_directories(granwave_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granwave_render PUBLIC granwave_io granwave_probes PkgConfig::OSMESA PkgConfig::FREETYPE PNG::PNG)
