# render/: offscreen drawing on Mesa's software OpenGL, colour maps, text (FreeType), PNG (libpng).
# granwave_render_core is everything but the GL context; render/gl/ has one context per backend,
# and granwave_render is the core with the backend GRANWAVE_GL_BACKEND chose. The two backends
# both define the gl* symbols, so a binary links exactly one.
file(GLOB GRANWAVE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granwave_render_core STATIC ${GRANWAVE_RENDER_SOURCES})
target_include_directories(granwave_render_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granwave_render_core PUBLIC granwave_io granwave_probes PkgConfig::FREETYPE PNG::PNG)

if(OSMESA_FOUND)
  add_library(granwave_render_osmesa STATIC gl/osmesa.cpp gl/read.cpp)
  target_include_directories(granwave_render_osmesa PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(granwave_render_osmesa PUBLIC PkgConfig::OSMESA)
endif()
if(EGL_FOUND AND OPENGL_FOUND)
  add_library(granwave_render_egl STATIC gl/egl.cpp gl/read.cpp)
  target_include_directories(granwave_render_egl PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(granwave_render_egl PUBLIC PkgConfig::EGL PkgConfig::OPENGL)
endif()

add_library(granwave_render INTERFACE)
target_link_libraries(granwave_render INTERFACE granwave_render_core granwave_render_${GRANWAVE_GL_BACKEND})
