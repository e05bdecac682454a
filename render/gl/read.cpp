// GlContext::read, the same for every backend (plain OpenGL on the bound context); compiled into
// each backend's library, since a binary links exactly one.
#include <GL/gl.h>

#include "render/gl/gl_context.h"

namespace granwave::render {

void GlContext::read(std::uint8_t* rgba) {
  make_current();
  glFinish();
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
}

}  // namespace granwave::render
