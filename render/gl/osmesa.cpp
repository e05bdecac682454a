// GlContext on OSMesa: Mesa renders into a buffer of ours, no display, no GPU.
#include <GL/osmesa.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl/gl_context.h"

namespace granwave::render {

namespace {
// The context bound on this thread. OSMesa's own "current context" cannot be trusted alone: a
// new context may reuse a destroyed one's address.
thread_local const GlContext* bound = nullptr;
}  // namespace

struct GlContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> frame;  // the colour buffer, RGBA, bottom row first
};

GlContext::GlContext(int width, int height) : impl_(new Impl), width_(width), height_(height) {
  // RGBA, no depth, stencil or accumulation buffer: 2D drawing is in painter's order.
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (!impl_->ctx) {
    delete impl_;
    throw std::runtime_error("Canvas: OSMesaCreateContextExt failed");
  }
  impl_->frame.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  make_current();
  GLint max_w = 0, max_h = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
  if (width > max_w || height > max_h) {
    release();
    OSMesaDestroyContext(impl_->ctx);
    delete impl_;
    throw std::runtime_error("Canvas: " + std::to_string(width) + "x" + std::to_string(height) +
                             " exceeds OSMesa's maximum " + std::to_string(max_w) + "x" + std::to_string(max_h));
  }
}

GlContext::~GlContext() {
  release();
  OSMesaDestroyContext(impl_->ctx);
  delete impl_;
}

void GlContext::make_current() {
  if (bound == this && OSMesaGetCurrentContext() == impl_->ctx) return;
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->frame.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("Canvas: OSMesaMakeCurrent failed");
  bound = this;
}

void GlContext::release() {
  if (bound != this) return;
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  bound = nullptr;
}

const char* GlContext::backend() { return "osmesa"; }

}  // namespace granwave::render
