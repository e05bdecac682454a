#include "render/frame_layout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granwave::render {

FrameLayout layout_frame(int width, int height, const WorldRect& world, const ColorBar& bar,
                         Font& font, bool header, bool caption, const AxisScale* axes) {
  FrameLayout out;
  const int f = std::clamp(static_cast<int>(std::lround(std::min(width, height) / 42.0)), 9, 40);
  out.font_px = f;
  const int margin = std::max(4, f / 2);
  const int line = static_cast<int>(std::lround(1.5 * f));
  const int header_h = header ? line : 0;
  const int caption_h = caption ? line : 0;
  const int bar_w = std::max(8, static_cast<int>(std::lround(0.9 * f)));
  const int gap = std::max(4, f / 2);
  const int annot = bar.annotation_width(font, f);
  // Tick labels at the bar's ends stick out by half a line above and below.
  const int overhang = (f + 1) / 2;
  const AxisRoom room = axes ? axis_room(*axes, world, font, f) : AxisRoom{};

  const int area_x = margin + room.left;
  const int area_y = margin + header_h + overhang;
  const int area_w = width - 2 * margin - room.left - gap - bar_w - annot;
  const int area_h = height - 2 * margin - header_h - caption_h - 2 * overhang - room.bottom;
  if (area_w < 8 || area_h < 8)
    throw std::invalid_argument("layout_frame: image " + std::to_string(width) + "x" +
                                std::to_string(height) + " is too small for a plot");
  const View first(world, PixelRect{area_x, area_y, area_w, area_h});
  // Centre the group (header, plot with colour bar, caption) in the image both ways, so
  // the texts stay next to the plot whatever its aspect.
  const int plot_w = first.rect().w, plot_h = first.rect().h;
  const int group_w = room.left + plot_w + gap + bar_w + annot;
  const int group_h = header_h + overhang + plot_h + std::max(overhang, room.bottom) + caption_h;
  const int group_x = std::max(margin, (width - group_w) / 2);
  const int group_y = std::max(margin, (height - group_h) / 2);
  out.view = View(world, PixelRect{group_x + room.left, group_y + header_h + overhang, plot_w, plot_h});
  out.text_x = group_x;
  const PixelRect& plot = out.view.rect();
  out.bar = PixelRect{plot.x + plot.w + gap, plot.y, bar_w, plot.h};
  if (header) out.header_baseline = group_y + font.ascent(f);
  if (caption)
    out.caption_baseline = plot.y + plot.h + std::max(overhang, room.bottom) + (line - f) / 2 + font.ascent(f);
  return out;
}

namespace {

// The largest size ≤ font_px (but ≥ 7) at which `text` fits in `room` pixels.
int fitting_size(Font& font, const std::string& text, int font_px, int room) {
  int px = font_px;
  while (px > 7 && font.measure(text, px).advance > room) --px;
  return px;
}

}  // namespace

void draw_frame_annotations(Image& image, const FrameLayout& layout, const ColorBar& bar,
                            Font& font, const std::string& header, Rgb text) {
  bar.draw(image, layout.bar, font, layout.font_px, text);
  const int x = layout.text_x;
  const int room = image.width - x - std::max(4, layout.font_px / 2);
  if (layout.header_baseline >= 0 && !header.empty())
    font.draw(image, header, x, layout.header_baseline,
              fitting_size(font, header, layout.font_px, room), text);
  if (layout.caption_baseline >= 0 && !bar.caption().empty())
    font.draw(image, bar.caption(), x, layout.caption_baseline,
              fitting_size(font, bar.caption(), layout.font_px, room), text);
}

void draw_border(Image& image, const PixelRect& r, Rgb color) {
  image.fill_rect(r.x - 1, r.y - 1, r.w + 2, 1, color);
  image.fill_rect(r.x - 1, r.y + r.h, r.w + 2, 1, color);
  image.fill_rect(r.x - 1, r.y, 1, r.h, color);
  image.fill_rect(r.x + r.w, r.y, 1, r.h, color);
}

}  // namespace granwave::render
