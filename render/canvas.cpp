#include "render/canvas.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granwave::render {

namespace {

constexpr double pi = 3.14159265358979323846;
// Flush the vertex batch beyond this many vertices to bound memory.
constexpr std::size_t max_batch_vertices = 3 * 200000;


}  // namespace

Canvas::Canvas(int width, int height, int supersample)
    : width_(width), height_(height), ss_(supersample) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("Canvas: size must be positive");
  if (supersample < 1 || supersample > 4)
    throw std::invalid_argument("Canvas: supersample must be 1..4");
  gl_ = std::make_unique<GlContext>(width * ss_, height * ss_);
  // Everything that could make output depend on more than the input is off.
  glDisable(GL_DITHER);
  glDisable(GL_MULTISAMPLE);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_POLYGON_SMOOTH);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_FLAT);  // each triangle one exact colour, no interpolation
  glViewport(0, 0, width * ss_, height * ss_);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  // Image pixels with y down: GL's bottom row comes last, read_pixels flips it to the top.
  glOrtho(0.0, width, height, 0.0, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glEnable(GL_SCISSOR_TEST);
  view_ = View(WorldRect{0.0, 0.0, static_cast<double>(width), static_cast<double>(height)},
               PixelRect{0, 0, width, height});
  apply_clip();
  clear(Rgb{255, 255, 255});
}

Canvas& Canvas::reusable(int width, int height, int supersample) {
  thread_local std::unique_ptr<Canvas> canvas;
  if (!canvas || canvas->width_ != width || canvas->height_ != height ||
      canvas->ss_ != supersample) {
    canvas.reset();  // release the old context first
    canvas = std::make_unique<Canvas>(width, height, supersample);
  } else {
    canvas->xy_.clear();
    canvas->colors_.clear();
    canvas->set_view(
        View(WorldRect{0.0, 0.0, static_cast<double>(width), static_cast<double>(height)},
             PixelRect{0, 0, width, height}));
    canvas->clear(Rgb{255, 255, 255});
  }
  return *canvas;
}

Canvas::~Canvas() = default;

void Canvas::make_current() { gl_->make_current(); }

void Canvas::apply_clip() {
  const PixelRect& r = view_.rect();
  const int x0 = std::clamp(r.x, 0, width_), x1 = std::clamp(r.x + r.w, 0, width_);
  const int y0 = std::clamp(r.y, 0, height_), y1 = std::clamp(r.y + r.h, 0, height_);
  // GL counts scissor rows from the bottom.
  glScissor(x0 * ss_, (height_ - y1) * ss_, (x1 - x0) * ss_, (y1 - y0) * ss_);
}

void Canvas::flush() {
  if (xy_.empty()) return;
  make_current();
  glVertexPointer(2, GL_FLOAT, 0, xy_.data());
  glColorPointer(4, GL_UNSIGNED_BYTE, 0, colors_.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(xy_.size() / 2));
  xy_.clear();
  colors_.clear();
}

