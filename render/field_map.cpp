#include "render/field_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "render/canvas.h"
#include "render/color_bar.h"
#include "render/font.h"
#include "render/force_chains.h"
#include "render/frame_layout.h"
#include "render/ticks.h"
#include "core/errors.h"

namespace granwave::render {

Image draw_field(const CellField& f, const FieldStyle& style, int width, int height,
                 FrameLayout* layout_out) {
  if (f.nx <= 0 || f.ny <= 0 || !(f.dx > 0) || !(f.dy > 0))
    throw InputError("field: the cell grid is empty (nx = " + std::to_string(f.nx) +
                     ", ny = " + std::to_string(f.ny) + ")");
  if (f.values.size() != static_cast<std::size_t>(f.nx) * static_cast<std::size_t>(f.ny))
    throw InputError("field: " + std::to_string(f.values.size()) + " values for a " +
                     std::to_string(f.nx) + " x " + std::to_string(f.ny) + " grid");
  if (!f.masked.empty() && f.masked.size() != f.values.size())
    throw InputError("field: " + std::to_string(f.masked.size()) + " mask flags for " + std::to_string(f.values.size()) +
                     " cells");
  const bool fixed = style.range > 0;
  std::vector<double> measured;
  measured.reserve(f.values.size());
  for (std::size_t k = 0; k < f.values.size(); ++k)
    if (!f.is_masked(k)) measured.push_back(f.values[k]);
  double v = fixed ? style.range : symmetric_range(measured, style.percentile);
  if (!(v > 0)) v = 1.0;
  const std::string unit = style.units.empty() ? "" : " " + style.units;
  std::string caption = style.caption;
  if (caption.empty()) {
    const std::string value = format_compact(v, v * 5e-3);
    caption = fixed ? "scale: fixed symmetric \xC2\xB1" + value + unit
                    : "scale: symmetric \xC2\xB1" + value + unit + ", " +
                          format_compact(style.percentile, 1e-3) + "th percentile of |value|";
  }
  const ColorBar bar(style.colormap, -v, v, style.title, caption);

  std::string header;
  if (std::isfinite(style.time)) header = format_time(style.time);
  if (!style.header.empty()) header += (header.empty() ? "" : "   ") + style.header;

  const WorldRect world{f.x0, f.y0, f.x0 + f.nx * f.dx, f.y0 + f.ny * f.dy};
  Font& font = Font::shared();
  const AxisScale* axes = style.marks.axes ? &*style.marks.axes : nullptr;
  const FrameLayout layout = layout_frame(width, height, world, bar, font, !header.empty(), true, axes);
  if (layout_out) *layout_out = layout;
  Canvas& canvas = Canvas::reusable(width, height, style.supersample);
  auto draw_cells = [&] {
    for (int iy = 0; iy < f.ny; ++iy) {
      for (int ix = 0; ix < f.nx; ++ix) {
        const std::size_t k = static_cast<std::size_t>(iy) * f.nx + ix;
        const Rgb c = f.is_masked(k) ? style.mask : style.colormap.map_symmetric(f.values[k], v);
        // Cell edges from integer multiples, so neighbours share edges exactly (no seams).
        canvas.fill_rect(f.x0 + ix * f.dx, f.y0 + iy * f.dy, f.x0 + (ix + 1) * f.dx, f.y0 + (iy + 1) * f.dy, c);
      }
    }
  };
  auto pass = [&](auto&& draw) {
    canvas.clear(style.background);
    canvas.set_view(layout.view);
    draw();
    return canvas.read_pixels();
  };
  Image image = pass([&] {
    draw_cells();
    draw_marks(canvas, style.marks, layout.font_px);
  });
  if (style.underlay) {
    // Grains and chains, and the cells alone, each read back; the field is laid over the grains
    // here, byte for byte (not with GL's blending), except where the marks drew: they stay opaque.
    const Image under = pass([&] { draw_packing_underlay(canvas, *style.underlay); });
    const Image cells = pass([&] { draw_cells(); });
    const PixelRect& r = layout.view.rect();
    const double a = std::clamp(style.opacity, 0.0, 1.0);
    for (int y = std::max(0, r.y); y < std::min(height, r.y + r.h); ++y)
      for (int x = std::max(0, r.x); x < std::min(width, r.x + r.w); ++x) {
        const std::size_t o = image.offset(x, y);
        if (!std::equal(&image.rgba[o], &image.rgba[o + 3], &cells.rgba[o])) continue;  // a mark
        for (int ch = 0; ch < 3; ++ch)
          image.rgba[o + ch] =
              static_cast<std::uint8_t>(std::lround(a * cells.rgba[o + ch] + (1.0 - a) * under.rgba[o + ch]));
      }
  }
  annotate_marks(image, layout.view, style.marks, font, layout.font_px);
  draw_border(image, layout.view.rect(), Rgb{90, 90, 90});
  draw_frame_annotations(image, layout, bar, font, header);
  return image;
}

std::optional<double> front_radius(const CellField& f, double x, double y, double level) {
  std::optional<double> r;
  for (int iy = 0; iy < f.ny; ++iy)
    for (int ix = 0; ix < f.nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * f.nx + ix;
      if (k >= f.values.size() || f.is_masked(k) || !(std::abs(f.values[k]) >= level)) continue;
      const double d = std::hypot(f.x0 + (ix + 0.5) * f.dx - x, f.y0 + (iy + 0.5) * f.dy - y);
      if (!r || d > *r) r = d;
    }
  return r;
}

}  // namespace granwave::render
