// GlContext on EGL's surfaceless platform with a pbuffer surface, on Mesa's llvmpipe: no
// display, no GPU, and the same software rasteriser as OSMesa (so the same pixels).
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include "render/gl/gl_context.h"

namespace granwave::render {

namespace {

thread_local const GlContext* bound = nullptr;

std::string egl_error(const char* what) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(eglGetError()));
  return std::string("Canvas (EGL): ") + what + " failed (EGL error " + buf + ")";
}

// One display for the process, initialised once. The surfaceless platform needs no window
// system; LIBGL_ALWAYS_SOFTWARE keeps Mesa off any GPU it finds, so pictures do not depend on
// the machine.
EGLDisplay display() {
  static std::once_flag once;
  static EGLDisplay dpy = EGL_NO_DISPLAY;
  static std::string failure;
  std::call_once(once, [] {
    ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
    const char* exts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!exts || !std::strstr(exts, "EGL_MESA_platform_surfaceless")) {
      failure = "Canvas (EGL): EGL_MESA_platform_surfaceless is not available (Mesa's libegl-mesa0 is needed)";
      return;
    }
    auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) {
      failure = "Canvas (EGL): eglGetPlatformDisplayEXT is missing";
      return;
    }
    EGLDisplay d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (d == EGL_NO_DISPLAY || !eglInitialize(d, &major, &minor)) {
      failure = egl_error("eglInitialize on the surfaceless platform");
      return;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      failure = egl_error("eglBindAPI(EGL_OPENGL_API)");
      return;
    }
    dpy = d;
  });
  if (dpy == EGL_NO_DISPLAY) throw std::runtime_error(failure);
  return dpy;
}

}  // namespace

struct GlContext::Impl {
  EGLDisplay dpy = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext ctx = EGL_NO_CONTEXT;
};

GlContext::GlContext(int width, int height) : impl_(new Impl), width_(width), height_(height) {
  try {
    impl_->dpy = display();
    // RGBA8, no depth or stencil: 2D drawing is in painter's order.
    const EGLint config_attrs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                   EGL_DEPTH_SIZE, 0, EGL_STENCIL_SIZE, 0, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglChooseConfig(impl_->dpy, config_attrs, &config, 1, &configs) || configs < 1)
      throw std::runtime_error(egl_error("eglChooseConfig (RGBA8 pbuffer, desktop GL)"));
    EGLint max_w = 0, max_h = 0;
    eglGetConfigAttrib(impl_->dpy, config, EGL_MAX_PBUFFER_WIDTH, &max_w);
    eglGetConfigAttrib(impl_->dpy, config, EGL_MAX_PBUFFER_HEIGHT, &max_h);
    if (width > max_w || height > max_h)
      throw std::runtime_error("Canvas: " + std::to_string(width) + "x" + std::to_string(height) +
                               " exceeds EGL's maximum pbuffer " + std::to_string(max_w) + "x" +
                               std::to_string(max_h));
    const EGLint surface_attrs[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
    impl_->surface = eglCreatePbufferSurface(impl_->dpy, config, surface_attrs);
    if (impl_->surface == EGL_NO_SURFACE) throw std::runtime_error(egl_error("eglCreatePbufferSurface"));
    // The legacy vertex-array calls of Canvas need the compatibility profile.
    const EGLint context_attrs[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
    impl_->ctx = eglCreateContext(impl_->dpy, config, EGL_NO_CONTEXT, context_attrs);
    if (impl_->ctx == EGL_NO_CONTEXT) throw std::runtime_error(egl_error("eglCreateContext"));
    make_current();
  } catch (...) {
    if (impl_->ctx != EGL_NO_CONTEXT) eglDestroyContext(impl_->dpy, impl_->ctx);
    if (impl_->surface != EGL_NO_SURFACE) eglDestroySurface(impl_->dpy, impl_->surface);
    delete impl_;
    throw;
  }
}

GlContext::~GlContext() {
  release();
  eglDestroyContext(impl_->dpy, impl_->ctx);
  eglDestroySurface(impl_->dpy, impl_->surface);
  delete impl_;
}

void GlContext::make_current() {
  if (bound == this && eglGetCurrentContext() == impl_->ctx) return;
  if (!eglMakeCurrent(impl_->dpy, impl_->surface, impl_->surface, impl_->ctx))
    throw std::runtime_error(egl_error("eglMakeCurrent"));
  bound = this;
}

void GlContext::release() {
  if (bound != this) return;
  eglMakeCurrent(impl_->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  bound = nullptr;
}

const char* GlContext::backend() { return "egl"; }

}  // namespace granwave::render