void Canvas::clear(Rgb c) {
  flush();
  make_current();
  glDisable(GL_SCISSOR_TEST);
  glClearColor(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
}

void Canvas::set_view(const View& view) {
  flush();
  make_current();
  view_ = view;
  apply_clip();
}

void Canvas::triangle(double ax, double ay, double bx, double by, double cx, double cy, Rgb c) {
  const float v[6] = {static_cast<float>(ax), static_cast<float>(ay), static_cast<float>(bx),
                      static_cast<float>(by), static_cast<float>(cx), static_cast<float>(cy)};
  xy_.insert(xy_.end(), v, v + 6);
  for (int k = 0; k < 3; ++k) {
    colors_.push_back(c.r);
    colors_.push_back(c.g);
    colors_.push_back(c.b);
    colors_.push_back(255);
  }
  if (xy_.size() / 2 >= max_batch_vertices) flush();
}

const std::vector<std::pair<double, double>>& Canvas::unit_circle(double r_px) {
  // Enough sides that the polygon deviates from the circle by under 1/4 of a rendered pixel.
  const double r = std::max(r_px * ss_, 0.5);
  const double tol = 0.25;
  int n = r <= tol ? 8 : static_cast<int>(std::ceil(pi / std::acos(1.0 - tol / r)));
  n = std::clamp(n, 8, 720);
  auto it = circles_.find(n);
  if (it != circles_.end()) return it->second;
  // Push the vertices out so the polygon's area equals the circle's.
  const double area_fix = std::sqrt((2.0 * pi / n) / std::sin(2.0 * pi / n));
  std::vector<std::pair<double, double>> pts(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double a = 2.0 * pi * (k % n) / n;
    pts[static_cast<std::size_t>(k)] = {area_fix * std::cos(a), area_fix * std::sin(a)};
  }
  return circles_.emplace(n, std::move(pts)).first->second;
}

void Canvas::fill_disc_px(double cx, double cy, double r, Rgb c) {
  if (!(r > 0)) return;
  const auto& u = unit_circle(r);
  for (std::size_t k = 0; k + 1 < u.size(); ++k)
    triangle(cx, cy, cx + r * u[k].first, cy + r * u[k].second, cx + r * u[k + 1].first,
             cy + r * u[k + 1].second, c);
}

void Canvas::ring_px(double cx, double cy, double r_outer, double r_inner, Rgb c) {
  if (!(r_outer > 0)) return;
  r_inner = std::max(r_inner, 0.0);
  if (r_inner <= 0.0) return fill_disc_px(cx, cy, r_outer, c);
  const auto& u = unit_circle(r_outer);
  for (std::size_t k = 0; k + 1 < u.size(); ++k) {
    const double ax = cx + r_outer * u[k].first, ay = cy + r_outer * u[k].second;
    const double bx = cx + r_outer * u[k + 1].first, by = cy + r_outer * u[k + 1].second;
    const double ix = cx + r_inner * u[k].first, iy = cy + r_inner * u[k].second;
    const double jx = cx + r_inner * u[k + 1].first, jy = cy + r_inner * u[k + 1].second;
    triangle(ax, ay, bx, by, jx, jy, c);
    triangle(ax, ay, jx, jy, ix, iy, c);
  }
}

void Canvas::half_disc_px(double cx, double cy, double r, double ux, double uy, Rgb c) {
  // Fan over the half plane on the side of the unit vector (ux, uy): from the normal
  // (−uy, ux) through (ux, uy) to (uy, −ux).
  const int n = std::max(4, static_cast<int>(unit_circle(r).size() - 1) / 2);
  auto it = halves_.find(n);
  if (it == halves_.end()) {
    std::vector<std::pair<double, double>> pts(static_cast<std::size_t>(n) + 1);
    const double area_fix = std::sqrt((pi / n) / std::sin(pi / n));
    for (int k = 0; k <= n; ++k)
      pts[static_cast<std::size_t>(k)] = {area_fix * std::cos(pi * k / n),
                                          area_fix * std::sin(pi * k / n)};
    it = halves_.emplace(n, std::move(pts)).first;
  }
  const auto& h = it->second;
  // Local frame: first axis the normal (−uy, ux), second axis (ux, uy).
  auto at = [&](std::size_t k) {
    const double a = h[k].first, b = h[k].second;
    return std::make_pair(cx + r * (-uy * a + ux * b), cy + r * (ux * a + uy * b));
  };
  auto prev = at(0);
  for (std::size_t k = 1; k < h.size(); ++k) {
    const auto next = at(k);
    triangle(cx, cy, prev.first, prev.second, next.first, next.second, c);
    prev = next;
  }
}

void Canvas::segment_px(double x0, double y0, double x1, double y1, double width, Rgb c,
                        SegmentCap cap) {
  if (!(width > 0)) return;
  const double dx = x1 - x0, dy = y1 - y0;
  const double len = std::hypot(dx, dy);
  const double h = width / 2.0;
  if (len > 0.0) {
    const double nx = -dy / len * h, ny = dx / len * h;
    triangle(x0 + nx, y0 + ny, x1 + nx, y1 + ny, x1 - nx, y1 - ny, c);
    triangle(x0 + nx, y0 + ny, x1 - nx, y1 - ny, x0 - nx, y0 - ny, c);
  }
  // A cap narrower than about one rendered pixel would not show: skip its triangles.
  if (cap == SegmentCap::round && width * ss_ >= 2.0) {
    if (len > 0.0) {
      half_disc_px(x0, y0, h, -dx / len, -dy / len, c);
      half_disc_px(x1, y1, h, dx / len, dy / len, c);
    } else {
      fill_disc_px(x0, y0, h, c);
    }
  }
}

void Canvas::fill_triangle_px(double ax, double ay, double bx, double by, double cx, double cy, Rgb c) {
  triangle(ax, ay, bx, by, cx, cy, c);
}

void Canvas::fill_rect_px(double x0, double y0, double x1, double y1, Rgb c) {
  triangle(x0, y0, x1, y0, x1, y1, c);
  triangle(x0, y0, x1, y1, x0, y1, c);
}

void Canvas::fill_disc(double x, double y, double r, Rgb c) {
  fill_disc_px(view_.px(x), view_.py(y), r * view_.scale(), c);
}

void Canvas::disc_outline(double x, double y, double r, double width_px, Rgb c) {
  const double r_px = r * view_.scale();
  ring_px(view_.px(x), view_.py(y), r_px, r_px - width_px, c);
}

void Canvas::rimmed_disc(double x, double y, double r, Rgb fill, double rim_px, Rgb rim) {
  const double cx = view_.px(x), cy = view_.py(y), r_px = r * view_.scale();
  if (rim_px > 0.0) fill_disc_px(cx, cy, r_px, rim);
  fill_disc_px(cx, cy, r_px - std::max(rim_px, 0.0), fill);
}

void Canvas::segment(double x0, double y0, double x1, double y1, double width, WidthUnit unit,
                     Rgb c, double period_x, SegmentCap cap) {
  const double w = unit == WidthUnit::metres ? width * view_.scale() : width;
  auto draw = [&](double ax, double ay, double bx, double by) {
    segment_px(view_.px(ax), view_.py(ay), view_.px(bx), view_.py(by), w, c, cap);
  };
  if (period_x > 0.0) {
    const double dx = x1 - x0;
    if (dx > period_x / 2.0) {
      // (x1 − L) is the nearer image of the far end: one piece leaves through the left
      // edge, the other enters through the right edge.
      draw(x0, y0, x1 - period_x, y1);
      draw(x0 + period_x, y0, x1, y1);
      return;
    }
    if (dx < -period_x / 2.0) {
      draw(x0, y0, x1 + period_x, y1);
      draw(x0 - period_x, y0, x1, y1);
      return;
    }
  }
  draw(x0, y0, x1, y1);
}

void Canvas::fill_rect(double x0, double y0, double x1, double y1, Rgb c) {
  fill_rect_px(view_.px(x0), view_.py(y1), view_.px(x1), view_.py(y0), c);
}

Image Canvas::read_pixels() {
  flush();
  const int sw = width_ * ss_, sh = height_ * ss_;
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(sw) * static_cast<std::size_t>(sh) * 4);
  gl_->read(raw.data());
  Image img(width_, height_);
  const unsigned n = static_cast<unsigned>(ss_ * ss_);
  for (int y = 0; y < height_; ++y) {
    // GL row 0 is the bottom: image row y gathers GL rows from the top down.
    const int gl_row0 = (height_ - 1 - y) * ss_;
    for (int x = 0; x < width_; ++x) {
      unsigned sum[3] = {0, 0, 0};
      for (int j = 0; j < ss_; ++j) {
        const std::uint8_t* row =
            raw.data() + (static_cast<std::size_t>(gl_row0 + j) * static_cast<std::size_t>(sw) +
                          static_cast<std::size_t>(x) * ss_) *
                             4;
        for (int i = 0; i < ss_; ++i)
          for (int ch = 0; ch < 3; ++ch) sum[ch] += row[i * 4 + ch];
      }
      const std::size_t k = img.offset(x, y);
      for (int ch = 0; ch < 3; ++ch)
        img.rgba[k + ch] = static_cast<std::uint8_t>((sum[ch] + n / 2) / n);
      img.rgba[k + 3] = 255;
    }
  }
  return img;
}

}  // namespace granwave::render
