#pragma once
/// The page layout every figure shares: an optional header line on top, the world
/// letterboxed into the plot area, room left of and below it for axes, a colour bar just right
/// of the plot, an optional caption line at the bottom. Sizes scale with the image; the font size follows its smaller side.
#include <string>

#include "render/color_bar.h"
#include "render/font.h"
#include "render/image.h"
#include "render/marks.h"
#include "render/view.h"

namespace granwave::render {

/// Where each part of a figure goes, in image pixels.
struct FrameLayout {
  int font_px = 12;           ///< text size, pixels per em
  View view;                  ///< world → pixels of the plot
  PixelRect bar;              ///< the colour bar's coloured rectangle
  int header_baseline = -1;   ///< baseline row of the header line, −1 without header
  int caption_baseline = -1;  ///< baseline row of the caption line, −1 without caption
  int text_x = 0;             ///< left end of the header and caption lines
};

/// Lays out a width × height figure of `world` with `bar` on the right, and room for `axes`
/// if given. Throws std::invalid_argument when the image is too small to hold a plot.
FrameLayout layout_frame(int width, int height, const WorldRect& world, const ColorBar& bar,
                         Font& font, bool header, bool caption, const AxisScale* axes = nullptr);

/// Draws the colour bar, the header text and the bar's caption into `image` per `layout`.
void draw_frame_annotations(Image& image, const FrameLayout& layout, const ColorBar& bar,
                            Font& font, const std::string& header, Rgb text = Rgb{40, 40, 40});

/// A 1-pixel frame just outside `rect`.
void draw_border(Image& image, const PixelRect& rect, Rgb color);

}  // namespace granwave::render
