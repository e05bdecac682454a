#include "render/marks.h"

#include <algorithm>
#include <cmath>

#include "render/ticks.h"

namespace granwave::render {

namespace {

constexpr int tick_target = 6;

int tick_length(int font_px) { return std::max(3, font_px / 3); }
int gap(int font_px) { return std::max(2, font_px / 4); }

std::vector<std::string> labels_of(const std::vector<double>& ticks) {
  std::vector<std::string> out = format_ticks(ticks);
  for (auto& s : out) s = with_minus_sign(s);
  return out;
}

std::string axis_title(const char* axis, const AxisScale& a) { return std::string(axis) + " [" + a.unit_name + "]"; }

}  // namespace

std::string with_minus_sign(std::string label) {
  if (!label.empty() && label[0] == '-') label.replace(0, 1, "\xE2\x88\x92");
  const auto e = label.find("e-");
  if (e != std::string::npos) label.replace(e + 1, 1, "\xE2\x88\x92");
  return label;
}

std::vector<double> AxisScale::ticks_x(const WorldRect& w) const {
  return nice_ticks((w.x0 - origin_x) / unit, (w.x1 - origin_x) / unit, tick_target);
}
std::vector<double> AxisScale::ticks_y(const WorldRect& w) const {
  return nice_ticks((w.y0 - origin_y) / unit, (w.y1 - origin_y) / unit, tick_target);
}

AxisRoom axis_room(const AxisScale& axes, const WorldRect& world, Font& font, int font_px) {
  int widest = 0;
  for (const auto& l : labels_of(axes.ticks_y(world))) widest = std::max(widest, font.measure(l, font_px).advance);
  const int line = font.ascent(font_px) + font.descent(font_px);
  AxisRoom room;
  room.left = tick_length(font_px) + gap(font_px) + widest + gap(font_px) + line;
  room.bottom = tick_length(font_px) + gap(font_px) + line + gap(font_px) + line;
  return room;
}

ArrowPixels arrow_pixels(const View& view, const ForceArrow& a, int font_px) {
  const double len = std::hypot(a.fx, a.fy);
  const double ux = len > 0 ? a.fx / len : 0.0, uy = len > 0 ? a.fy / len : -1.0;  // world, y up
  const double length = 4.5 * font_px;
  ArrowPixels p;
  p.tip_x = view.px(a.x);
  p.tip_y = view.py(a.y);
  // Image y points down: the world direction (ux, uy) is (ux, −uy) in pixels.
  p.tail_x = p.tip_x - length * ux;
  p.tail_y = p.tip_y + length * uy;
  return p;
}

void draw_marks(Canvas& canvas, const Marks& m, int font_px) {
  const View& view = canvas.view();
  if (m.front_radius && *m.front_radius > 0 && m.axes) {
    const double w = std::max(1.5, font_px / 8.0);
    canvas.disc_outline(m.axes->origin_x, m.axes->origin_y, *m.front_radius + 0.5 * w / view.scale(), w, m.ink);
  }
  if (m.force) {
    const ArrowPixels p = arrow_pixels(view, *m.force, font_px);
    const double dx = p.tip_x - p.tail_x, dy = p.tip_y - p.tail_y, len = std::hypot(dx, dy);
    const double ux = dx / len, uy = dy / len, nx = -uy, ny = ux;
    const double head = 1.3 * font_px, half = 0.45 * font_px, shaft = std::max(2.0, font_px / 5.0);
    const double bx = p.tip_x - head * ux, by = p.tip_y - head * uy;  // base of the head
    const Rgb halo{255, 255, 255};
    const double h = std::max(1.5, font_px / 8.0);  // white halo, so the arrow reads on any colour
    canvas.segment_px(p.tail_x, p.tail_y, bx, by, shaft + 2 * h, halo, SegmentCap::round);
    canvas.fill_triangle_px(p.tip_x + 2 * h * ux, p.tip_y + 2 * h * uy, bx + (half + 2 * h) * nx - h * ux,
                            by + (half + 2 * h) * ny - h * uy, bx - (half + 2 * h) * nx - h * ux,
                            by - (half + 2 * h) * ny - h * uy, halo);
    canvas.segment_px(p.tail_x, p.tail_y, bx + 0.5 * ux, by + 0.5 * uy, shaft, m.ink, SegmentCap::round);
    canvas.fill_triangle_px(p.tip_x, p.tip_y, bx + half * nx, by + half * ny, bx - half * nx, by - half * ny, m.ink);
  }
}

void annotate_marks(Image& image, const View& view, const Marks& m, Font& font, int font_px, Rgb text) {
  const PixelRect& r = view.rect();
  const WorldRect& w = view.world();
  for (const WorldRect& c : m.cells) {
    // Two pixels wide, on the cell's edge: the outline shows the cell the probe averages over.
    const int x0 = static_cast<int>(std::lround(view.px(c.x0))), x1 = static_cast<int>(std::lround(view.px(c.x1)));
    const int y0 = static_cast<int>(std::lround(view.py(c.y1))), y1 = static_cast<int>(std::lround(view.py(c.y0)));
    const int t = std::max(2, font_px / 8);
    image.fill_rect(x0, y0, x1 - x0, t, cell_outline);
    image.fill_rect(x0, y1 - t, x1 - x0, t, cell_outline);
    image.fill_rect(x0, y0, t, y1 - y0, cell_outline);
    image.fill_rect(x1 - t, y0, t, y1 - y0, cell_outline);
  }
  if (m.force && !m.force->label.empty()) {
    const ArrowPixels p = arrow_pixels(view, *m.force, font_px);
    const bool up = p.tail_y < p.tip_y;
    const int x = static_cast<int>(std::lround(p.tail_x + 0.6 * font_px));
    const int y = static_cast<int>(std::lround(up ? p.tail_y + 0.4 * font_px : p.tail_y + 0.4 * font_px));
    // A white box under the label keeps it legible over the field.
    const TextBox box = font.measure(m.force->label, font_px);
    image.fill_rect(x + box.left - 2, y + box.top - 1, box.width() + 4, box.height() + 2, Rgb{255, 255, 255});
    font.draw(image, m.force->label, x, y, font_px, m.ink);
  }
  const int line = font.ascent(font_px) + font.descent(font_px);
  if (m.scale_bar && m.axes) {
    // The largest 1-2-5 length not over a fifth of the plot's width.
    const double room = 0.2 * w.width() / m.axes->unit;
    double len = std::pow(10.0, std::floor(std::log10(room)));
    for (double k : {5.0, 2.0}) {
      if (k * len <= room) {
        len *= k;
        break;
      }
    }
    const int bar_px = static_cast<int>(std::lround(len * m.axes->unit * view.scale()));
    const std::string label = format_compact(len, len * 1e-3) + " " + m.axes->unit_name;
    const int label_w = font.measure(label, font_px).advance;
    const int pad = std::max(3, font_px / 3), thick = std::max(3, font_px / 4);
    const int box_w = std::max(bar_px, label_w) + 2 * pad, box_h = line + thick + 3 * pad;
    const int bx = r.x + pad, by = r.y + r.h - pad - box_h;
    image.fill_rect(bx, by, box_w, box_h, Rgb{255, 255, 255});
    const int bar_x = bx + (box_w - bar_px) / 2, bar_y = by + box_h - pad - thick;
    image.fill_rect(bar_x, bar_y, bar_px, thick, Rgb{0, 0, 0});
    font.draw(image, label, bx + box_w / 2, by + pad + font.ascent(font_px), font_px, Rgb{0, 0, 0}, Align::center);
  }
  if (m.axes) {
    const AxisScale& a = *m.axes;
    const Rgb frame{90, 90, 90};
    const int tl = tick_length(font_px), g = gap(font_px);
    const auto tx = a.ticks_x(w), ty = a.ticks_y(w);
    const auto lx = labels_of(tx), ly = labels_of(ty);
    const int bottom = r.y + r.h + 1;
    for (std::size_t k = 0; k < tx.size(); ++k) {
      const int x = std::clamp(static_cast<int>(std::floor(view.px(a.origin_x + tx[k] * a.unit))), r.x, r.x + r.w - 1);
      image.fill_rect(x, bottom, 1, tl, frame);
      font.draw(image, lx[k], x, bottom + tl + g + font.ascent(font_px), font_px, text, Align::center);
    }
    font.draw(image, axis_title("x", a), r.x + r.w / 2, bottom + tl + 2 * g + line + font.ascent(font_px), font_px,
              text, Align::center);
    int widest = 0;
    const int digit_half = static_cast<int>(std::lround(0.36 * font_px));
    for (std::size_t k = 0; k < ty.size(); ++k) {
      const int y = std::clamp(static_cast<int>(std::floor(view.py(a.origin_y + ty[k] * a.unit))), r.y, r.y + r.h - 1);
      image.fill_rect(r.x - 1 - tl, y, tl, 1, frame);
      const TextBox b = font.draw(image, ly[k], r.x - 1 - tl - g, y + digit_half, font_px, text, Align::right);
      widest = std::max(widest, b.width());
    }
    font.draw_vertical(image, axis_title("y", a), r.x - 1 - tl - 2 * g - widest - font.descent(font_px),
                       r.y + r.h / 2, font_px, text, Align::center);
  }
}

}  // namespace granwave::render
