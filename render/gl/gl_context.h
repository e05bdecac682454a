#pragma once
/// An offscreen OpenGL (legacy, compatibility profile) context with an RGBA colour buffer of a
/// fixed size, on Mesa's software renderer. Two implementations, one linked per binary (both
/// define the gl* symbols, so they cannot share a process); CMake's GRANWAVE_GL_BACKEND picks:
///   render/gl/osmesa.cpp  OSMesa, which Mesa dropped in 25.1;
///   render/gl/egl.cpp     EGL on the surfaceless platform (EGL_MESA_platform_surfaceless) with a
///                         pbuffer, forced onto llvmpipe (LIBGL_ALWAYS_SOFTWARE=1).
/// Canvas draws through it and never needs to know which.
#include <cstdint>

namespace granwave::render {

class GlContext {
 public:
  /// A context of width × height pixels. Throws std::runtime_error if it cannot be made or the
  /// size exceeds the implementation's limit (the message gives the limit).
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Binds this context (and its buffer) to the calling thread; cheap when it already is.
  void make_current();
  /// Releases the thread's binding if it is this context.
  void release();
  /// Copies the colour buffer, width × height RGBA rows from the bottom up, into `rgba`.
  void read(std::uint8_t* rgba);

  /// "osmesa" or "egl": the backend this binary was linked with.
  static const char* backend();

 private:
  struct Impl;
  Impl* impl_ = nullptr;
  int width_, height_;
};

}  // namespace granwave::render
