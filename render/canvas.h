#pragma once
/// Offscreen drawing with Mesa's software OpenGL (render/gl: OSMesa or EGL): no X server, no GPU, identical
/// bytes for identical input. World coordinates are metres (y up), mapped by a View onto
/// image pixels (y down); primitives are batched as triangles and drawn with legacy GL
/// vertex arrays. Optional supersampling renders at k× the size and box-filters on readback,
/// which gives smooth, still deterministic, edges.
#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "render/gl/gl_context.h"
#include "render/image.h"
#include "render/rgb.h"
#include "render/view.h"

namespace granwave::render {

/// How a segment's width is given.
enum class WidthUnit { pixels, metres };
/// How a segment ends: flat at the end points, or with a half-disc around each.
enum class SegmentCap { butt, round };

/// An offscreen RGBA GL context with its own frame buffer, of a fixed pixel size.
class Canvas {
 public:
  /// A canvas of width × height image pixels; `supersample` (1..4) is the linear
  /// oversampling factor. Throws std::runtime_error when the GL context cannot be created.
  Canvas(int width, int height, int supersample = 1);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  /// This thread's reusable canvas of the given size, cleared to white with the default
  /// view. Keeping it between frames saves the GL context set-up and Mesa's shader
  /// compilation (~100 ms a frame); the output is the same as from a fresh canvas. The
  /// reference stays valid until the next call asks for another size.
  static Canvas& reusable(int width, int height, int supersample = 1);

  int width() const { return width_; }
  int height() const { return height_; }
  int supersample() const { return ss_; }

  /// Fills the whole canvas (ignoring the clip) with one colour.
  void clear(Rgb c);
  /// Sets the world → pixel map; later drawing is clipped to view.rect().
  /// The default view maps one world unit to one pixel, origin at the bottom-left corner.
  void set_view(const View& view);
  const View& view() const { return view_; }

  /// Filled disc of radius r [m] at (x, y) [m].
  void fill_disc(double x, double y, double r, Rgb c);
  /// Ring of `width_px` image pixels just inside the circle of radius r [m] at (x, y).
  void disc_outline(double x, double y, double r, double width_px, Rgb c);
  /// Disc of radius r [m] filled with `fill` inside a rim of `rim_px` pixels in `rim`;
  /// cheaper than fill_disc + disc_outline (two fans, no ring).
  void rimmed_disc(double x, double y, double r, Rgb fill, double rim_px, Rgb rim);
  /// Thick segment from (x0, y0) to (x1, y1) [m], drawn as a quad of the given width.
  /// If period_x > 0 and the ends are closer through the periodic x boundary, the segment
  /// is drawn as its two periodic pieces (each clipped at the view's edge).
  void segment(double x0, double y0, double x1, double y1, double width, WidthUnit unit, Rgb c,
               double period_x = 0.0, SegmentCap cap = SegmentCap::butt);
  /// Axis-aligned filled rectangle [x0, x1] × [y0, y1] [m] (e.g. a heat-map cell).
  void fill_rect(double x0, double y0, double x1, double y1, Rgb c);

  /// Pixel-space versions (image pixels, continuous, y down), still clipped to the view.
  void fill_disc_px(double cx, double cy, double r, Rgb c);
  void segment_px(double x0, double y0, double x1, double y1, double width, Rgb c,
                  SegmentCap cap = SegmentCap::butt);
  void fill_rect_px(double x0, double y0, double x1, double y1, Rgb c);
  /// Filled triangle with corners in image pixels (e.g. an arrow head).
  void fill_triangle_px(double ax, double ay, double bx, double by, double cx, double cy, Rgb c);

  /// Finishes drawing and returns the image (row 0 on top, alpha 255).
  Image read_pixels();

 private:
  void make_current();
  void flush();
  void apply_clip();
  void triangle(double ax, double ay, double bx, double by, double cx, double cy, Rgb c);
  void ring_px(double cx, double cy, double r_outer, double r_inner, Rgb c);
  void half_disc_px(double cx, double cy, double r, double ux, double uy, Rgb c);
  const std::vector<std::pair<double, double>>& unit_circle(double r_px);

  int width_, height_, ss_;
  std::unique_ptr<GlContext> gl_;  // (w·ss) × (h·ss) RGBA
  View view_;
  std::vector<float> xy_;             // batched triangle vertices, image pixels
  std::vector<std::uint8_t> colors_;  // one RGBA per vertex
  std::map<int, std::vector<std::pair<double, double>>> circles_;  // by segment count
  std::map<int, std::vector<std::pair<double, double>>> halves_;   // half circles, likewise
};

}  // namespace granwave::render
