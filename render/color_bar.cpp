#include "render/color_bar.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "render/marks.h"
#include "render/ticks.h"

namespace granwave::render {

namespace {

int tick_length(int font_px) { return std::max(3, font_px / 3); }
int label_gap(int font_px) { return std::max(2, font_px / 5); }
int title_gap(int font_px) { return std::max(3, font_px / 2); }

}  // namespace

ColorBar::ColorBar(Colormap map, double lo, double hi, std::string title, std::string caption)
    : map_(std::move(map)),
      lo_(lo),
      hi_(hi),
      title_(std::move(title)),
      caption_(std::move(caption)) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo))
    throw std::invalid_argument("ColorBar: range must be finite with hi > lo");
  ticks_ = nice_ticks(lo, hi, 5);
  labels_ = format_ticks(ticks_);
  for (std::string& l : labels_) l = with_minus_sign(l);  // U+2212, as in print
}

int ColorBar::annotation_width(Font& font, int font_px) const {
  int labels = 0;
  for (const std::string& l : labels_) labels = std::max(labels, font.measure(l, font_px).width());
  int width = tick_length(font_px) + label_gap(font_px) + labels;
  if (!title_.empty()) width += title_gap(font_px) + font.ascent(font_px) + font.descent(font_px);
  return width;
}

void ColorBar::draw(Image& image, const PixelRect& bar, Font& font, int font_px, Rgb text) const {
  if (bar.w <= 0 || bar.h <= 0) return;
  // One colour per row, sampled at the row centre; the top row is hi.
  for (int j = 0; j < bar.h; ++j) {
    const double v = hi_ - (j + 0.5) / bar.h * (hi_ - lo_);
    image.fill_rect(bar.x, bar.y + j, bar.w, 1, map_.map(v, lo_, hi_));
  }
  const Rgb frame{90, 90, 90};
  image.fill_rect(bar.x - 1, bar.y - 1, bar.w + 2, 1, frame);
  image.fill_rect(bar.x - 1, bar.y + bar.h, bar.w + 2, 1, frame);
  image.fill_rect(bar.x - 1, bar.y, 1, bar.h, frame);
  image.fill_rect(bar.x + bar.w, bar.y, 1, bar.h, frame);

  const int tick_x = bar.x + bar.w + 1;
  const int label_x = tick_x + tick_length(font_px) + label_gap(font_px);
  // Half the height of a digit: puts the label's middle on the tick.
  const int digit_half = static_cast<int>(std::lround(0.36 * font_px));
  for (std::size_t k = 0; k < ticks_.size(); ++k) {
    const double f = (hi_ - ticks_[k]) / (hi_ - lo_);
    const int y =
        std::clamp(bar.y + static_cast<int>(std::floor(f * bar.h)), bar.y, bar.y + bar.h - 1);
    image.fill_rect(tick_x, y, tick_length(font_px), 1, frame);
    font.draw(image, labels_[k], label_x, y + digit_half, font_px, text);
  }
  if (!title_.empty()) {
    int widest = 0;
    for (const std::string& l : labels_)
      widest = std::max(widest, font.measure(l, font_px).width());
    const int baseline_x = label_x + widest + title_gap(font_px) + font.ascent(font_px);
    font.draw_vertical(image, title_, baseline_x, bar.y + bar.h / 2, font_px, text, Align::center);
  }
}

}  // namespace granwave::render
